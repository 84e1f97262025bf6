// SPDX-License-Identifier: MIT
// The boundary models' curves and fits, against nested shells computed by synth (its own
// step functions and analytic |∇f|, written from the profiles, not from the curves).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "volsig/arcs.hpp"
#include "volsig/synth.hpp"

namespace volsig::test {
namespace {

using arcs::BoundaryCurve;
using arcs::BoundaryModel;

struct Case {
  synth::ShellProfile profile;
  BoundaryModel model;
  double width;
};
const Case kCases[] = {{synth::ShellProfile::blurred_step, BoundaryModel::blurred_step, 0.02},
                       {synth::ShellProfile::ramp, BoundaryModel::ramp, 0.07},
                       {synth::ShellProfile::one_sided, BoundaryModel::one_sided, 0.015}};

synth::NestedShells one_boundary(const Case& c, double v1 = 2.0, double v2 = 7.0) {
  synth::NestedShells s;
  s.radii = {0.3};
  s.values = {v1, v2};
  s.widths = {c.width};
  s.profile = c.profile;
  return s;
}

// The curve a boundary of the model draws, from its values and width (the model's own
// relation between width and height).
BoundaryCurve expected_curve(const Case& c, double v1, double v2) {
  BoundaryCurve k;
  k.model = c.model;
  k.v1 = v1;
  k.v2 = v2;
  k.height = c.model == BoundaryModel::blurred_step ? (v2 - v1) / (c.width * std::sqrt(2 * std::numbers::pi))
                                                    : (v2 - v1) / c.width;
  return k;
}

TEST(BoundaryModels, CurvesFollowTheProfilesAcrossABoundary) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(synth::shell_profile_name(c.profile));
    const auto shells = one_boundary(c);
    const BoundaryCurve k = expected_curve(c, 2.0, 7.0);
    int checked = 0;
    for (int i = 0; i <= 4000; ++i) {
      const double r = 0.3 + c.width * (-6.0 + 12.0 * i / 4000.0);
      const Vec3 p{0.5 + r, 0.5, 0.5};
      const double f = shells.value(p), g = shells.gradient_magnitude(p);
      if (!(f > 2.0 + 1e-6 && f < 7.0 - 1e-6)) continue;
      EXPECT_NEAR(k.gradient_at(f), g, 1e-6 * k.height) << "r " << r << " f " << f;
      ++checked;
    }
    EXPECT_GT(checked, 300);
    EXPECT_EQ(k.gradient_at(1.9), 0.0);
    EXPECT_EQ(k.gradient_at(7.1), 0.0);
  }
}

// sigma() is the standard deviation of |∇f| over the distance across the boundary.
TEST(BoundaryModels, SigmaIsTheSpreadOfTheGradientAcrossTheBoundary) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(synth::shell_profile_name(c.profile));
    const auto shells = one_boundary(c);
    double s0 = 0, s1 = 0, s2 = 0;
    const int n = 400000;
    const double from = 0.3 - 8 * c.width, to = 0.3 + 30 * c.width, dx = (to - from) / n;
    for (int i = 0; i < n; ++i) {
      const double x = from + (i + 0.5) * dx;
      const double g = shells.gradient_magnitude({0.5 + x, 0.5, 0.5});
      s0 += g;
      s1 += g * x;
      s2 += g * x * x;
    }
    const double mean = s1 / s0, sd = std::sqrt(s2 / s0 - mean * mean);
    EXPECT_NEAR(expected_curve(c, 2.0, 7.0).sigma(), sd, 2e-3 * sd);
    EXPECT_NEAR(s0 * dx, 5.0, 1e-3);  // ∫|∇f| dx = v₂ − v₁: the profile is the whole step
  }
}

// Ridge points as a histogram would give them: (f, |∇f|) of points spread evenly across
// the boundary, averaged per value column.
std::vector<arcs::RidgePoint> ridge_of(const synth::NestedShells& s, double v1, double v2, int columns) {
  const double lo = v1 - 0.1 * (v2 - v1), dv = 1.2 * (v2 - v1) / columns;
  std::vector<double> sum(static_cast<std::size_t>(columns), 0), cnt(static_cast<std::size_t>(columns), 0);
  const double w = s.widths[0], floor = 0.05 * std::abs(v2 - v1) / w;
  for (int i = 0; i < 200000; ++i) {
    const double r = s.radii[0] + w * (-8.0 + 28.0 * i / 200000.0);
    const Vec3 p{0.5 + r, 0.5, 0.5};
    const double f = s.value(p), g = s.gradient_magnitude(p);
    const int col = static_cast<int>((f - lo) / dv);
    if (col < 0 || col >= columns || g < floor) continue;
    sum[static_cast<std::size_t>(col)] += g;
    cnt[static_cast<std::size_t>(col)] += 1;
  }
  // Columns past the ends without samples above the floor are empty points (of a typical
  // weight), as detect_arcs makes them; inside, they are left out.
  std::vector<arcs::RidgePoint> out;
  for (int c = 0; c < columns; ++c) {
    const double n = cnt[static_cast<std::size_t>(c)], v = lo + (c + 0.5) * dv;
    if (n == 0 && v > std::min(v1, v2) && v < std::max(v1, v2)) continue;
    out.push_back({lo + (c + 0.5) * dv, n > 0 ? sum[static_cast<std::size_t>(c)] / n : 0.0,
                   n > 0 ? std::log1p(n) : std::log1p(100.0), dv, floor, n == 0});
  }
  return out;
}

TEST(BoundaryModels, FitsRecoverTheBoundaryAndTheRightModelFitsBest) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(synth::shell_profile_name(c.profile));
    const auto shells = one_boundary(c);
    const auto ridge = ridge_of(shells, 2.0, 7.0, 150);
    ASSERT_GT(ridge.size(), 60u);
    const BoundaryCurve truth = expected_curve(c, 2.0, 7.0);
    BoundaryCurve start = truth;
    start.v1 += 0.4;
    start.v2 -= 0.3;
    start.height *= 1.15;
    double residual[3];
    for (const BoundaryModel m : {BoundaryModel::blurred_step, BoundaryModel::ramp, BoundaryModel::one_sided}) {
      const auto [fit, rms] = arcs::fit_boundary(ridge, m, start);
      residual[static_cast<int>(m)] = rms;
      if (m != c.model) continue;
      EXPECT_NEAR(fit.v1, 2.0, 0.05);
      EXPECT_NEAR(fit.v2, 7.0, 0.05);
      EXPECT_NEAR(fit.sigma(), truth.sigma(), 0.03 * truth.sigma());
      EXPECT_FALSE(fit.sharp_high);  // the values rise outwards, sharp at the radius: the low side
      EXPECT_LT(rms, 0.02);
    }
    for (int m = 0; m < 3; ++m)
      if (m != static_cast<int>(c.model)) {
        EXPECT_GT(residual[m], 3 * residual[static_cast<int>(c.model)]) << m;
      }
  }
}

TEST(BoundaryModels, AOneSidedEdgeSharpAtItsHighValueIsMirrored) {
  const Case c{synth::ShellProfile::one_sided, BoundaryModel::one_sided, 0.015};
  const auto shells = one_boundary(c, 7.0, 2.0);  // values fall outwards: sharp at 7
  const auto ridge = ridge_of(shells, 2.0, 7.0, 150);
  BoundaryCurve start = expected_curve(c, 2.3, 6.8);
  const auto [fit, rms] = arcs::fit_boundary(ridge, BoundaryModel::one_sided, start);
  EXPECT_TRUE(fit.sharp_high);
  EXPECT_NEAR(fit.v1, 2.0, 0.05);
  EXPECT_NEAR(fit.v2, 7.0, 0.05);
  EXPECT_LT(rms, 0.02);
}

}  // namespace
}  // namespace volsig::test
