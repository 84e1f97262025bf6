# SPDX-License-Identifier: MIT
volsig_add_test(volsig_arcs_tests LIBS volsig_arcs volsig_stats volsig_synth SOURCES
  test_boundary_models.cpp
  test_detect_arcs.cpp
)
