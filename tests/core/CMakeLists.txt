# SPDX-License-Identifier: MIT
volsig_add_test(volsig_core_tests LIBS volsig_core SOURCES
  test_scalars.cpp
  test_float_buffer.cpp
  test_geometry.cpp
  test_dataset.cpp
  test_atomic_file.cpp
  test_json_limits.cpp
  test_image.cpp
  test_huge_pages.cpp
)
