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

}  // namespace volsig::test
