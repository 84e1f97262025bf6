# SPDX-License-Identifier: MIT
add_library(volsig_deriv STATIC
  registry.cpp
  grid_gradient.cpp
  grid_second.cpp
  grid_smoothing.cpp
  fused_histogram.cpp
  neighbours.cpp
  mesh_gradient.cpp
  mesh_second.cpp
  mesh_smoothing.cpp
  sample_gradient.cpp
)
target_include_directories(volsig_deriv PRIVATE ${PROJECT_SOURCE_DIR}/src
  ${NANOFLANN_INCLUDE_DIR})
target_link_libraries(volsig_deriv PUBLIC volsig_hist PRIVATE Eigen3::Eigen volsig_warnings)
target_sources(volsig_deriv PRIVATE grid_stencil_tables.cpp)
# The gradient row kernel and |∇f| vectorise only without errno from sqrt (IEEE sqrt is
# correctly rounded either way, so results do not change).
set_source_files_properties(grid_gradient.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
target_sources(volsig_deriv PRIVATE fused_background.cpp)
