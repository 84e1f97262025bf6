# SPDX-License-Identifier: MIT
add_library(volsig_core STATIC
  error.cpp
  scalars.cpp
  float_buffer.cpp
  geometry.cpp
  face_adjacency.cpp
  grid_to_tets.cpp
  dataset.cpp
  atomic_file.cpp
  json_limits.cpp
  summary.cpp
  summary_json.cpp
  quantity.cpp
  image.cpp
  huge_pages.cpp
)
target_include_directories(volsig_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(volsig_core PUBLIC TBB::tbb PRIVATE nlohmann_json::nlohmann_json volsig_warnings)
target_link_libraries(volsig_core PUBLIC volsig_sanitize)
