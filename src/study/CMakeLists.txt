# SPDX-License-Identifier: MIT
add_library(volsig_study STATIC
  metrics.cpp
  sections_sampling.cpp
  sections_reconstruction.cpp
  sections_filters.cpp
  sections_real_gradients.cpp
  conclusions.cpp
  study.cpp
  report.cpp
  sections_metrics.cpp
)
target_include_directories(volsig_study PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(volsig_study PUBLIC volsig_stats volsig_picture volsig_synth volsig_io
  PRIVATE nlohmann_json::nlohmann_json volsig_warnings)
