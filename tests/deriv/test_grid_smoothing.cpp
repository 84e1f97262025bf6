// SPDX-License-Identifier: MIT
// Grid smoothing (METHODS.md §3): normalised weights, linear fields preserved, the white
// noise variance factor, levels composing like Gaussian variances, determinism.
#include <tbb/global_control.h>

#include <cmath>
#include <numeric>

#include "deriv/grid_fields.hpp"
#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/smoothing.hpp"

namespace volsig::test {
namespace {

using deriv::GridKernel;
using deriv::GridSmoothing;

const GridSmoothing kDefault{};
const GridSmoothing kSmall3{.kernel = GridKernel::small3};

TEST(GridSmoothing, ConstantFieldStaysConstant) {
  const auto g = make_grid({9, 8, 7}, {0.5, 1, 2});
  const std::vector<float> v(g.node_count(), 2.5f);
  for (const auto& o : {kDefault, kSmall3, GridSmoothing{.sigma = 1.3, .cutoff = 4, .levels = 3}})
    for (const float x : deriv::smooth_grid(g, v, o)) ASSERT_NEAR(x, 2.5f, 2e-6);
}

// A symmetric kernel with weights summing to 1 maps a + b·m to a: linear fields are kept
// wherever the kernel (levels × radius) does not reach a border.
TEST(GridSmoothing, LinearFieldStaysLinearInTheInterior) {
  const auto g = make_grid({20, 18, 16}, {0.5, 1, 2});
  const auto f = [](const Vec3& p) { return 1 + 0.5 * p[0] - 0.25 * p[1] + 0.125 * p[2]; };
  const auto v = sample(g, f);
  for (const auto& o : {kDefault, GridSmoothing{.kernel = GridKernel::small3, .levels = 2}}) {
    const auto s = deriv::smooth_grid(g, v, o);
    const std::int64_t margin = o.kernel == GridKernel::small3 ? 2 : 3;
    for (std::int64_t k = 0; k < 16; ++k)
      for (std::int64_t j = 0; j < 18; ++j)
        for (std::int64_t i = 0; i < 20; ++i)
          if (interior(g, i, j, k, margin)) {
            ASSERT_NEAR(s[g.index(i, j, k)], f(g.position(i, j, k)), 1e-5);
          }
  }
}

// For independent samples of variance s², one pass with weights w gives s²·Σw² per axis,
// so three separable passes give s²·(Σw²)³ away from the borders.
TEST(GridSmoothing, WhiteNoiseVarianceShrinksByTheAnalyticFactor) {
  const auto g = make_grid({100, 100, 100}, {1, 1, 1});
  const auto v = white_noise(g.node_count(), 31);  // uniform on [−1, 1]: variance 1/3
  struct Case {
    GridSmoothing o;
    std::vector<double> w;
  };
  std::vector<double> gw;
  for (int m = -3; m <= 3; ++m) gw.push_back(std::exp(-m * m / 8.0));
  const double gs = std::accumulate(gw.begin(), gw.end(), 0.0);
  for (double& x : gw) x /= gs;
  for (const Case& c : {Case{kSmall3, {0.25, 0.5, 0.25}}, Case{kDefault, gw}}) {
    const auto s = deriv::smooth_grid(g, v, c.o);
    double sum = 0, sum2 = 0, count = 0;
    for (std::int64_t k = 3; k < 97; ++k)
      for (std::int64_t j = 3; j < 97; ++j)
        for (std::int64_t i = 3; i < 97; ++i) {
          const double x = s[g.index(i, j, k)];
          sum += x, sum2 += x * x, ++count;
        }
    const double var = sum2 / count - (sum / count) * (sum / count);
    double w2 = 0;
    for (const double x : c.w) w2 += x * x;
    const double expected = (1.0 / 3.0) * w2 * w2 * w2;
    EXPECT_NEAR(var / expected, 1.0, 0.05) << "expected variance " << expected;
  }
}

// Gaussian variances add: two levels of σ are one level of σ√2 (with cut-offs wide enough
// that truncation does not matter: 5σ). On an impulse that is the filter itself.
TEST(GridSmoothing, LevelsComposeLikeGaussianVariances) {
  const auto g = make_grid({41, 41, 41}, {1, 1, 1});
  std::vector<float> v(g.node_count(), 0.0f);
  v[g.index(20, 20, 20)] = 1.0f;
  const double sigma = 1.5;
  const auto two = deriv::smooth_grid(g, v, {.sigma = sigma, .cutoff = 5 * sigma, .levels = 2});
  const auto one = deriv::smooth_grid(
      g, v, {.sigma = sigma * std::sqrt(2.0), .cutoff = 10 * sigma, .levels = 1});
  double peak = 0, diff = 0;
  for (std::size_t n = 0; n < v.size(); ++n) {
    peak = std::max(peak, double(one[n]));
    diff = std::max(diff, std::abs(double(one[n]) - two[n]));
  }
  // Sampling a Gaussian at integers is not exactly closed under convolution; for σ ≥ 1.5
  // the discrepancy is a small fraction of the peak.
  EXPECT_LT(diff / peak, 0.01);
  EXPECT_NEAR(std::accumulate(two.begin(), two.end(), 0.0), 1.0, 1e-5);
}

TEST(GridSmoothing, ThreadCountIndependentAndValidated) {
  const auto g = make_grid({30, 31, 29}, {1, 1, 1});
  const auto v = white_noise(g.node_count(), 32);
  std::vector<float> one;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = deriv::smooth_grid(g, v, kDefault);
  }
  EXPECT_EQ(one, deriv::smooth_grid(g, v, kDefault));
  EXPECT_EQ(deriv::smooth_grid(g, v, {.levels = 0}), v);
  EXPECT_THROW(deriv::smooth_grid(g, v, {.sigma = 0}), Error);
  EXPECT_THROW(deriv::smooth_grid(g, v, {.levels = -1}), Error);
  EXPECT_THROW(deriv::smooth_grid(g, std::vector<float>(3), kDefault), Error);
}

}  // namespace
}  // namespace volsig::test
