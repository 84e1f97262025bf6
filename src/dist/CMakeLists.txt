# SPDX-License-Identifier: MIT
# The MPI/DIY layer is compiled as C++17: vtkdiy2's headers do not build as C++20.
add_library(volsig_dist_layer STATIC diy_layer.cpp)
set_target_properties(volsig_dist_layer PROPERTIES CXX_STANDARD 17)
target_include_directories(volsig_dist_layer SYSTEM PRIVATE ${VOLSIG_DIY2_INCLUDE_DIR})
if(VOLSIG_MPI)
  target_link_libraries(volsig_dist_layer PUBLIC MPI::MPI_C)
else()
  target_compile_definitions(volsig_dist_layer PRIVATE DIY_NO_MPI)
endif()
target_link_libraries(volsig_dist_layer PRIVATE volsig_warnings volsig_sanitize)
# vtkdiy2's mpi/optional.hpp keeps an MPI status in an unaligned char buffer (a store UBSan
# reports as misaligned; harmless on x86, where the layer runs): that one check is off for
# the file that includes DIY, as source options follow the sanitizer's.
if(VOLSIG_SANITIZE)
  set_source_files_properties(diy_layer.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=alignment)
endif()

add_library(volsig_dist STATIC
  world.cpp
  grid_source.cpp
  box_reader.cpp
  unit_histogram.cpp
  grid_histogram.cpp
  grid_derive.cpp
  grid_render.cpp
  mesh_source.cpp
  mesh_blocks.cpp
  mesh_histogram.cpp
)
target_include_directories(volsig_dist PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(volsig_dist PUBLIC volsig_stats volsig_io volsig_synth volsig_render
  PRIVATE volsig_dist_layer volsig_warnings)
