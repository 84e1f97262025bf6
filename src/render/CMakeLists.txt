# SPDX-License-Identifier: MIT
# Rendering: camera, grid and tetrahedral ray casters, highlight. oneTBB for the
# tiles.
add_library(volsig_render STATIC
  camera.cpp
  image.cpp
  tiles.cpp
  sampling.cpp
  grid_renderer.cpp
  macro_cells.cpp
  mesh_renderer.cpp
  boundary_bvh.cpp
  mesh_skip.cpp
  channels.cpp
  highlight.cpp
  scene.cpp
)
target_include_directories(volsig_render PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(volsig_render PUBLIC volsig_tf volsig_stats volsig_picture volsig_core
  PRIVATE TBB::tbb volsig_warnings)
