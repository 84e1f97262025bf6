// SPDX-License-Identifier: MIT
// The time-varying pulse (definition in src/synth/pulse.cpp): the oscillating ball
// follows v(t), the sphere's radius and width follow R(t), b(t), and the series layout.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "volsig/error.hpp"
#include "volsig/synth.hpp"

namespace {

using volsig::Vec3;
using volsig::synth::pulse_value;

constexpr double kPi = std::numbers::pi;
double ramp(double t, std::int64_t steps) {
  return 0.5 * (1 - std::cos(kPi * t / double(steps - 1)));
}
double radius(double t, std::int64_t steps) { return 0.25 + 0.10 * ramp(t, steps); }
double width(double t, std::int64_t steps) { return 0.05 + 0.15 * ramp(t, steps); }

// Where f = level along +x from the centre, by bisection (f rises through the shell).
double crossing(double t, std::int64_t steps, double level) {
  double lo = 0.0, hi = 0.49;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (pulse_value({0.5 + mid, 0.5, 0.5}, t, steps) < level ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(Pulse, OscillatingBallFollowsItsFormula) {
  const std::int64_t T = 16;
  const Vec3 q{0.85, 0.15, 0.15};
  double lo = 1, hi = 0;
  for (std::int64_t t = 0; t < T; ++t) {
    const double v = 0.5 + 0.3 * std::sin(2 * kPi * double(t) / 8);
    EXPECT_NEAR(pulse_value(q, double(t), T), v, 1e-15) << "t=" << t;
    // Inside the ball's flat core (|p − q| < 0.06) the value is v(t) as well.
    EXPECT_NEAR(pulse_value({0.85, 0.15 + 0.04, 0.15}, double(t), T), v, 1e-12);
    lo = std::min(lo, pulse_value(q, double(t), T));
    hi = std::max(hi, pulse_value(q, double(t), T));
  }
  EXPECT_NEAR(lo, 0.2, 1e-15);  // t = 6
  EXPECT_NEAR(hi, 0.8, 1e-15);  // t = 2
  // Beyond the edge (|p − q| > 0.10 by a margin) the background sphere field, 1, is back.
  EXPECT_NEAR(pulse_value({0.85, 0.15 + 0.15, 0.15}, 2.0, T), 1.0, 1e-15);
}

TEST(Pulse, SphereRadiusAndWidthChangeOverTime) {
  const std::int64_t T = 16;
  for (double t : {0.0, 4.0, 8.0, 15.0}) {
    // f = ½ at r = R(t) exactly (erf(0) = 0); the bisection resolves it to ~1e-16.
    EXPECT_NEAR(crossing(t, T, 0.5), radius(t, T), 1e-12) << "t=" << t;
    // f = 0.9 / 0.1 where erf(12(r − R)/b) = ±0.8, i.e. r − R = ±erfinv(0.8)·b/12 with
    // erfinv(0.8) = 0.906193802436823: the 10–90 % width is proportional to b(t).
    const double half = 0.906193802436823 * width(t, T) / 12;
    EXPECT_NEAR(crossing(t, T, 0.9) - crossing(t, T, 0.1), 2 * half, 1e-12) << "t=" << t;
  }
  EXPECT_DOUBLE_EQ(radius(0, T), 0.25);
  EXPECT_DOUBLE_EQ(radius(15, T), 0.35);
  EXPECT_GT(radius(8, T) - radius(0, T), 0.05);
}

TEST(Pulse, SeriesLayoutAndGridCrossing) {
  volsig::synth::Pulse p;
  p.grid = 65;  // odd: the line j = k = 32 passes through the centre (0.5, 0.5, 0.5)
  p.steps = 16;
  const volsig::Dataset d = volsig::synth::pulse_series(p);
  d.validate();
  ASSERT_EQ(d.steps.size(), 16u);
  const volsig::GridGeometry& g = d.grid();
  EXPECT_EQ(g.dims, (volsig::Index3{65, 65, 65}));
  EXPECT_DOUBLE_EQ(g.spacing[0], 1.0 / 64);
  const double h = g.spacing[0];
  for (std::size_t s = 0; s < d.steps.size(); ++s) {
    const volsig::ScalarField& f = d.steps[s];
    EXPECT_EQ(f.name, "pulse");
    EXPECT_EQ(f.time, double(s));
    EXPECT_EQ(f.stats.finite, g.node_count());
    for (std::int64_t k = 0; k < 65; k += 8)
      for (std::int64_t j = 0; j < 65; j += 4)
        for (std::int64_t i = 0; i < 65; i += 3)
          ASSERT_EQ(f.values[g.index(i, j, k)],
                    static_cast<float>(pulse_value(g.position(i, j, k), double(s), 16)));
  }
  // The f = ½ crossing along +x from the centre node, by linear interpolation between
  // the two nodes that bracket it: it lies between them, so within h of R(t).
  auto grid_radius = [&](std::size_t s) {
    const auto& v = d.steps[s].values;
    for (std::int64_t i = 33; i < 65; ++i) {
      const double a = v[g.index(i - 1, 32, 32)], b = v[g.index(i, 32, 32)];
      if (a < 0.5 && b >= 0.5) return (double(i - 1) + (0.5 - a) / (b - a)) * h - 0.5;
    }
    return -1.0;
  };
  EXPECT_NEAR(grid_radius(0), radius(0, 16), h);
  EXPECT_NEAR(grid_radius(8), radius(8, 16), h);
  EXPECT_GT(grid_radius(8) - grid_radius(0), 2 * h);  // R(8) − R(0) ≈ 0.055 ≈ 3.5 h

  volsig::synth::Pulse bad;
  bad.steps = 0;
  EXPECT_THROW(volsig::synth::pulse_series(bad), volsig::Error);
  bad.steps = 1;
  bad.grid = 1;
  EXPECT_THROW(volsig::synth::pulse_series(bad), volsig::Error);
  // A single step is the t = 0 state.
  EXPECT_EQ(pulse_value({0.6, 0.5, 0.5}, 0.0, 1), pulse_value({0.6, 0.5, 0.5}, 0.0, 16));
}

}  // namespace
