# SPDX-License-Identifier: MIT
# CGAL's headers stay in delaunay.cpp.
add_library(volsig_synth STATIC
  sphere.cpp
  point_sets.cpp
  delaunay.cpp
  marschner_lobb.cpp
  pulse.cpp
  nested_shells.cpp
)
target_link_libraries(volsig_synth PUBLIC volsig_core PRIVATE CGAL::CGAL TBB::tbb volsig_warnings)
