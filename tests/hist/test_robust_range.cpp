// SPDX-License-Identifier: MIT
// The robust automatic range of |∇f| and f'' axes (METHODS.md §5) on samples whose answer
// follows from their construction: a heavy tail is cut at the bulk's top, within the
// sketch's key width, and lands in the overflow row; a short tail, a value axis, a small
// sample and an exact range are left whole. Overflow rows against a direct count.
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "support/test_support.hpp"
#include "volsig/histogram.hpp"

namespace volsig::hist {
namespace {

using Kind = RangeSpec::Kind;
constexpr double kKeyWidth = 1.0 / 128;  // the sketch's relative resolution, 2^-7

// n − tail samples evenly over [0, 1), then `tail` samples spread log-evenly over
// [first, last].
std::vector<float> bulk_and_tail(std::size_t n, std::size_t tail, double first, double last) {
  std::vector<float> v;
  for (std::size_t i = 0; i + tail < n; ++i) v.push_back(static_cast<float>(double(i) / double(n)));
  for (std::size_t i = 0; i < tail; ++i)
    v.push_back(static_cast<float>(first * std::pow(last / first, tail > 1 ? double(i) / double(tail - 1) : 0)));
  return v;
}

double largest_below(const std::vector<float>& v, double limit) {
  double m = -INFINITY;
  for (float x : v)
    if (x < limit) m = std::max(m, double(x));
  return m;
}

TEST(RobustRange, AHeavyTailIsCutAtTheTopOfTheBulk) {
  // 40 samples from 10 to 10^6 over a bulk of 99,960 in [0, 1): the budget of each end is
  // ⌊0.05% · 100,000⌋ = 50, so the whole tail is cut and the axis ends at the bulk's top.
  const std::vector<float> v = bulk_and_tail(100000, 40, 10, 1e6);
  const double bulk_top = largest_below(v, 2);
  const Axis a = make_axis(Quantity::gradmag, 256, {}, v);
  EXPECT_TRUE(a.clipped);
  EXPECT_GE(a.max, bulk_top);
  EXPECT_LE(a.max, bulk_top * (1 + kKeyWidth));
  EXPECT_EQ(a.exact_max, 1e6);
  EXPECT_EQ(a.min, 0.0);  // the lower end has no tail: it stays put

  const Histogram h = histogram({a}, {v});
  ASSERT_EQ(h.overflow.size(), 1u);
  EXPECT_EQ(h.overflow[0], 40u);
  EXPECT_TRUE(h.underflow.empty());
  EXPECT_EQ(h.samples, v.size() - 40);
  EXPECT_EQ(h.out_of_range, 40u);
}

TEST(RobustRange, ATailLongerThanTheBudgetIsCutOnlyByTheBudget) {
  // 200 tail samples: at most 50 may be cut, so the axis ends inside the tail, at the upper
  // edge of the key holding the 51st largest sample; at most 50 samples lie above it.
  const std::vector<float> v = bulk_and_tail(100000, 200, 10, 1e6);
  const Axis a = make_axis(Quantity::gradmag, 256, {}, v);
  std::vector<float> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  const double x51 = sorted[sorted.size() - 51];
  EXPECT_TRUE(a.clipped);
  EXPECT_GE(a.max, x51);
  EXPECT_LE(a.max, x51 * (1 + kKeyWidth));
  const Histogram h = histogram({a}, {v});
  EXPECT_LE(h.overflow_total(), 50u);
  std::uint64_t above = 0;
  for (float x : v) above += x > a.max;
  EXPECT_EQ(h.overflow_total(), above);
}

TEST(RobustRange, AShortTailOrASmallSampleIsKept) {
  // The tail ends at 1.5, under twice the bulk's top: no vanishing tail.
  const std::vector<float> near = bulk_and_tail(100000, 40, 1.2, 1.5);
  const Axis a = make_axis(Quantity::gradmag, 256, {}, near);
  EXPECT_FALSE(a.clipped);
  EXPECT_EQ(a.max, double(1.5f));
  // 1,999 samples: ⌊0.05% · n⌋ = 0, nothing may be cut.
  const std::vector<float> small = bulk_and_tail(1999, 1, 1e6, 1e6);
  EXPECT_FALSE(make_axis(Quantity::gradmag, 64, {}, small).clipped);
  EXPECT_EQ(make_axis(Quantity::gradmag, 64, {}, small).max, 1e6);
}

TEST(RobustRange, ValueAxesAndExactRangesAreNeverCut) {
  const std::vector<float> v = bulk_and_tail(100000, 40, 10, 1e6);
  for (const Quantity q : {Quantity::value, Quantity::cov}) {
    const Axis a = make_axis(q, 256, {}, v);
    EXPECT_FALSE(a.clipped) << quantity_name(q);
    EXPECT_EQ(a.max, 1e6) << quantity_name(q);
  }
  EXPECT_EQ(parse_range("exact", "--range-y").kind, Kind::exact);
  for (const Quantity q : {Quantity::gradmag, Quantity::d2}) {
    const Axis a = make_axis(q, 256, {.kind = Kind::exact}, v);
    EXPECT_FALSE(a.clipped) << quantity_name(q);
    EXPECT_EQ(a.max, 1e6) << quantity_name(q);
    EXPECT_EQ(a.exact_max, 1e6) << quantity_name(q);
  }
  // A gradient axis starts at 0 for automatic and exact ranges alike.
  std::vector<float> shifted = v;
  for (float& x : shifted) x += 5;
  EXPECT_EQ(make_gradient_axis(64, {.kind = Kind::exact}, shifted).min, 0.0);
  EXPECT_EQ(make_gradient_axis(64, {}, shifted).min, 0.0);
  EXPECT_EQ(make_axis(Quantity::gradmag, 64, {.kind = Kind::exact}, shifted).min, 5.0);
}

TEST(RobustRange, BothEndsOfASignedAxisAreCutOnTheirOwn) {
  // f'': a bulk over [−0.99, 0.99) with 20 samples far below and 30 far above; each end's
  // budget is 50, so each tail is cut, into the underflow and overflow rows of a 1D
  // histogram. (Not ±1: there a float's exponent changes, and −1 would have a sketch key
  // to itself, which the budget would cut too.)
  std::vector<float> v;
  const std::size_t n = 100000;
  for (std::size_t i = 0; i < n - 50; ++i)
    v.push_back(static_cast<float>(0.99 * (2.0 * double(i) / double(n - 50) - 1)));
  const double bulk_bottom = v.front();
  for (int i = 0; i < 20; ++i) v.push_back(static_cast<float>(-1e5 * (1 + i)));
  for (int i = 0; i < 30; ++i) v.push_back(static_cast<float>(1e4 * (1 + i)));
  const Axis a = make_axis(Quantity::d2, 128, {}, v);
  EXPECT_TRUE(a.clipped);
  EXPECT_LE(a.min, bulk_bottom);
  EXPECT_GE(a.min, bulk_bottom * (1 + kKeyWidth));
  const double bulk_top = largest_below(v, 2);
  EXPECT_GE(a.max, bulk_top);
  EXPECT_LE(a.max, bulk_top * (1 + kKeyWidth));
  const Histogram h = histogram({a}, {v});
  EXPECT_EQ(h.overflow_total(), 30u);
  EXPECT_EQ(h.underflow_total(), 20u);
  // Where the bulk sits well inside its tails' reach from 0 (tails under twice as far out),
  // nothing is cut.
  for (float& x : v)
    if (std::abs(x) > 2) x = x > 0 ? 1.9f : -1.9f;
  EXPECT_FALSE(make_axis(Quantity::d2, 128, {}, v).clipped);
}

TEST(RobustRange, NonFiniteAndExcludedSamplesAreNotCounted) {
  // The tail is masked out: what is left has no tail, so nothing is cut.
  std::vector<float> v = bulk_and_tail(100000, 40, 10, 1e6);
  std::vector<std::uint8_t> mask(v.size(), 0);
  for (std::size_t i = v.size() - 40; i < v.size(); ++i) mask[i] = 1;
  for (std::size_t i = 0; i < 1000; ++i) v.push_back(std::numeric_limits<float>::infinity());
  mask.resize(v.size(), 0);
  const Axis a = make_axis(Quantity::gradmag, 64, {}, v, mask);
  EXPECT_FALSE(a.clipped);
  EXPECT_EQ(a.max, largest_below(v, 2));
}

// The overflow and underflow rows of a 2D histogram against a direct count over x bins.
TEST(OverflowRows, CountTheSamplesBeyondTheLastAxisPerBinOfTheFirst) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> x(-0.2f, 1.2f), y(-3.0f, 13.0f);
  std::vector<float> xs(50000), ys(xs.size());
  for (std::size_t i = 0; i < xs.size(); ++i) xs[i] = x(rng), ys[i] = y(rng);
  xs[5] = std::numeric_limits<float>::quiet_NaN();
  const Axis ax{.quantity = Quantity::value, .bins = 10, .min = 0, .max = 1};
  const Axis ay{.quantity = Quantity::gradmag, .bins = 8, .min = 0, .max = 10};
  const Histogram h = histogram({ax, ay}, {xs, ys});
  std::vector<std::uint64_t> over(10, 0), under(10, 0);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (!(xs[i] >= 0 && xs[i] <= 1)) continue;
    const int b = std::min(9, static_cast<int>(double(xs[i]) * 10));
    if (ys[i] > 10) ++over[static_cast<std::size_t>(b)];
    if (ys[i] < 0) ++under[static_cast<std::size_t>(b)];
  }
  EXPECT_EQ(h.overflow, over);
  EXPECT_EQ(h.underflow, under);
  std::uint64_t outside_x = 0;
  for (float v : xs) outside_x += std::isfinite(v) && !(v >= 0 && v <= 1);
  EXPECT_EQ(h.out_of_range, outside_x + h.overflow_total() + h.underflow_total());
  // Nothing beyond: no rows.
  const Histogram inside = histogram({ax, {.quantity = Quantity::gradmag, .bins = 8, .min = -3, .max = 13}}, {xs, ys});
  EXPECT_TRUE(inside.overflow.empty());
  EXPECT_TRUE(inside.underflow.empty());
}

}  // namespace
}  // namespace volsig::hist
