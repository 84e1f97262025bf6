# SPDX-License-Identifier: MIT
volsig_add_test(volsig_simplify_tests LIBS volsig_simplify volsig_synth SOURCES
  test_tet_geometry.cpp
  test_histogram_distance.cpp
  test_simplify_mesh.cpp
)
