# SPDX-License-Identifier: MIT
volsig_add_test(volsig_study_tests LIBS volsig_study SOURCES
  test_metrics.cpp
  test_study_quick.cpp
  test_distinct_indices.cpp
)
