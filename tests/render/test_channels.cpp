// SPDX-License-Identifier: MIT
// The channels of a render: derivatives by the statistics pipeline reproduce a
// linear field exactly (world coordinates, grids and meshes), f'' only when asked, the
// coefficient of variation against its formula (METHODS.md §6), and what a table needs.
#include <cmath>
#include <iostream>

#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/render.hpp"
#include "volsig/synth.hpp"

namespace volsig::test {
namespace {

using render::ChannelNeeds;
using render::make_channels;

double linear(const Vec3& p) { return 2 * p[0] + 3 * p[1] - p[2]; }

// An anisotropic grid rotated 90° about z (grid axis i runs along world +y, j along −x),
// so the gradient is only right if it is rotated back to world coordinates.
Dataset linear_grid() {
  Dataset d;
  GridGeometry g;
  g.dims = {9, 8, 7};
  g.origin = {0.3, -0.2, 1.0};
  g.spacing = {0.5, 1.0, 2.0};
  g.direction = {0, -1, 0, 1, 0, 0, 0, 0, 1};
  ScalarField f;
  f.name = "f";
  for (std::int64_t k = 0; k < g.dims[2]; ++k)
    for (std::int64_t j = 0; j < g.dims[1]; ++j)
      for (std::int64_t i = 0; i < g.dims[0]; ++i) f.values.push_back(static_cast<float>(linear(g.position(i, j, k))));
  update_stats(f);
  d.geometry = g;
  d.steps.push_back(std::move(f));
  d.source = "linear";
  return d;
}

bool interior(const GridGeometry& g, std::int64_t i, std::int64_t j, std::int64_t k) {
  return i > 0 && j > 0 && k > 0 && i < g.dims[0] - 1 && j < g.dims[1] - 1 && k < g.dims[2] - 1;
}

TEST(Channels, LinearFieldGradientIsExactInTheInteriorInWorldCoordinates) {
  const Dataset d = linear_grid();
  const GridGeometry& g = d.grid();
  const auto ch = make_channels(d, 0, ChannelNeeds{.gradient = true, .d2 = false});
  ASSERT_EQ(ch.value.size(), g.node_count());
  ASSERT_EQ(ch.gradmag.size(), g.node_count());
  ASSERT_EQ(ch.gx.size(), g.node_count());
  EXPECT_TRUE(ch.d2.empty()) << "f'' was computed although no table axis needs it";
  EXPECT_TRUE(ch.cov.empty());
  const double bound = 1e-4;  // float arithmetic on values up to ~30
  double worst = 0;
  for (std::int64_t k = 0; k < g.dims[2]; ++k)
    for (std::int64_t j = 0; j < g.dims[1]; ++j)
      for (std::int64_t i = 0; i < g.dims[0]; ++i) {
        const std::size_t n = g.index(i, j, k);
        EXPECT_EQ(ch.value[n], d.steps[0].values[n]);
        if (!interior(g, i, j, k)) continue;
        worst = std::max({worst, std::abs(ch.gx[n] - 2.0), std::abs(ch.gy[n] - 3.0),
                          std::abs(ch.gz[n] + 1.0), std::abs(ch.gradmag[n] - std::sqrt(14.0))});
      }
  std::cout << "linear field, prewitt: max |error| of gx, gy, gz, |grad f| = " << worst
            << " (bound " << bound << ")\n";
  RecordProperty("max_gradient_error", std::to_string(worst));
  EXPECT_LT(worst, bound);
}

TEST(Channels, SecondDerivativeOnlyWhenAskedAndZeroForALinearField) {
  const Dataset d = linear_grid();
  const GridGeometry& g = d.grid();
  const auto with = make_channels(d, 0, ChannelNeeds{.gradient = false, .d2 = true});
  ASSERT_EQ(with.d2.size(), g.node_count());
  EXPECT_TRUE(with.gradmag.empty()) << "no gradmag axis and no shading: no gradient kept";
  double worst = 0;
  for (std::int64_t k = 1; k < g.dims[2] - 1; ++k)
    for (std::int64_t j = 1; j < g.dims[1] - 1; ++j)
      for (std::int64_t i = 1; i < g.dims[0] - 1; ++i)
        worst = std::max(worst, static_cast<double>(std::abs(with.d2[g.index(i, j, k)])));
  std::cout << "linear field, hessian f'': max |f''| in the interior = " << worst << " (bound 1e-3)\n";
  EXPECT_LT(worst, 1e-3);

  const auto none = make_channels(d, 0, ChannelNeeds{.gradient = false, .d2 = false});
  EXPECT_EQ(none.value, d.steps[0].values);
  EXPECT_TRUE(none.gradmag.empty() && none.gx.empty() && none.d2.empty());

  stats::EstimatorOptions no_d2;
  no_d2.second = deriv::SecondDerivative::none;
  try {
    make_channels(d, 0, ChannelNeeds{.gradient = true, .d2 = true}, no_d2);
    ADD_FAILURE() << "d2 needed with the estimator 'none' was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "estimator/second");
  }
  try {
    make_channels(d, 1, ChannelNeeds{});
    ADD_FAILURE() << "step 1 of a one-step dataset was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "render/time_step");
  }
}

// Meshes take knn-wls by default, which reproduces a linear field at every vertex
// (a least-squares fit of a plane to points of a plane).
TEST(Channels, LinearFieldOnAMeshByKnnWls) {
  Dataset d;
  const GridGeometry g = cube_grid(7, 0.0, 1.0);
  d.geometry = grid_to_tets(g);
  ScalarField f;
  for (const Vec3& p : d.mesh().points) f.values.push_back(static_cast<float>(linear(p)));
  update_stats(f);
  d.steps.push_back(f);
  const auto ch = make_channels(d, 0, ChannelNeeds{.gradient = true});
  ASSERT_EQ(ch.gx.size(), d.mesh().points.size());
  double worst = 0;
  for (std::size_t n = 0; n < ch.gx.size(); ++n)
    worst = std::max({worst, std::abs(ch.gx[n] - 2.0), std::abs(ch.gy[n] - 3.0), std::abs(ch.gz[n] + 1.0),
                      std::abs(ch.gradmag[n] - std::sqrt(14.0))});
  std::cout << "linear field on " << d.mesh().tets.size() << " tets, knn-wls: max |error| = " << worst
            << " (bound 1e-3)\n";
  EXPECT_LT(worst, 1e-3);
}

// A 3-step series by hand: CoV = sqrt(Σs²/n − E²)/E per node (METHODS.md §6), computed
// here in double; a node that is 0 at every step has E = 0 (undefined) and renders as 0.
TEST(Channels, CoefficientOfVariationMatchesTheFormula) {
  Dataset d;
  const GridGeometry g = cube_grid(4);
  d.geometry = g;
  const std::size_t n = g.node_count();
  for (int t = 0; t < 3; ++t) {
    ScalarField f;
    for (std::size_t i = 0; i < n; ++i)
      f.values.push_back(i == 5 ? 0.0f : static_cast<float>(1.0 + 0.1 * static_cast<double>(i) + 0.7 * t * t - 0.05 * static_cast<double>(i % 3) * t));
    f.time = t;
    update_stats(f);
    d.steps.push_back(f);
  }
  const auto ch = make_channels(d, 1, ChannelNeeds{.gradient = false, .cov = true});
  ASSERT_EQ(ch.cov.size(), n);
  EXPECT_EQ(ch.value, d.steps[1].values) << "value stays the step's value";
  double worst = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double s = 0, s2 = 0;
    for (const auto& st : d.steps) {
      s += st.values[i];
      s2 += static_cast<double>(st.values[i]) * st.values[i];
    }
    const double e = s / 3, var = std::max(0.0, s2 / 3 - e * e);
    const double cv = e == 0 ? 0.0 : std::sqrt(var) / e;
    worst = std::max(worst, std::abs(ch.cov[i] - cv) / std::max(1e-3, std::abs(cv)));
  }
  EXPECT_EQ(ch.cov[5], 0.0f) << "undefined CoV (mean 0) is rendered as 0";
  std::cout << "CoV over 3 steps: max relative error " << worst << " (bound 1e-4)\n";
  EXPECT_LT(worst, 1e-4);

  Dataset one = d;
  one.steps.resize(1);
  try {
    make_channels(one, 0, ChannelNeeds{.gradient = false, .cov = true});
    ADD_FAILURE() << "cov of a single step was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "render/table");
  }
}

TEST(Channels, CoefficientOfVariationOfThePulseSeries) {
  const Dataset d = synth::pulse_series({.grid = 12, .steps = 5});
  const auto ch = make_channels(d, 4, ChannelNeeds{.gradient = true, .cov = true});
  ASSERT_EQ(ch.cov.size(), d.sample_count());
  ASSERT_EQ(ch.gradmag.size(), d.sample_count());
  double worst = 0;
  for (std::size_t i = 0; i < d.sample_count(); ++i) {
    double s = 0, s2 = 0;
    for (const auto& st : d.steps) {
      s += st.values[i];
      s2 += static_cast<double>(st.values[i]) * st.values[i];
    }
    const double e = s / 5, var = std::max(0.0, s2 / 5 - e * e);
    const double cv = e == 0 ? 0.0 : std::sqrt(var) / e;
    // float accumulation inside time_statistics: relative to the mean's scale
    worst = std::max(worst, std::abs(ch.cov[i] - cv) / std::max(1e-2, std::abs(cv)));
  }
  std::cout << "pulse series 12^3 x 5: max CoV error " << worst << " (bound 1e-3)\n";
  EXPECT_LT(worst, 1e-3);
}

TEST(Channels, NeedsFollowTheTableAxes) {
  using tf::Quantity;
  const auto table = [](std::vector<Quantity> q) {
    std::vector<tf::SpaceAxis> axes;
    for (Quantity x : q) axes.push_back({.quantity = x, .min = 0, .max = 1, .bins = 4});
    return tf::make_table(axes);
  };
  const auto check = [](const ChannelNeeds& n, bool g, bool d2, bool cov) {
    EXPECT_EQ(n.gradient, g);
    EXPECT_EQ(n.d2, d2);
    EXPECT_EQ(n.cov, cov);
  };
  check(render::needs_for(table({Quantity::value}), false), false, false, false);
  check(render::needs_for(table({Quantity::value}), true), true, false, false);
  check(render::needs_for(table({Quantity::value, Quantity::gradmag}), false), true, false, false);
  check(render::needs_for(table({Quantity::value, Quantity::d2}), false), false, true, false);
  check(render::needs_for(table({Quantity::value, Quantity::cov}), true), true, false, true);
  check(render::needs_for(table({Quantity::value, Quantity::gradmag, Quantity::d2}), false), true, true, false);
}

}  // namespace
}  // namespace volsig::test
