// SPDX-License-Identifier: MIT
// Time-varying statistics (METHODS.md §6): a hand-computed 3-step example, E = 0 counted as
// undefined, the time histogram's rows, and static/dynamic classification.
#include <cmath>
#include <random>

#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/time_stats.hpp"

namespace volsig::hist {
namespace {

ScalarField step(std::vector<float> v) {
  ScalarField f;  // the name stays empty: GCC 12 gives a false -Wrestrict on assigning one
  f.values = std::move(v);
  return f;
}

TEST(TimeStats, HandComputedThreeSteps) {
  // Samples across steps: {1,2,3}, {0,0,0}, {-1,1,0}, {2,2,2}, {4,NaN,1}, {-2,-4,-6}.
  const std::vector<ScalarField> steps{step({1, 0, -1, 2, 4, -2}), step({2, 0, 1, 2, std::nanf(""), -4}),
                                       step({3, 0, 0, 2, 1, -6})};
  const TimeStatistics t = time_statistics(steps);
  // {1,2,3}: E = 2, Var = 14/3 − 4 = 2/3, Cv = sqrt(2/3)/2.
  EXPECT_FLOAT_EQ(t.mean[0], 2.0f);
  EXPECT_FLOAT_EQ(t.variance[0], 2.0f / 3.0f);
  EXPECT_FLOAT_EQ(t.cov[0], static_cast<float>(std::sqrt(2.0 / 3.0) / 2.0));
  // E = 0: undefined CoV, counted (the variance is still defined).
  EXPECT_EQ(t.mean[1], 0.0f);
  EXPECT_TRUE(std::isnan(t.cov[1]));
  EXPECT_EQ(t.mean[2], 0.0f);
  EXPECT_FLOAT_EQ(t.variance[2], 2.0f / 3.0f);
  EXPECT_TRUE(std::isnan(t.cov[2]));
  // Constant: Var = 0, Cv = 0.
  EXPECT_EQ(t.variance[3], 0.0f);
  EXPECT_EQ(t.cov[3], 0.0f);
  // A NaN in the series.
  EXPECT_TRUE(std::isnan(t.mean[4]) && std::isnan(t.cov[4]));
  // {-2,-4,-6}: E = −4, Var = 56/3 − 16 = 8/3, Cv = sqrt(8/3)/(−4).
  EXPECT_FLOAT_EQ(t.cov[5], static_cast<float>(std::sqrt(8.0 / 3.0) / -4.0));
  EXPECT_EQ(t.undefined, 2u);
  EXPECT_EQ(t.nonfinite, 1u);
}

TEST(TimeStats, RejectsMismatchedSteps) {
  EXPECT_THROW(time_statistics({}), Error);
  EXPECT_THROW(time_statistics({step({1, 2}), step({1})}), Error);
  EXPECT_THROW(time_histogram({step({1, 2}), step({1})}, 8, {}), Error);
}

TEST(TimeStats, TimeHistogramRowsAreStepHistograms) {
  const std::vector<ScalarField> steps{step({0, 1, 1, 2}), step({2, 2, 3, 3}), step({4, 4, 4, 8})};
  const Histogram h = time_histogram(steps, 8, {});
  ASSERT_EQ(h.axes.size(), 2u);
  EXPECT_EQ(h.axes[0].min, 0);  // one value axis over every step
  EXPECT_EQ(h.axes[0].max, 8);
  EXPECT_EQ(h.axes[1].quantity, Quantity::time);
  EXPECT_EQ(h.axes[1].bins, 3);
  for (int t = 0; t < 3; ++t) {
    EXPECT_DOUBLE_EQ(h.axes[1].centre(t), t);
    EXPECT_EQ(h.axes[1].bin(t), t);
    const Histogram row = histogram({h.axes[0]}, {steps[static_cast<std::size_t>(t)].values});
    for (int x = 0; x < 8; ++x) EXPECT_EQ(h.at(x, t), row.at(x)) << x << "," << t;
  }
  EXPECT_EQ(h.at(7, 2), 1u);  // the max, 8, in the last bin
  EXPECT_EQ(h.samples, 12u);
  EXPECT_EQ(h.total(), 12u);
  const Histogram g = time_histogram(steps, 4, parse_range("0:4", "r"));
  EXPECT_EQ(g.out_of_range, 1u);  // the 8 is outside the given range
}

TEST(TimeStats, TotalVariationByHand) {
  Histogram h;
  h.axes = {Axis{.quantity = Quantity::value, .bins = 2},
            Axis{.quantity = Quantity::time, .bins = 3, .min = -0.5, .max = 2.5}};
  h.counts = {3, 1, 6, 2, 1, 3};  // rows (¾,¼), (¾,¼), (¼,¾)
  const Dynamics d = classify_dynamics(h, 0.6);
  EXPECT_DOUBLE_EQ(d.max_row_distance, 0.5);
  EXPECT_TRUE(d.is_static);
  EXPECT_FALSE(classify_dynamics(h, 0.5).is_static);
  EXPECT_THROW(classify_dynamics(Histogram{.axes = {Axis{}}}), Error);
}

TEST(TimeStats, ConstantSeriesStaticMovingSeriesDynamic) {
  std::mt19937 rng(9);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::vector<float> base(20000);
  for (auto& x : base) x = g(rng);
  std::vector<ScalarField> still, moving;
  for (int t = 0; t < 5; ++t) {
    still.push_back(step(base));
    std::vector<float> m = base;
    for (auto& x : m) x += 1.5f * static_cast<float>(t);  // the distribution drifts
    moving.push_back(step(m));
  }
  const Dynamics s = classify_dynamics(time_histogram(still, 64, {}));
  EXPECT_EQ(s.max_row_distance, 0.0);
  EXPECT_TRUE(s.is_static);
  const Dynamics m = classify_dynamics(time_histogram(moving, 64, {}));
  EXPECT_GT(m.max_row_distance, 0.4);
  EXPECT_FALSE(m.is_static);
  const TimeStatistics ts = time_statistics(still);
  EXPECT_EQ(ts.variance[0], 0.0f);  // clamped, not a rounding-negative
}

}  // namespace
}  // namespace volsig::hist
