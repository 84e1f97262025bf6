// SPDX-License-Identifier: MIT
// The blurred sphere (METHODS.md §9): value, analytic derivatives checked against finite
// differences of the analytic function itself, the f ↦ f' arc (erfinv), and the grid.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "volsig/error.hpp"
#include "volsig/synth.hpp"

namespace {

using volsig::Vec3;
using volsig::synth::BlurredSphere;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kInvSqrtPi = std::numbers::inv_sqrtpi;

double uniform(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

double dist(const Vec3& a, const Vec3& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

// Points where the field actually varies: radius uniform in [R − b, R + b] (|t| ≤ 12),
// direction uniform on the sphere; plus points uniform in the box (mostly flat f).
std::vector<Vec3> test_points(const BlurredSphere& s, std::uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  std::vector<Vec3> pts;
  for (int i = 0; i < n; ++i) {
    const double z = 2 * uniform(rng) - 1, phi = 2 * std::numbers::pi * uniform(rng);
    const double rho = std::sqrt(1 - z * z);
    const double r = s.radius + (2 * uniform(rng) - 1) * s.width;
    pts.push_back({s.centre[0] + r * rho * std::cos(phi), s.centre[1] + r * rho * std::sin(phi),
                   s.centre[2] + r * z});
    pts.push_back({uniform(rng), uniform(rng), uniform(rng)});
  }
  return pts;
}

const double kWidths[] = {0.05, 0.09375, 0.2};

TEST(SphereValue, ZeroInsideOneOutsideHalfAtRadius) {
  const BlurredSphere s;
  EXPECT_EQ(s.value(s.centre), 0.0);  // t = −12R/b ≈ −42.7: erfc(42.7)/2 underflows to 0
  EXPECT_LT(s.value({0.5, 0.5, 0.5 + s.radius - s.width}), 1e-40);  // t = −12
  EXPECT_EQ(s.value({0.0, 0.0, 0.0}), 1.0);                         // r ≈ 0.866, t ≈ 68
  EXPECT_GT(s.value({0.5, 0.5, 0.5 + s.radius + s.width}), 1.0 - 1e-16);
  // r = R up to the rounding of 0.5 + R (a few 1e-17), so |t| < 1e-14 and |f − ½| < 1e-14.
  EXPECT_NEAR(s.value({0.5 + s.radius, 0.5, 0.5}), 0.5, 1e-14);
  EXPECT_NEAR(s.value({0.5, 0.5 - s.radius, 0.5}), 0.5, 1e-14);
  // Monotone in r and symmetric: f(R + δ) + f(R − δ) = 1 (erf is odd).
  for (double d : {0.001, 0.01, 0.03}) {
    const double hi = s.value({0.5 + s.radius + d, 0.5, 0.5});
    const double lo = s.value({0.5 + s.radius - d, 0.5, 0.5});
    EXPECT_GT(hi, lo);
    EXPECT_NEAR(hi + lo, 1.0, 1e-14);
  }
}

TEST(SphereGradient, MatchesCentralDifferencesOfTheFunction) {
  // Central difference (f(p+h·e) − f(p−h·e)) / 2h along each axis has truncation error
  // h²/6 · |D³f| (D³f = third derivative along the axis) plus rounding ≲ 4ε/(2h)
  // (f ≤ 1, each evaluation good to ~2 ulp). For the radial f(ρ), with c = e·r̂:
  //   D³f = f'''c³ + 3f''·c(1−c²)/ρ − 3f'·c(1−c²)/ρ²,   c(1−c²) ≤ 2/(3√3) ≈ 0.385,
  // and with k = 12/b: |f'| ≤ k/√π, |f''| ≤ 2k²/√π · max|t|e^{−t²} = 0.857k²/√π,
  // |f'''| ≤ 2k³/√π (erf''' = 2/√π (4t²−2)e^{−t²}, |4t²−2|e^{−t²} ≤ 2). ρ is bounded below
  // by ρ − h over the stencil. h = 1e-6: truncation ~1e-6 for b = 0.05, rounding ~2e-10.
  const double h = 1e-6;
  for (double b : kWidths) {
    BlurredSphere s;
    s.width = b;
    const double k = 12.0 / b;
    int checked = 0;
    for (const Vec3& p : test_points(s, 7, 400)) {
      const double rho = dist(p, s.centre) - h;
      if (rho < 0.05) continue;  // the bound degenerates at the centre; f ≈ 0 there anyway
      const double d3 = 2 * k * k * k * kInvSqrtPi + 3 * 0.385 * 0.857 * k * k * kInvSqrtPi / rho +
                        3 * 0.385 * k * kInvSqrtPi / (rho * rho);
      const double tol = h * h / 6 * d3 + 4 * kEps / (2 * h);
      const Vec3 g = s.gradient(p);
      for (int a = 0; a < 3; ++a) {
        Vec3 pp = p, pm = p;
        pp[a] += h;
        pm[a] -= h;
        const double fd = (s.value(pp) - s.value(pm)) / (2 * h);
        EXPECT_NEAR(g[a], fd, tol)
            << "b=" << b << " axis " << a << " at (" << p[0] << ", " << p[1] << ", " << p[2] << ")";
      }
      EXPECT_NEAR(s.gradient_magnitude(p), std::hypot(g[0], g[1], g[2]),
                  1e-13 * (1 + s.gradient_magnitude(p)));
      ++checked;
    }
    EXPECT_GT(checked, 700);
  }
}

TEST(SphereSecondDerivative, MatchesRadialSecondDifferences) {
  // Along the radial line p(s) = c + (r + s)·r̂ the field is exactly the 1D f(r + s), so
  // (f(r+h) − 2f(r) + f(r−h)) / h² has truncation error h²/12 · |f''''| and rounding
  // ≲ 4·2ε/h². With k = 12/b, f'''' = ½k⁴ erf''''(t), erf'''' = 2/√π (12t − 8t³) e^{−t²},
  // and max|12t − 8t³|e^{−t²} < 4.2 (at t ≈ 0.52: 3.9), so |f''''| ≤ 4.2 k⁴/√π.
  // h = 1e-5: for b = 0.05 truncation ≤ 0.07 against |f''| up to 2.4e4, rounding ≤ 2e-5.
  const double h = 1e-5;
  for (double b : kWidths) {
    BlurredSphere s;
    s.width = b;
    const double k = 12.0 / b;
    const double tol = h * h / 12 * 4.2 * k * k * k * k * kInvSqrtPi + 8 * kEps / (h * h);
    for (const Vec3& p : test_points(s, 11, 300)) {
      const double r = dist(p, s.centre);
      if (r < 2 * h) continue;
      const Vec3 u{(p[0] - s.centre[0]) / r, (p[1] - s.centre[1]) / r, (p[2] - s.centre[2]) / r};
      auto along = [&](double rr) {
        return s.value({s.centre[0] + rr * u[0], s.centre[1] + rr * u[1], s.centre[2] + rr * u[2]});
      };
      const double fd = (along(r + h) - 2 * along(r) + along(r - h)) / (h * h);
      EXPECT_NEAR(s.second_derivative(p), fd, tol) << "b=" << b << " r=" << r;
    }
  }
}

TEST(SphereSecondDerivative, EqualsHessianAlongGradient) {
  // METHODS.md §2 defines f'' = gᵀHg/|g|². Check the radial shortcut against that
  // definition, H from central differences of the analytic gradient (error O(h²) again:
  // h = 1e-6 gives ≲ 1e-5 relative here; tolerance 1e-4 relative + absolute 1e-3).
  const BlurredSphere s;
  const double h = 1e-6;
  for (const Vec3& p : test_points(s, 5, 100)) {
    if (dist(p, s.centre) < 0.05) continue;
    const Vec3 g = s.gradient(p);
    const double gg = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
    if (gg < 1e-6) continue;
    double q = 0;
    for (int a = 0; a < 3; ++a) {
      Vec3 pp = p, pm = p;
      pp[a] += h;
      pm[a] -= h;
      const Vec3 gp = s.gradient(pp), gm = s.gradient(pm);
      for (int c = 0; c < 3; ++c) q += g[c] * (gp[c] - gm[c]) / (2 * h) * g[a];
    }
    const double d2 = s.second_derivative(p);
    EXPECT_NEAR(d2, q / gg, 1e-4 * std::abs(d2) + 1e-3);
  }
}

TEST(SphereGradient, ZeroAtCentreWithoutNaN) {
  const BlurredSphere s;
  const Vec3 g = s.gradient(s.centre);
  EXPECT_EQ(g[0], 0.0);
  EXPECT_EQ(g[1], 0.0);
  EXPECT_EQ(g[2], 0.0);
  EXPECT_EQ(s.gradient_magnitude(s.centre), 0.0);
  EXPECT_EQ(s.second_derivative(s.centre), 0.0);
  EXPECT_EQ(s.value(s.centre), 0.0);
}

TEST(SphereArc, GradientMagnitudeAtValueInvertsValue) {
  // f ↦ f'(f) must reproduce |∇f| at the same point: this checks erfinv. Propagated
  // error: df'/df = f''/f' = −2tk, and f itself carries ~2 ulp (≤ 2ε absolute), so the
  // difference is ≲ 2|t|k·2ε plus erfinv's own error; allow 1e-12·k·(1 + |t|).
  for (double b : kWidths) {
    BlurredSphere s;
    s.width = b;
    const double k = 12.0 / b;
    for (const Vec3& p : test_points(s, 3, 500)) {
      const double t = k * (dist(p, s.centre) - s.radius);
      const double expect = s.gradient_magnitude(p);
      EXPECT_NEAR(s.gradient_magnitude_at_value(s.value(p)), expect, 1e-12 * k * (1 + std::abs(t)))
          << "b=" << b << " t=" << t;
    }
  }
}

TEST(SphereArc, ErfinvAccurateIntoTheTails) {
  const BlurredSphere s;
  const double k = 12.0 / s.width;
  EXPECT_EQ(s.gradient_magnitude_at_value(0.0), 0.0);
  EXPECT_EQ(s.gradient_magnitude_at_value(1.0), 0.0);
  EXPECT_EQ(s.gradient_magnitude_at_value(-0.1), 0.0);
  EXPECT_EQ(s.gradient_magnitude_at_value(1.5), 0.0);
  EXPECT_EQ(s.gradient_magnitude_at_value(std::numeric_limits<double>::quiet_NaN()), 0.0);
  EXPECT_NEAR(s.gradient_magnitude_at_value(0.5), k * kInvSqrtPi, 1e-14 * k);
  // Low side, f = erfc(−t)/2 small but held to full relative precision: the relative error
  // of f' is about that of f (Δf'/f' = 2|t|Δt, Δt = Δf/(df/dt) ≈ (Δf/f)/(2|t|)).
  for (double t : {-25.0, -20.0, -10.0, -5.0, -3.0, -1.0, -0.3, 0.0, 0.3, 1.0, 2.0}) {
    const double f = 0.5 * std::erfc(-t);
    const double expect = k * std::exp(-t * t) * kInvSqrtPi;
    EXPECT_NEAR(s.gradient_magnitude_at_value(f), expect, 1e-12 * expect) << "t=" << t;
  }
  // High side, 1 − f rounds to a multiple of ε/2: absolute accuracy 2|t|k·ε.
  for (double t : {3.0, 4.0, 5.0, 5.8}) {
    const double f = 1.0 - 0.5 * std::erfc(t);
    const double expect = k * std::exp(-t * t) * kInvSqrtPi;
    EXPECT_NEAR(s.gradient_magnitude_at_value(f), expect, 4 * t * k * kEps + 1e-12 * expect)
        << "t=" << t;
  }
}

TEST(SphereGrid, NodesPositionsAndValues) {
  const BlurredSphere s;
  const volsig::Dataset d = volsig::synth::sphere_grid(s, 9);
  d.validate();
  ASSERT_TRUE(d.structured());
  const volsig::GridGeometry& g = d.grid();
  EXPECT_EQ(g.dims, (volsig::Index3{9, 9, 9}));
  EXPECT_EQ(g.node_count(), 729u);
  EXPECT_DOUBLE_EQ(g.spacing[0], 0.125);
  EXPECT_EQ(g.origin, (Vec3{0, 0, 0}));
  const Vec3 last = g.position(8, 8, 8);
  for (double c : last) EXPECT_DOUBLE_EQ(c, 1.0);
  ASSERT_EQ(d.steps.size(), 1u);
  const volsig::ScalarField& f = d.steps[0];
  EXPECT_EQ(f.name, "sphere");
  EXPECT_EQ(f.original_type, volsig::ScalarType::f32);
  ASSERT_EQ(f.values.size(), 729u);
  for (std::int64_t k = 0; k < 9; ++k)
    for (std::int64_t j = 0; j < 9; ++j)
      for (std::int64_t i = 0; i < 9; ++i)
        ASSERT_EQ(f.values[g.index(i, j, k)], static_cast<float>(s.value(g.position(i, j, k))));
  EXPECT_EQ(f.values[g.index(4, 4, 4)], 0.0f);  // the centre node
  EXPECT_EQ(f.values[g.index(0, 0, 0)], 1.0f);
  EXPECT_EQ(f.stats.finite, 729u);
  EXPECT_EQ(f.stats.min, 0.0);
  EXPECT_EQ(f.stats.max, 1.0);
  EXPECT_EQ(f.original.max, 1.0);
  EXPECT_THROW(volsig::synth::sphere_grid(s, 1), volsig::Error);
}

TEST(SphereAnalyticArrays, GridAndMeshSamples) {
  const BlurredSphere s;
  const char* names[] = {"f_analytic",          "gradient_x_analytic", "gradient_y_analytic",
                         "gradient_z_analytic", "gradmag_analytic",    "d2_analytic"};
  auto expected = [&](const Vec3& p, int a) {
    const Vec3 g = s.gradient(p);
    const double v[] = {
        s.value(p), g[0], g[1], g[2], s.gradient_magnitude(p), s.second_derivative(p)};
    return static_cast<float>(v[a]);
  };
  const volsig::Dataset grid = volsig::synth::sphere_grid(s, 17);
  const auto ga = volsig::synth::sphere_analytic_arrays(s, grid);
  ASSERT_EQ(ga.size(), 6u);
  const volsig::GridGeometry& g = grid.grid();
  for (int a = 0; a < 6; ++a) {
    EXPECT_EQ(ga[a].name, names[a]);
    ASSERT_EQ(ga[a].values.size(), g.node_count());
    EXPECT_EQ(ga[a].stats.finite, g.node_count());
    for (std::int64_t k = 0; k < 17; ++k)
      for (std::int64_t j = 0; j < 17; ++j)
        for (std::int64_t i = 0; i < 17; ++i)
          ASSERT_EQ(ga[a].values[g.index(i, j, k)], expected(g.position(i, j, k), a));
  }
  EXPECT_EQ(ga[0].values, grid.steps[0].values);  // same function, same float rounding
  EXPECT_GT(ga[4].stats.max, 10.0);               // the grid crosses the shell

  volsig::Dataset mesh;
  volsig::TetMesh m;
  m.points = {{0.5, 0.5, 0.5}, {0.8, 0.5, 0.5}, {0.5, 0.84, 0.5}, {0.1, 0.2, 0.3}};
  m.tets = {{0, 1, 2, 3}};
  mesh.geometry = m;
  mesh.steps.push_back({});
  mesh.steps[0].values = std::vector<float>(4, 0.0f);
  const auto ma = volsig::synth::sphere_analytic_arrays(s, mesh);
  ASSERT_EQ(ma.size(), 6u);
  for (int a = 0; a < 6; ++a) {
    EXPECT_EQ(ma[a].name, names[a]);
    ASSERT_EQ(ma[a].values.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(ma[a].values[i], expected(m.points[i], a));
  }
}

}  // namespace
