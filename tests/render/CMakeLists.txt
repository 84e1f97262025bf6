# SPDX-License-Identifier: MIT
volsig_add_test(test_render_grid LIBS volsig_render volsig_synth SOURCES
  test_camera.cpp
  test_image.cpp
  test_grid_renderer.cpp
)
volsig_add_test(test_render_mesh LIBS volsig_render volsig_synth SOURCES
  test_mesh_renderer.cpp
  test_grid_mesh_agreement.cpp
)
volsig_add_test(test_render_highlight LIBS volsig_render volsig_synth SOURCES
  test_channels.cpp
  test_highlight.cpp
)
volsig_add_test(test_render_scene LIBS volsig_render volsig_synth SOURCES
  test_scene.cpp
  test_cancel.cpp
)
