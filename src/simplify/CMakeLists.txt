# SPDX-License-Identifier: MIT
# Histogram-preserving simplification of tet meshes (docs/SIMPLIFY.md): half-edge
# collapses, their rules and cost, and the measures of what a simplification changed.
# Boost.Graph (header-only) solves the EMD's min-cost flow in here.
find_package(Boost 1.74 REQUIRED)
add_library(volsig_simplify STATIC
  collapse_mesh.cpp
  compare_meshes.cpp
  feature_zones.cpp
  histogram_distance.cpp
  interpolation_error.cpp
  simplify_mesh.cpp
  tet_geometry.cpp
)
target_include_directories(volsig_simplify PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_include_directories(volsig_simplify SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})
target_link_libraries(volsig_simplify PUBLIC volsig_deriv volsig_hist volsig_arcs volsig_tf PRIVATE TBB::tbb volsig_warnings)
