# SPDX-License-Identifier: MIT
# The design session (docs/SESSION.md): one dataset opened once, its derived channels
# cached, histograms, TF edits and renders for the CLI, the server and Python.
add_library(volsig_session STATIC
  channel_cache.cpp
  job_runner.cpp
  session.cpp
  derived.cpp
  histograms.cpp
  rendering.cpp
  linking.cpp
)
target_include_directories(volsig_session PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/src/deriv ${NANOFLANN_INCLUDE_DIR})
target_link_libraries(volsig_session PUBLIC volsig_render volsig_tf volsig_stats volsig_io
  PRIVATE Threads::Threads volsig_warnings)
