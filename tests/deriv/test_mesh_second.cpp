// SPDX-License-Identifier: MIT
// f'' on meshes (METHODS.md §2): the quadratic fit is exact on quadratics, twice and
// hessian on the blurred sphere (§9), degenerate fits counted, f'' = 0 where ∇f = 0.
#include <iostream>

#include "deriv/mesh_fit.hpp"
#include "deriv/mesh_test_support.hpp"
#include "support/test_support.hpp"

namespace volsig {
namespace {

using deriv::Gradient;
using deriv::SecondDerivative;
using deriv::mesh::HessianDirection;

// f = c + g·p + ½ pᵀHp with a full symmetric H.
struct Quadratic {
  Vec3 g{0.8, -1.1, 0.4};
  double h[3][3] = {{1.2, 0.3, -0.5}, {0.3, -0.7, 0.2}, {-0.5, 0.2, 0.9}};
  double operator()(const Vec3& p) const {
    double v = 0.2;
    for (int a = 0; a < 3; ++a) {
      v += g[a] * p[a];
      for (int b = 0; b < 3; ++b) v += 0.5 * p[a] * h[a][b] * p[b];
    }
    return v;
  }
  // f'' = ĝᵀHĝ with the analytic ∇f = g + Hp.
  double second(const Vec3& p) const {
    double gr[3], n2 = 0, q = 0;
    for (int a = 0; a < 3; ++a) {
      gr[a] = g[a];
      for (int b = 0; b < 3; ++b) gr[a] += h[a][b] * p[b];
      n2 += gr[a] * gr[a];
    }
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) q += gr[a] * h[a][b] * gr[b];
    return q / n2;
  }
};

TEST(MeshSecond, HessianFitExactOnQuadratics) {
  const Quadratic q;
  const TetMesh m = synth::delaunay(test::random_points(3000, 31));
  const auto f = test::sample(m.points, q);
  const deriv::Neighbours hoods[] = {deriv::knn_neighbours(m.points, 32),
                                     deriv::ring_neighbours(m, 2)};
  for (const auto& nb : hoods)
    for (Gradient g : {Gradient::knn_ls, Gradient::knn_wls, Gradient::knn_wls_dc}) {
      const auto d = deriv::mesh::derivatives(
          m, f, nb, {.gradient = g, .second = SecondDerivative::hessian},
          HessianDirection::quadratic_fit);
      EXPECT_EQ(d.degenerate, 0u);
      // Float values (rounding ~1e-7 of f) over offsets of ~0.1: ~1e-5 of |H|.
      for (std::size_t i = 0; i < m.points.size(); ++i)
        ASSERT_NEAR(d.d2[i], q.second(m.points[i]), 2e-3) << i;
    }
}

TEST(MeshSecond, LinearFieldHasZeroSecondDerivative) {
  const TetMesh m = test::points_only(test::random_points(2000, 32));
  const auto f = test::sample(m.points, [](const Vec3& p) { return 2 * p[0] - p[1] + 3 * p[2]; });
  const auto nb = deriv::knn_neighbours(m.points, 32);
  for (SecondDerivative s : {SecondDerivative::twice, SecondDerivative::hessian}) {
    const auto d = deriv::mesh_derivatives(m, f, nb, {.gradient = Gradient::knn_wls, .second = s});
    for (float v : d.d2) ASSERT_NEAR(v, 0.0f, 1e-3f);
  }
}

TEST(MeshSecond, ZeroWhereGradientIsZero) {
  const TetMesh m = test::points_only(test::random_points(500, 33));
  const std::vector<float> f(m.points.size(), 4.0f);
  const auto nb = deriv::knn_neighbours(m.points, 16);
  for (SecondDerivative s : {SecondDerivative::twice, SecondDerivative::hessian}) {
    const auto d = deriv::mesh_derivatives(m, f, nb, {.second = s});
    for (std::size_t i = 0; i < f.size(); ++i) {
      ASSERT_EQ(d.gradmag[i], 0.0f);
      ASSERT_EQ(d.d2[i], 0.0f);
    }
  }
}

TEST(MeshSecond, FewerThanNineNeighboursCounted) {
  // 6 neighbours fix a gradient but not 9 quadratic unknowns: every Hessian fit is
  // pseudo-inverted and counted; the linear fit alone is healthy.
  const TetMesh m = test::points_only(test::random_points(1000, 34));
  const auto f = test::sample(m.points, Quadratic{});
  const auto nb = deriv::knn_neighbours(m.points, 6);
  const auto lin = deriv::mesh_derivatives(m, f, nb, {.second = SecondDerivative::none});
  EXPECT_EQ(lin.degenerate, 0u);
  const auto hes = deriv::mesh_derivatives(m, f, nb, {.second = SecondDerivative::hessian});
  EXPECT_EQ(hes.degenerate, m.points.size());
  EXPECT_TRUE(test::all_finite(hes.d2));
  const auto tw = deriv::mesh_derivatives(m, f, nb, {.second = SecondDerivative::twice});
  EXPECT_EQ(tw.degenerate, 0u);
  EXPECT_TRUE(test::all_finite(tw.d2));
}

// Median |f'' − f''_a| over the transition core, relative to the peak |f''_a|
// (f''_a crosses 0 at r = R, so a pointwise relative error is meaningless there).
double sphere_d2_error(const deriv::Derivatives& d) {
  const auto& sc = test::sphere_case();
  const auto& p = sc.data.mesh().points;
  // Peak |f''| of the erf profile: (12/b)²·2/√π·max|t e^{−t²}| at t = 1/√2.
  const double k = 12.0 / sc.sphere.width;
  const double peak = k * k * 2.0 / std::sqrt(M_PI) * std::sqrt(0.5) * std::exp(-0.5);
  std::vector<double> err;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (test::in_core(sc.sphere, p[i]))
      err.push_back(std::abs(d.d2[i] - sc.sphere.second_derivative(p[i])) / peak);
  return test::median(err);
}

TEST(MeshSecond, BlurredSphereHessianAgainstTwice) {
  const auto& sc = test::sphere_case();
  const auto& f = sc.data.steps[0].values;
  for (Gradient g : {Gradient::knn_ls, Gradient::knn_wls}) {
    const auto tw = deriv::mesh_derivatives(sc.data.mesh(), f, sc.knn32,
                                            {.gradient = g, .second = SecondDerivative::twice});
    const auto hl = deriv::mesh::derivatives(sc.data.mesh(), f, sc.knn32,
                                             {.gradient = g, .second = SecondDerivative::hessian},
                                             HessianDirection::linear_fit);
    const auto hq = deriv::mesh::derivatives(sc.data.mesh(), f, sc.knn32,
                                             {.gradient = g, .second = SecondDerivative::hessian},
                                             HessianDirection::quadratic_fit);
    const double e_tw = sphere_d2_error(tw), e_hl = sphere_d2_error(hl),
                 e_hq = sphere_d2_error(hq);
    std::cout << "sphere k=32 " << (g == Gradient::knn_ls ? "knn-ls" : "knn-wls")
              << ": median |f'' err|/peak twice " << e_tw << ", hessian(linear dir) " << e_hl
              << ", hessian(quadratic dir) " << e_hq << "; degenerate " << hq.degenerate << "\n";
    EXPECT_TRUE(test::all_finite(tw.d2) && test::all_finite(hq.d2));
    // Measured (seed 7): twice 0.51 / 0.50, hessian 0.34 / 0.33 (linear-fit direction) and
    // 0.33 / 0.32 (the fit's own direction), knn-ls / knn-wls. The k = 32 neighbourhood
    // radius (~0.023) spans t ≈ ±3 of the erf profile, so every fit smooths f'' strongly:
    // these are resolution limits, the exactness tests above check the algebra.
    EXPECT_LT(e_tw, 0.6);
    EXPECT_LT(e_hq, 0.4);
    EXPECT_LT(e_hq, e_tw);   // METHODS.md §2: the Hessian path beats twice
    EXPECT_LE(e_hq, e_hl);   // docs/DERIVATIVES.md: why the fit's own direction
    EXPECT_EQ(hq.degenerate, 0u);
  }
}

}  // namespace
}  // namespace volsig
