// SPDX-License-Identifier: MIT
#pragma once
// Two histograms equal bin for bin: the same axes (quantity, bins, exact range), counts and
// bookkeeping. For tests that compare two paths to the same histogram.
#include <gtest/gtest.h>

#include <string>

#include "volsig/histogram.hpp"

namespace volsig::test {

inline void expect_same_histogram(const hist::Histogram& a, const hist::Histogram& b) {
  ASSERT_EQ(a.axes.size(), b.axes.size());
  for (std::size_t i = 0; i < a.axes.size(); ++i) {
    SCOPED_TRACE("axis " + std::to_string(i));
    EXPECT_EQ(a.axes[i].quantity, b.axes[i].quantity);
    EXPECT_EQ(a.axes[i].bins, b.axes[i].bins);
    EXPECT_EQ(a.axes[i].min, b.axes[i].min);
    EXPECT_EQ(a.axes[i].max, b.axes[i].max);
  }
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.out_of_range, b.out_of_range);
  EXPECT_EQ(a.nonfinite, b.nonfinite);
  EXPECT_EQ(a.excluded, b.excluded);
  EXPECT_EQ(a.counts, b.counts);
}

// The first difference between two histograms, or "" when they are the same bit for bit.
inline std::string histogram_difference(const hist::Histogram& a, const hist::Histogram& b) {
  if (a.axes.size() != b.axes.size()) return "axis count";
  for (std::size_t i = 0; i < a.axes.size(); ++i) {
    const hist::Axis &x = a.axes[i], &y = b.axes[i];
    if (x.quantity != y.quantity || x.bins != y.bins || x.min != y.min || x.max != y.max ||
        x.exact_min != y.exact_min || x.exact_max != y.exact_max || x.clipped != y.clipped)
      return "axis " + std::to_string(i) + ": [" + std::to_string(x.min) + ", " + std::to_string(x.max) +
             "] against [" + std::to_string(y.min) + ", " + std::to_string(y.max) + "]";
  }
  if (a.counts != b.counts) {
    std::size_t c = 0;
    while (c < a.counts.size() && c < b.counts.size() && a.counts[c] == b.counts[c]) ++c;
    return "counts, first at cell " + std::to_string(c);
  }
  if (a.samples != b.samples || a.out_of_range != b.out_of_range || a.nonfinite != b.nonfinite ||
      a.excluded != b.excluded)
    return "totals";
  if (a.overflow != b.overflow || a.underflow != b.underflow) return "edge rows";
  return "";
}

}  // namespace volsig::test
