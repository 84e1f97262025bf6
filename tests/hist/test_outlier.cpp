// SPDX-License-Identifier: MIT
// The statistical outlier filter (METHODS.md §4): |f' − μ| > n·s with s the standard
// deviation (not the variance), thresholds derived by hand.
#include <tbb/global_control.h>

#include <cmath>
#include <random>

#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/histogram.hpp"

namespace volsig::hist {
namespace {

// 99 zeros and one 10: μ = 0.1, s = sqrt(E[x²] − μ²) = sqrt(1 − 0.01) = 0.994987...
// The 10 is 9.9 from μ; the zeros are 0.1 from it.
TEST(Outlier, HandExampleUsesStandardDeviation) {
  std::vector<float> v(100, 0.0f);
  v[99] = 10.0f;
  const double s = std::sqrt(0.99);
  const OutlierMask at99 = outlier_mask(v, 9.9);  // limit 9.85 < 9.9: dropped
  EXPECT_NEAR(at99.mean, 0.1, 1e-15);
  EXPECT_NEAR(at99.stddev, s, 1e-14);
  EXPECT_EQ(at99.dropped, 1u);
  EXPECT_EQ(at99.excluded[99], 1);
  EXPECT_EQ(at99.excluded[0], 0);
  // n = 9.96: n·s = 9.910 > 9.9 keeps it; a variance rule (n·0.99 = 9.860) would drop it.
  EXPECT_EQ(outlier_mask(v, 9.96).dropped, 0u);
  // With n small enough to reach the zeros (n·s < 0.1), everything goes.
  EXPECT_EQ(outlier_mask(v, 0.1).dropped, 100u);
}

TEST(Outlier, PlantedFarOutliersDroppedExactly) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> v(100000);
  for (auto& x : v) x = u(rng);
  const std::vector<std::size_t> planted{17, 4242, 50000, 77777, 99999};
  for (const auto i : planted) v[i] = 1000.0f;
  // By hand: μ ≈ 0.55, s ≈ 1000·sqrt(5/1e5) ≈ 7.07, so the n = 10 limit ≈ 70.7 lies far above
  // every uniform sample (≤ 1) and far below the planted 1000s.
  long double sum = 0, sum2 = 0;
  for (const float x : v) sum += x;
  const long double mu = sum / v.size();
  for (const float x : v) sum2 += (x - mu) * (x - mu);
  const long double s = std::sqrt(sum2 / v.size());
  ASSERT_GT(10 * s, 1.0L);
  ASSERT_LT(10 * s, 999.0L - mu);
  const OutlierMask m = outlier_mask(v, 10);
  EXPECT_NEAR(m.mean, static_cast<double>(mu), 1e-9);
  EXPECT_NEAR(m.stddev, static_cast<double>(s), 1e-9);
  EXPECT_EQ(m.dropped, planted.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    EXPECT_EQ(m.excluded[i] != 0, std::find(planted.begin(), planted.end(), i) != planted.end()) << i;
  // The mask removes exactly those from a histogram.
  const Axis a = make_axis(Quantity::gradmag, 64, {}, v, m.excluded);
  EXPECT_LE(a.max, 1.0);
  const Histogram h = histogram({a}, {v}, m.excluded);
  EXPECT_EQ(h.excluded, planted.size());
  EXPECT_EQ(h.samples, v.size() - planted.size());
}

TEST(Outlier, NonfiniteIgnoredConstantDropsNothing) {
  std::vector<float> v(1000, 2.5f);
  v[3] = std::nanf("");
  v[4] = INFINITY;
  const OutlierMask m = outlier_mask(v, 1e-6);
  EXPECT_EQ(m.dropped, 0u);
  EXPECT_EQ(m.mean, 2.5);
  EXPECT_EQ(m.stddev, 0.0);
  v[5] = 1e6f;
  const OutlierMask m2 = outlier_mask(v, 5);
  EXPECT_EQ(m2.dropped, 1u);
  EXPECT_EQ(m2.excluded[3], 0);  // NaN is never an outlier: histograms count it as non-finite
  EXPECT_EQ(m2.excluded[5], 1);
  EXPECT_EQ(outlier_mask(std::vector<float>{}, 3).dropped, 0u);
}

TEST(Outlier, IndependentOfThreadCount) {
  std::mt19937 rng(5);
  std::exponential_distribution<float> e(1.0f);
  std::vector<float> v(2'000'003);
  for (auto& x : v) x = e(rng);
  OutlierMask one;
  {
    tbb::global_control serial(tbb::global_control::max_allowed_parallelism, 1);
    one = outlier_mask(v, 6);
  }
  const OutlierMask many = outlier_mask(v, 6);
  EXPECT_EQ(one.mean, many.mean);  // bit for bit: fixed blocks reduced in order
  EXPECT_EQ(one.stddev, many.stddev);
  EXPECT_EQ(one.excluded, many.excluded);
  EXPECT_GT(one.dropped, 0u);
}

TEST(Outlier, RejectsBadN) {
  const std::vector<float> v{1, 2};
  EXPECT_THROW(outlier_mask(v, 0), Error);
  EXPECT_THROW(outlier_mask(v, -1), Error);
  EXPECT_THROW(outlier_mask(v, std::nan("")), Error);
}

}  // namespace
}  // namespace volsig::hist
