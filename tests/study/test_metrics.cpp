// SPDX-License-Identifier: MIT
// The study's building blocks (METHODS.md §9 gap fraction, §10 metrics) on hand-made
// inputs whose answers are known by construction.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "study/sections.hpp"
#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/study.hpp"

namespace volsig::study {
namespace {

hist::Histogram empty_hist(int nx, int ny) {
  hist::Histogram h;
  h.axes = {hist::Axis{Quantity::value, nx, 0, 1}, hist::Axis{Quantity::gradmag, ny, 0, 1}};
  h.counts.assign(static_cast<std::size_t>(nx * ny), 0);
  return h;
}

// Marks every bin the curve passes through, sampled far more densely than gap_fraction.
void fill_curve(hist::Histogram& h, double (*curve)(double), double x0, double x1) {
  const int nx = h.axes[0].bins;
  for (int i = 0; i <= 200000; ++i) {
    const double x = i / 200000.0;
    if (x < x0 || x > x1) continue;
    const int bx = h.axes[0].bin(x), by = h.axes[1].bin(curve(x));
    if (bx >= 0 && by >= 0) h.counts[static_cast<std::size_t>(bx + nx * by)] = 1;
  }
}

double arc(double x) { return 4 * x * (1 - x); }
double steep(double x) { return std::sqrt(x); }  // vertical tangent at 0, like the sphere's feet

TEST(StudyMetricsGap, FullArcHasNoGaps) {
  hist::Histogram h = empty_hist(64, 64);
  fill_curve(h, arc, 0, 1);
  EXPECT_EQ(gap_fraction(h, arc), 0.0);
  hist::Histogram s = empty_hist(64, 64);
  fill_curve(s, steep, 0, 1);
  EXPECT_EQ(gap_fraction(s, steep), 0.0);
}

TEST(StudyMetricsGap, EmptyHistogramIsAllGap) {
  EXPECT_EQ(gap_fraction(empty_hist(32, 32), arc), 1.0);
}

TEST(StudyMetricsGap, HalfEmptyArcIsHalf) {
  // A constant curve y = 0.5 crosses exactly one bin per column: filling the left half of
  // the columns leaves half of the curve's bins empty.
  hist::Histogram h = empty_hist(64, 64);
  const int row = h.axes[1].bin(0.5);
  for (int bx = 0; bx < 32; ++bx) h.counts[static_cast<std::size_t>(bx + 64 * row)] = 1;
  EXPECT_DOUBLE_EQ(gap_fraction(h, [](double) { return 0.5; }), 0.5);
}

TEST(StudyMetricsGap, CurveOutsideRangeIsNotPartOfIt) {
  hist::Histogram h = empty_hist(16, 16);
  for (int bx = 0; bx < 8; ++bx) h.counts[static_cast<std::size_t>(bx + 16 * 3)] = 1;
  // Left half at y = 0.2 (filled), right half above the y range: not counted.
  EXPECT_EQ(gap_fraction(h, [](double x) { return x < 0.5 ? 0.2 : 5.0; }), 0.0);
}

TEST(StudyMetricsGap, DetectedArcCountsEmptyColumnsBetweenFeet) {
  hist::Histogram h = empty_hist(10, 10);
  for (int bx : {2, 3, 5, 7}) h.counts[static_cast<std::size_t>(bx + 10 * 4)] = 1;
  h.counts[9] = 5;  // the lowest row is skipped (flat regions pile up there)
  // Feet at columns 2 and 7: 6 columns, 4 and 6 empty.
  EXPECT_DOUBLE_EQ(detected_arc_gap_fraction(h, 1), 2.0 / 6.0);
  EXPECT_EQ(detected_arc_gap_fraction(empty_hist(4, 4), 1), 0.0);
}

TEST(StudyMetricsSummary, MatchesHandComputedValues) {
  const std::vector<double> v{4, 1, 3, 2, std::nan(""), 5};
  const Summary s = summarize(v, 2);
  EXPECT_EQ(s.count, 5u);
  EXPECT_EQ(s.excluded, 3u);  // 2 given + 1 NaN
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.max, 5);
  EXPECT_DOUBLE_EQ(s.mean, 3);
  EXPECT_DOUBLE_EQ(s.median, 3);
  EXPECT_DOUBLE_EQ(s.p99, 4.96);  // numpy.percentile([1..5], 99), linear: 1 + 0.99·4
  const std::vector<double> even{1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(summarize(even).median, 2.5);
  const Summary none = summarize(std::vector<double>{});
  EXPECT_EQ(none.count, 0u);
}

TEST(StudyMetricsGradient, HandVectorsAndZeroMagnitudeExclusions) {
  const std::vector<float> ax{1, 0, 3, 0}, ay{0, 2, 0, 0}, az{0, 0, 4, 0};
  const std::vector<float> rx{2, 0, 0, 1}, ry{0, 0, 0, 0}, rz{0, 0, 5, 0};
  const GradientMetrics m = gradient_metrics(ax, ay, az, rx, ry, rz);
  EXPECT_DOUBLE_EQ(m.dm[0], 1);
  EXPECT_DOUBLE_EQ(m.rm[0], 0.5);
  EXPECT_DOUBLE_EQ(m.ldv[0], 1);
  EXPECT_DOUBLE_EQ(m.dp[0], 1);
  // Reconstructed zero: DM and LDV defined, RM and DP not.
  EXPECT_DOUBLE_EQ(m.dm[1], 2);
  EXPECT_DOUBLE_EQ(m.ldv[1], 2);
  EXPECT_TRUE(std::isnan(m.rm[1]));
  EXPECT_TRUE(std::isnan(m.dp[1]));
  // (3,0,4) against (0,0,5): same magnitude, cos = 4/5, difference |(3,0,−1)|.
  EXPECT_DOUBLE_EQ(m.dm[2], 0);
  EXPECT_DOUBLE_EQ(m.rm[2], 1);
  EXPECT_DOUBLE_EQ(m.dp[2], 0.8);
  EXPECT_DOUBLE_EQ(m.ldv[2], std::sqrt(10.0));
  // Analytic zero.
  EXPECT_TRUE(std::isnan(m.dp[3]));
  const Summary dp = summarize(m.dp);
  EXPECT_EQ(dp.count + dp.excluded, 4u);
  EXPECT_EQ(dp.excluded, 2u);
}

TEST(StudyMetricsGradient, RotatedVectorGivesCosine) {
  for (const double theta : {0.1, 0.7, 1.5, 2.5, 3.1}) {
    const std::vector<float> ax{2}, ay{0}, az{0};
    const std::vector<float> rx{static_cast<float>(3 * std::cos(theta))},
        ry{static_cast<float>(3 * std::sin(theta))}, rz{0};
    const GradientMetrics m = gradient_metrics(ax, ay, az, rx, ry, rz);
    EXPECT_NEAR(m.dp[0], std::cos(theta), 1e-6) << theta;
    EXPECT_NEAR(m.rm[0], 2.0 / 3.0, 1e-6);
  }
}

TEST(StudyMetricsCurve, SecondDerivativeArcFollowsTheSphere) {
  // The f'' arc as a function of f (METHODS.md §9) must reproduce d²f/dr² at the point
  // with that value, on both sides of the boundary.
  for (const double w : {0.05, 0.09375, 0.2}) {
    synth::BlurredSphere sphere;
    sphere.width = w;
    for (const double t : {-2.5, -1.0, -0.3, 0.2, 0.7, 1.9}) {
      const Vec3 p{sphere.centre[0], sphere.centre[1] + sphere.radius + w * t / 12, sphere.centre[2]};
      const double expected = sphere.second_derivative(p);
      EXPECT_NEAR(detail::d2_at_value(sphere, sphere.value(p)), expected,
                  1e-6 * detail::max_d2(w))
          << "b = " << w << ", t = " << t;
    }
    EXPECT_NEAR(detail::max_gradmag(w), sphere.gradient_magnitude_at_value(0.5), 1e-9);
  }
}

TEST(StudyMetricsGradient, MismatchedLengthsThrow) {
  const std::vector<float> a{1}, b{1, 2};
  EXPECT_THROW(gradient_metrics(a, a, a, b, b, b), Error);
}

}  // namespace
}  // namespace volsig::study
