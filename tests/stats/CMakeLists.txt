# SPDX-License-Identifier: MIT
volsig_add_test(volsig_stats_tests LIBS volsig_stats volsig_synth SOURCES
  test_requests.cpp
  test_pipeline.cpp
)
