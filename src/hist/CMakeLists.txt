# SPDX-License-Identifier: MIT
add_library(volsig_hist STATIC
  range.cpp
  histogram.cpp
  outlier.cpp
  time_stats.cpp
  tail_sketch.cpp
  order_statistics.cpp
  exact_sum.cpp
)
target_link_libraries(volsig_hist PUBLIC volsig_core PRIVATE volsig_warnings)
