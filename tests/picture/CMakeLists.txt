# SPDX-License-Identifier: MIT
volsig_add_test(volsig_picture_tests LIBS volsig_picture PNG::PNG SOURCES
  test_colormap.cpp
  test_render_histogram.cpp
  test_writers.cpp
)
