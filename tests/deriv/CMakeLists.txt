# SPDX-License-Identifier: MIT
volsig_add_test(volsig_deriv_tests LIBS volsig_deriv volsig_synth SOURCES
  test_grid_gradient.cpp
  test_grid_second.cpp
  test_grid_smoothing.cpp
  test_fused_histogram.cpp
  test_neighbours.cpp
  test_mesh_gradient.cpp
  test_mesh_conditioning.cpp
  test_mesh_second.cpp
  test_mesh_smoothing.cpp
)
target_link_libraries(volsig_deriv_tests PRIVATE volsig_io)
# The fused histogram's header is private to the library.
target_include_directories(volsig_deriv_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/deriv)
