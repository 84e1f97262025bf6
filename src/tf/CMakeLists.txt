# SPDX-License-Identifier: MIT
# Transfer functions: the model and baking, documents (nlohmann::json stays
# here), ParaView interchange and presets, the automatic boundary TF, pictures and table
# files (Teem in table_nrrd.cpp only).
add_library(volsig_tf STATIC
  # model and baking
  space.cpp
  curve1d.cpp
  widgets.cpp
  operators.cpp
  range_map.cpp
  transition_curve.cpp
  document_model.cpp
  table.cpp
  bake.cpp
  bake_cache.cpp
  # documents, validation, undo/redo
  validate.cpp
  document_json.cpp
  editor.cpp
  patches.cpp
  document_file.cpp
  # interchange and presets
  colour_spaces.cpp
  paraview_preset.cpp
  presets.cpp
  # automatic boundary TF, pictures, table files
  emphasis.cpp
  auto_boundary.cpp
  arcs_tf.cpp
  plot_tf.cpp
  plot_timeline.cpp
  table_nrrd.cpp
  table_png.cpp
  # histograms of datasets over TF spaces (through the statistics pipeline)
  space_histogram.cpp
  # documents from documents (tf new, combine, keyframe)
  compose.cpp
  new_document.cpp
)
target_include_directories(volsig_tf PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(volsig_tf PUBLIC volsig_stats volsig_arcs volsig_picture volsig_hist volsig_core
  PRIVATE nlohmann_json::nlohmann_json volsig_teem TBB::tbb volsig_warnings)
