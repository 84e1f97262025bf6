# SPDX-License-Identifier: MIT
volsig_add_test(test_session LIBS volsig_session volsig_synth SOURCES
  test_channel_cache.cpp
  test_session_histograms.cpp
  test_session_document.cpp
  test_session_render.cpp
  test_session_linking.cpp
)
target_include_directories(test_session PRIVATE ${PROJECT_SOURCE_DIR}/src/session)
