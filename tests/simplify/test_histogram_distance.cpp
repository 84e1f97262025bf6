// SPDX-License-Identifier: MIT
// L1 and EMD against closed forms: a unit mass moved by k bins, 1D distributions (the L1
// of the CDFs), and small 2D cases whose optimal transport is found by trying every
// assignment of equal unit masses.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "volsig/error.hpp"
#include "volsig/simplify.hpp"

namespace volsig::test {
namespace {

hist::Histogram grid(int nx, int ny) {
  hist::Histogram h;
  hist::Axis x, y;
  x.bins = nx, y.bins = ny;
  x.quantity = Quantity::value, y.quantity = Quantity::gradmag;
  h.axes = {x, y};
  h.counts.assign(static_cast<std::size_t>(nx * ny), 0);
  return h;
}

void put(hist::Histogram& h, int x, int y, std::uint64_t n) {
  h.counts[static_cast<std::size_t>(x + h.axes[0].bins * y)] += n;
  h.samples += n;
}

TEST(HistogramDistance, L1OfNormalisedCounts) {
  auto a = grid(4, 4), b = grid(4, 4);
  put(a, 0, 0, 3), put(a, 1, 1, 1);
  put(b, 0, 0, 2), put(b, 2, 2, 2);  // 1/2 and 1/2
  // |3/4 − 1/2| + |1/4 − 0| + |0 − 1/2| = 1
  EXPECT_NEAR(simplify::histogram_l1(a, b), 1.0, 1e-12);
  EXPECT_NEAR(simplify::histogram_l1(a, a), 0.0, 1e-15);
  // Scale does not matter: the histograms are normalised.
  auto c = grid(4, 4);
  put(c, 0, 0, 30), put(c, 1, 1, 10);
  EXPECT_NEAR(simplify::histogram_l1(a, c), 0.0, 1e-15);
  auto d = grid(5, 4);
  put(d, 0, 0, 1);
  EXPECT_THROW(simplify::histogram_l1(a, d), Error);
  EXPECT_THROW(simplify::histogram_l1(a, grid(4, 4)), Error);  // empty
}

TEST(HistogramDistance, EmdOfAMovedMassIsItsL1Distance) {
  const int n = 32;
  for (auto [dx, dy] : {std::pair{3, 0}, {0, 5}, {7, 11}, {31, 31}}) {
    auto a = grid(n, n), b = grid(n, n);
    put(a, 0, 0, 10), put(b, dx, dy, 10);
    EXPECT_NEAR(simplify::histogram_emd(a, b, n), static_cast<double>(dx + dy) / n, 1e-9) << dx << "," << dy;
  }
  // Re-binned: 64 bins summed into 32, a move of 4 fine bins is 2 coarse ones.
  auto a = grid(64, 64), b = grid(64, 64);
  put(a, 10, 10, 5), put(b, 14, 10, 5);
  EXPECT_NEAR(simplify::histogram_emd(a, b, 32), 2.0 / 32, 1e-9);
}

TEST(HistogramDistance, EmdInOneDimensionIsTheL1OfTheCdfs) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> count(0, 50);
  for (int trial = 0; trial < 10; ++trial) {
    // Along x only (one row): the 2D flow must find the 1D optimum.
    auto a = grid(16, 16), b = grid(16, 16);
    std::vector<double> pa(16), pb(16);
    for (int x = 0; x < 16; ++x) {
      const int na = count(rng) + 1, nb = count(rng) + 1;
      put(a, x, 3, static_cast<std::uint64_t>(na)), put(b, x, 3, static_cast<std::uint64_t>(nb));
      pa[static_cast<std::size_t>(x)] = na, pb[static_cast<std::size_t>(x)] = nb;
    }
    const double ta = std::accumulate(pa.begin(), pa.end(), 0.0), tb = std::accumulate(pb.begin(), pb.end(), 0.0);
    double cdf = 0, want = 0;
    for (int x = 0; x < 16; ++x) cdf += pa[static_cast<std::size_t>(x)] / ta - pb[static_cast<std::size_t>(x)] / tb, want += std::abs(cdf);
    EXPECT_NEAR(simplify::histogram_emd(a, b, 16), want / 16, 1e-6);
  }
}

TEST(HistogramDistance, EmdIsTheBestAssignmentOfUnitMasses) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> cell(0, 7);
  for (int trial = 0; trial < 20; ++trial) {
    const int k = 6;
    std::vector<std::pair<int, int>> from(k), to(k);
    auto a = grid(8, 8), b = grid(8, 8);
    for (int i = 0; i < k; ++i) {
      from[static_cast<std::size_t>(i)] = {cell(rng), cell(rng)};
      to[static_cast<std::size_t>(i)] = {cell(rng), cell(rng)};
      put(a, from[static_cast<std::size_t>(i)].first, from[static_cast<std::size_t>(i)].second, 1);
      put(b, to[static_cast<std::size_t>(i)].first, to[static_cast<std::size_t>(i)].second, 1);
    }
    // With equal unit masses an optimal transport is a permutation (Birkhoff).
    std::vector<int> p(k);
    std::iota(p.begin(), p.end(), 0);
    int best = 1 << 30;
    do {
      int cost = 0;
      for (int i = 0; i < k; ++i) {
        const auto& f = from[static_cast<std::size_t>(i)];
        const auto& t = to[static_cast<std::size_t>(p[static_cast<std::size_t>(i)])];
        cost += std::abs(f.first - t.first) + std::abs(f.second - t.second);
      }
      best = std::min(best, cost);
    } while (std::next_permutation(p.begin(), p.end()));
    // (Masses are rounded to 1e-8 of the whole: 1/6 is not a whole number of them.)
    EXPECT_NEAR(simplify::histogram_emd(a, b, 8), static_cast<double>(best) / k / 8, 1e-7);
    EXPECT_NEAR(simplify::histogram_emd(a, b, 8), simplify::histogram_emd(b, a, 8), 1e-12);
  }
}

}  // namespace
}  // namespace volsig::test
