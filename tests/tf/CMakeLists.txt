# SPDX-License-Identifier: MIT
volsig_add_test(test_tf_model LIBS volsig_tf SOURCES
  test_curve1d.cpp
  test_widgets.cpp
  test_ensemble.cpp
  test_reduction.cpp
  test_range_map.cpp
  test_transition_curve.cpp
  test_timeline.cpp
  test_bake_cache.cpp
  test_compose.cpp
)
volsig_add_test(test_tf_document LIBS volsig_tf SOURCES
  test_validate.cpp
  test_document_json.cpp
  test_editor.cpp
)
volsig_add_test(test_tf_interchange LIBS volsig_tf SOURCES
  test_colour_spaces.cpp
  test_paraview_preset.cpp
  test_presets.cpp
  paraview_python.cpp
)
volsig_add_test(test_tf_auto LIBS volsig_tf volsig_stats volsig_synth SOURCES
  test_auto_boundary.cpp
  test_arcs_tf.cpp
  test_tf_histogram.cpp
  test_tf_picture.cpp
  test_table_files.cpp
)
