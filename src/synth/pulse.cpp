// SPDX-License-Identifier: MIT
// A time-varying test field on [0,1]³ (for the time-varying statistics of METHODS.md §6).
//
// Definition (this comment is normative; pulse_value implements exactly this):
//   T = steps, t ∈ [0, T−1], s = t / (T − 1)  (s = 0 when T = 1),
//   w(t) = (1 − cos(π s)) / 2                 (smooth ramp 0 → 1 over the series)
//   R(t) = 0.25 + 0.10 · w(t),   b(t) = 0.05 + 0.15 · w(t)
//   S(p, t) = (1 + erf(12 (|p − c| − R(t)) / b(t))) / 2,  c = (0.5, 0.5, 0.5)
//             (the blurred sphere of METHODS.md §9 with radius R(t) and width b(t))
//   v(t) = 0.5 + 0.3 · sin(2π t / 8)           (oscillates in [0.2, 0.8], period 8 steps)
//   m(p) = erfc(12 (|p − q| − 0.08) / 0.04) / 2,  q = (0.85, 0.15, 0.15)
//             (a ball of radius 0.08 whose edge ramps over 0.06 < |p − q| < 0.10)
//   pulse(p, t) = (1 − m(p)) · S(p, t) + m(p) · v(t)
// The ball stays clear of the sphere: |q − c| − 0.10 ≈ 0.506 > max(R + b/2) = 0.45, so
// there S = 1 to double precision, and at the ball's centre m = 1 exactly (erfc(−24) = 2).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <numbers>
#include <string>

#include "volsig/error.hpp"
#include "volsig/synth.hpp"

namespace volsig::synth {

namespace {
constexpr Vec3 kBallCentre{0.85, 0.15, 0.15};
constexpr double kBallRadius = 0.08;
constexpr double kBallEdge = 0.04;
constexpr double kPeriodSteps = 8.0;
}  // namespace

double pulse_value(const Vec3& p, double t, std::int64_t steps) {
  constexpr double pi = std::numbers::pi;
  const double s = steps > 1 ? t / static_cast<double>(steps - 1) : 0.0;
  const double w = 0.5 * (1.0 - std::cos(pi * s));
  BlurredSphere sphere;
  sphere.centre = {0.5, 0.5, 0.5};
  sphere.radius = 0.25 + 0.10 * w;
  sphere.width = 0.05 + 0.15 * w;
  const double S = sphere.value(p);

  const double dx = p[0] - kBallCentre[0], dy = p[1] - kBallCentre[1], dz = p[2] - kBallCentre[2];
  const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double m = 0.5 * std::erfc(12.0 * (d - kBallRadius) / kBallEdge);
  const double v = 0.5 + 0.3 * std::sin(2.0 * pi * t / kPeriodSteps);
  return (1.0 - m) * S + m * v;
}

Dataset pulse_series(const Pulse& pulse) {
  const std::int64_t n = pulse.grid;
  if (n < 2) throw Error("", "grid", "expected a grid size ≥ 2, got " + std::to_string(n));
  if (pulse.steps < 1)
    throw Error("", "steps", "expected at least 1 time step, got " + std::to_string(pulse.steps));
  const GridGeometry g = cube_grid(n);

  Dataset d;
  d.geometry = g;
  d.source =
      "synthetic pulse (" + std::to_string(n) + "^3, " + std::to_string(pulse.steps) + " steps)";
  d.steps.reserve(static_cast<std::size_t>(pulse.steps));
  for (std::int64_t step = 0; step < pulse.steps; ++step) {
    ScalarField field;
    field.name = "pulse";
    field.original_type = ScalarType::f32;
    field.time = static_cast<double>(step);
    field.values.resize(g.node_count());
    float* out = field.values.own().data();
    const double t = static_cast<double>(step);
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, n * n),
                      [&](const tbb::blocked_range<std::int64_t>& rows) {
                        for (std::int64_t row = rows.begin(); row != rows.end(); ++row) {
                          const std::int64_t j = row % n, k = row / n;
                          for (std::int64_t i = 0; i < n; ++i)
                            out[g.index(i, j, k)] = static_cast<float>(
                                pulse_value(g.position(i, j, k), t, pulse.steps));
                        }
                      });
    update_stats(field);
    d.steps.push_back(std::move(field));
  }
  return d;
}

}  // namespace volsig::synth
