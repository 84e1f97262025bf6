// SPDX-License-Identifier: MIT
// Section 2's random nodes: a subset (no node twice), below n, and uniform (each index of
// a small range is chosen about equally often over many draws).
#include <gtest/gtest.h>

#include <set>

#include "study/sections.hpp"

namespace volsig::study::detail {
namespace {

TEST(DistinctIndices, AreDistinctAndInRange) {
  std::mt19937_64 rng(5);
  const auto v = distinct_indices(rng, 128ull * 128 * 128, 100000);
  ASSERT_EQ(v.size(), 100000u);
  const std::set<std::uint64_t> unique(v.begin(), v.end());
  EXPECT_EQ(unique.size(), v.size());
  EXPECT_LT(*unique.rbegin(), 128ull * 128 * 128);
  // Taking every index leaves none out.
  const auto all = distinct_indices(rng, 50, 50);
  EXPECT_EQ(std::set<std::uint64_t>(all.begin(), all.end()).size(), 50u);
}

TEST(DistinctIndices, AreUniform) {
  // 3 of 10, 20000 times: each index is in the subset with probability 3/10; the count's
  // standard deviation is √(20000·0.3·0.7) ≈ 65, so 6000 ± 400 fails a biased draw only.
  std::mt19937_64 rng(9);
  std::vector<int> count(10, 0);
  for (int r = 0; r < 20000; ++r)
    for (std::uint64_t i : distinct_indices(rng, 10, 3)) ++count[i];
  for (int c : count) EXPECT_NEAR(c, 6000, 400);
}

}  // namespace
}  // namespace volsig::study::detail
