# SPDX-License-Identifier: MIT
volsig_add_test(volsig_synth_tests LIBS volsig_synth SOURCES
  test_sphere.cpp
  test_point_sets.cpp
  test_delaunay.cpp
  test_marschner_lobb.cpp
  test_pulse.cpp
)
