# SPDX-License-Identifier: MIT
add_library(volsig_stats STATIC
  requests.cpp
  pipeline.cpp
)
target_link_libraries(volsig_stats PUBLIC volsig_deriv volsig_hist PRIVATE volsig_warnings)
# deriv/fused_histogram.hpp: the fused grid path, private to the library.
target_include_directories(volsig_stats PRIVATE ${PROJECT_SOURCE_DIR}/src)
