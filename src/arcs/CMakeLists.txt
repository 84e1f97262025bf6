# SPDX-License-Identifier: MIT
# Boundaries in the value × |∇f| histogram: the arc models and their Hough detection
# (docs/ARCS.md). Eigen's Levenberg–Marquardt and Boost.Math's erf_inv (header-only) stay
# in here.
find_package(Boost 1.74 REQUIRED)
add_library(volsig_arcs STATIC
  boundary_models.cpp
  detect_arcs.cpp
)
target_include_directories(volsig_arcs SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})
target_link_libraries(volsig_arcs PUBLIC volsig_hist PRIVATE Eigen3::Eigen TBB::tbb volsig_warnings)
