# SPDX-License-Identifier: MIT
volsig_add_test(volsig_hist_tests LIBS volsig_hist SOURCES
  test_range.cpp
  test_histogram.cpp
  test_outlier.cpp
  test_time_stats.cpp
  test_robust_range.cpp
  test_exact_sum.cpp
)
