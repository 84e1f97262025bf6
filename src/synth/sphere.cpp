// SPDX-License-Identifier: MIT
// The blurred sphere of METHODS.md §9 and its analytic derivatives.
//
// With r = |p − c| and t = 12 (r − R) / b:
//   f(r)   = (1 + erf(t)) / 2
//   f'(r)  = (12/b) · e^{−t²} / √π                      (erf'(t) = 2/√π · e^{−t²})
//   f''(r) = (12/b)² · (−2t) · e^{−t²} / √π             (erf''(t) = −4t/√π · e^{−t²})
// The field is radial, so ∇f = f'(r) · (p − c)/r and the second derivative along ∇f
// (METHODS.md §2, gᵀHg/|g|²) is exactly d²f/dr².
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "volsig/error.hpp"
#include "volsig/synth.hpp"

namespace volsig::synth {

namespace {

constexpr double kInvSqrtPi = std::numbers::inv_sqrtpi;

double distance(const Vec3& a, const Vec3& b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// Inverse of erfc on (0, 1], returning x ≥ 0 with erfc(x) = q. Working on erfc instead
// of erf keeps full relative precision in the tail (q ≪ 1), where 1 − q would round.
// Initial guess, for q ≥ 1e-7: Giles' single-precision erfinv approximation
// ("Approximating the erfinv function", GPU Computing Gems, 2011; good to ~1e-7 over the
// float range, which ends near q = 1e-7), with (1−y)(1+y) written as q(2−q) so it never
// cancels. Below, the tail asymptote erfc(x) ≈ e^{−x²}/(x√π) solved by fixed point
// x = √(−ln(q√π x)) (error ≈ 1/(4x³) < 5e-3). Then Newton steps on
// g(x) = ln erfc(x) − ln q, g'(x) = −(2/√π) e^{−x²} / erfc(x): unlike erfc itself, g is
// nearly linear-quadratic in x everywhere, so Newton converges from either guess without
// overshooting (quadratically: 2–4 steps to double precision).
double erfc_inverse(double q) {
  if (q >= 1.0) return 0.0;
  double x;
  if (q >= 1e-7) {
    double w = -std::log(q * (2.0 - q));
    double p;
    if (w < 5.0) {
      w -= 2.5;
      p = 2.81022636e-08;
      p = 3.43273939e-07 + p * w;
      p = -3.5233877e-06 + p * w;
      p = -4.39150654e-06 + p * w;
      p = 0.00021858087 + p * w;
      p = -0.00125372503 + p * w;
      p = -0.00417768164 + p * w;
      p = 0.246640727 + p * w;
      p = 1.50140941 + p * w;
    } else {
      w = std::sqrt(w) - 3.0;
      p = -0.000200214257;
      p = 0.000100950558 + p * w;
      p = 0.00134934322 + p * w;
      p = -0.00367342844 + p * w;
      p = 0.00573950773 + p * w;
      p = -0.0076224613 + p * w;
      p = 0.00943887047 + p * w;
      p = 1.00167406 + p * w;
      p = 2.83297682 + p * w;
    }
    x = p * (1.0 - q);  // erfinv(y) ≈ p·y with y = 1 − q
  } else {
    const double log_q = std::log(q);
    x = std::sqrt(-log_q);
    for (int it = 0; it < 4; ++it) x = std::sqrt(-(log_q + std::log(x) - std::log(kInvSqrtPi)));
  }
  const double log_q = std::log(q);
  for (int it = 0; it < 8; ++it) {
    const double e = std::erfc(x);
    if (!(e > 0.0)) break;  // q near the smallest double: keep the current estimate
    const double slope = -2.0 * kInvSqrtPi * std::exp(-x * x) / e;
    const double step = (std::log(e) - log_q) / slope;
    x -= step;
    if (std::abs(step) <= 4e-16 * std::max(1.0, std::abs(x))) break;
  }
  return x;
}

// t = erfinv(2f − 1) for f ∈ (0, 1), via erfc on whichever side keeps precision:
// f ≥ ½: erfc(t) = 2(1 − f) (1 − f is exact here, Sterbenz); f < ½: erfc(−t) = 2f.
double erf_inverse_of_value(double f) {
  return f >= 0.5 ? erfc_inverse(2.0 * (1.0 - f)) : -erfc_inverse(2.0 * f);
}

void check_sphere(const BlurredSphere& s) {
  if (!(std::isfinite(s.radius) && s.radius > 0.0))
    throw Error("", "radius", "expected a positive radius, got " + std::to_string(s.radius));
  if (!(std::isfinite(s.width) && s.width > 0.0))
    throw Error("", "width", "expected a positive boundary width, got " + std::to_string(s.width));
}

// Calls fn(sample index, position) for every sample of the dataset, in parallel. Grid
// positions come from GridGeometry::position so spacing/origin/direction are honoured.
template <class Fn>
void for_each_sample(const Dataset& data, Fn&& fn) {
  if (data.structured()) {
    const GridGeometry& g = data.grid();
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, g.dims[1] * g.dims[2]),
                      [&](const tbb::blocked_range<std::int64_t>& rows) {
                        for (std::int64_t row = rows.begin(); row != rows.end(); ++row) {
                          const std::int64_t j = row % g.dims[1], k = row / g.dims[1];
                          for (std::int64_t i = 0; i < g.dims[0]; ++i)
                            fn(g.index(i, j, k), g.position(i, j, k));
                        }
                      });
  } else {
    const TetMesh& m = data.mesh();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, m.points.size(), 4096),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i) fn(i, m.points[i]);
                      });
  }
}

}  // namespace

double BlurredSphere::value(const Vec3& p) const {
  const double t = 12.0 * (distance(p, centre) - radius) / width;
  // (1 + erf(t))/2 written as erfc(−t)/2: same function, but small f inside the sphere
  // keeps its relative precision instead of rounding 1 + erf(t) to 0.
  return 0.5 * std::erfc(-t);
}

Vec3 BlurredSphere::gradient(const Vec3& p) const {
  const double r = distance(p, centre);
  if (r == 0.0) return {0.0, 0.0, 0.0};  // direction undefined; f'(0) ≈ 0 anyway
  const double g = gradient_magnitude(p) / r;
  return {g * (p[0] - centre[0]), g * (p[1] - centre[1]), g * (p[2] - centre[2])};
}

double BlurredSphere::gradient_magnitude(const Vec3& p) const {
  const double r = distance(p, centre);
  if (r == 0.0) return 0.0;  // consistent with gradient(): |∇f| = 0 at the centre
  const double t = 12.0 * (r - radius) / width;
  return (12.0 / width) * std::exp(-t * t) * kInvSqrtPi;
}

double BlurredSphere::second_derivative(const Vec3& p) const {
  const double r = distance(p, centre);
  // METHODS.md §2: where |∇f| = 0, f'' = 0 (at the centre the gradient direction is
  // undefined; the radial formula would give a value below 1e-100 there anyway).
  if (r == 0.0) return 0.0;
  const double k = 12.0 / width;
  const double t = k * (r - radius);
  return k * k * (-2.0 * t) * std::exp(-t * t) * kInvSqrtPi;
}

double BlurredSphere::gradient_magnitude_at_value(double f) const {
  // METHODS.md §9: f' = (12/b) e^{−t²}/√π with t = erfinv(2f − 1). At f = 0 or 1 (and
  // outside [0, 1], or NaN) the arc has reached the axis: 0.
  if (!(f > 0.0 && f < 1.0)) return 0.0;
  const double t = erf_inverse_of_value(f);
  return (12.0 / width) * std::exp(-t * t) * kInvSqrtPi;
}

Dataset sphere_grid(const BlurredSphere& sphere, std::int64_t n) {
  check_sphere(sphere);
  if (n < 2) throw Error("", "n", "expected a grid size ≥ 2, got " + std::to_string(n));
  const GridGeometry g = cube_grid(n);

  Dataset d;
  d.geometry = g;
  d.source = "synthetic blurred sphere (R=" + std::to_string(sphere.radius) +
             ", b=" + std::to_string(sphere.width) + ", " + std::to_string(n) + "^3)";
  ScalarField field;
  field.name = "sphere";
  field.original_type = ScalarType::f32;
  field.values.resize(g.node_count());
  float* out = field.values.own().data();
  for_each_sample(
      d, [&](std::size_t i, const Vec3& p) { out[i] = static_cast<float>(sphere.value(p)); });
  update_stats(field);
  d.steps.push_back(std::move(field));
  return d;
}

std::vector<ScalarField> sphere_analytic_arrays(const BlurredSphere& sphere, const Dataset& data) {
  check_sphere(sphere);
  const std::size_t n = data.sample_count();
  static constexpr const char* kNames[6] = {"f_analytic",          "gradient_x_analytic",
                                            "gradient_y_analytic", "gradient_z_analytic",
                                            "gradmag_analytic",    "d2_analytic"};
  std::vector<ScalarField> fields(6);
  float* out[6];
  for (int a = 0; a < 6; ++a) {
    fields[a].name = kNames[a];
    fields[a].original_type = ScalarType::f32;
    fields[a].values.resize(n);
    out[a] = fields[a].values.own().data();
  }
  // One pass writes all six float arrays directly: no double-precision staging copy.
  for_each_sample(data, [&](std::size_t i, const Vec3& p) {
    const Vec3 g = sphere.gradient(p);
    out[0][i] = static_cast<float>(sphere.value(p));
    out[1][i] = static_cast<float>(g[0]);
    out[2][i] = static_cast<float>(g[1]);
    out[3][i] = static_cast<float>(g[2]);
    out[4][i] = static_cast<float>(sphere.gradient_magnitude(p));
    out[5][i] = static_cast<float>(sphere.second_derivative(p));
  });
  for (ScalarField& f : fields) update_stats(f);
  return fields;
}

}  // namespace volsig::synth
