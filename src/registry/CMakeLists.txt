# SPDX-License-Identifier: MIT
# The registry of every named method (docs/ARCHITECTURE.md): it gathers the name tables
# and option defaults of the layers below, for the CLI, the server and the docs.
# The request options (request_options.cpp) read their defaults from the session's request
# structs. nlohmann::json for to_json().
add_library(volsig_registry STATIC
  categories.cpp
  json.cpp
  text.cpp
  request_options.cpp
)
target_link_libraries(volsig_registry PUBLIC volsig_session volsig_tf volsig_stats volsig_deriv volsig_hist
  volsig_core PRIVATE nlohmann_json::nlohmann_json volsig_warnings)
