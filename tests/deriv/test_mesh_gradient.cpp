// SPDX-License-Identifier: MIT
// Mesh LS / WLS gradients (METHODS.md §2): exact on linear fields, degenerate
// neighbourhoods counted without NaN, the blurred sphere (§9), thread-count independence.
#include <tbb/global_control.h>

#include <iostream>

#include "deriv/mesh_test_support.hpp"
#include "support/test_support.hpp"
#include "volsig/error.hpp"

namespace volsig {
namespace {

using deriv::Gradient;
using deriv::MeshDerivativeOptions;
using deriv::SecondDerivative;

constexpr Gradient kMeshGradients[] = {Gradient::knn_ls, Gradient::knn_wls, Gradient::knn_wls_dc};
const Vec3 kG{1.5, -2.0, 0.7};
double linear(const Vec3& p) { return 0.3 + kG[0] * p[0] + kG[1] * p[1] + kG[2] * p[2]; }

deriv::Derivatives gradient_only(const TetMesh& m, std::span<const float> f,
                                 const deriv::Neighbours& nb, Gradient g) {
  return deriv::mesh_derivatives(m, f, nb, {.gradient = g, .second = SecondDerivative::none});
}

// Values are floats, so "exact" means float rounding of f (~6e-8) over neighbour offsets
// of ~0.05: a few 1e-6 relative.
void expect_linear_gradient(const deriv::Derivatives& d, double tol = 2e-5) {
  const double norm = std::sqrt(kG[0] * kG[0] + kG[1] * kG[1] + kG[2] * kG[2]);
  for (std::size_t i = 0; i < d.gx.size(); ++i) {
    ASSERT_NEAR(d.gx[i], kG[0], tol * norm) << i;
    ASSERT_NEAR(d.gy[i], kG[1], tol * norm) << i;
    ASSERT_NEAR(d.gz[i], kG[2], tol * norm) << i;
    ASSERT_NEAR(d.gradmag[i], norm, tol * norm) << i;
  }
}

TEST(MeshGradient, LinearFieldExactOnKnnNeighbourhoods) {
  const TetMesh m = test::points_only(test::random_points(3000, 21));
  const auto f = test::sample(m.points, linear);
  for (std::size_t k : {4, 12, 32}) {
    const auto nb = deriv::knn_neighbours(m.points, k);
    for (Gradient g : kMeshGradients) {
      const auto d = gradient_only(m, f, nb, g);
      expect_linear_gradient(d);
      EXPECT_EQ(d.degenerate, 0u);
      EXPECT_TRUE(d.d2.empty());
    }
  }
}

TEST(MeshGradient, LinearFieldExactOnRingNeighbourhoods) {
  const TetMesh m = synth::delaunay(test::random_points(3000, 22));
  const auto f = test::sample(m.points, linear);
  for (int rings : {1, 2}) {
    const auto nb = deriv::ring_neighbours(m, rings);
    for (Gradient g : kMeshGradients) expect_linear_gradient(gradient_only(m, f, nb, g));
  }
}

TEST(MeshGradient, WlsDcEqualsWlsUpToRounding) {
  // w = d_c/d is w = 1/d times a per-sample constant, which cancels from (XᵀWX)⁻¹XᵀWy:
  // the two estimators are the same estimate (METHODS.md §2 lists both).
  const auto& sc = test::sphere_case();
  const auto& f = sc.data.steps[0].values;
  const auto a = gradient_only(sc.data.mesh(), f, sc.knn32, Gradient::knn_wls);
  const auto b = gradient_only(sc.data.mesh(), f, sc.knn32, Gradient::knn_wls_dc);
  for (std::size_t i = 0; i < a.gx.size(); ++i)
    ASSERT_NEAR(a.gradmag[i], b.gradmag[i], 1e-5 * (1.0 + a.gradmag[i])) << i;
}

TEST(MeshGradient, CoplanarNeighbourhoodsArePseudoInvertedAndCounted) {
  // All points in the plane z = 0.25: ∂f/∂z is unobservable; the pseudo-inverse gives the
  // minimum-norm gradient, i.e. the in-plane part and gz = 0.
  auto p = test::random_points(500, 23);
  for (auto& q : p) q[2] = 0.25;
  const TetMesh m = test::points_only(p);
  const auto f = test::sample(p, linear);
  for (Gradient g : kMeshGradients) {
    const auto d = gradient_only(m, f, deriv::knn_neighbours(p, 16), g);
    EXPECT_EQ(d.degenerate, p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      ASSERT_NEAR(d.gx[i], kG[0], 1e-4);
      ASSERT_NEAR(d.gy[i], kG[1], 1e-4);
      ASSERT_NEAR(d.gz[i], 0.0, 1e-4);
    }
    for (SecondDerivative s : {SecondDerivative::twice, SecondDerivative::hessian}) {
      const auto d2 = deriv::mesh_derivatives(m, f, deriv::knn_neighbours(p, 16),
                                              {.gradient = g, .second = s});
      EXPECT_EQ(d2.degenerate, p.size());
      EXPECT_TRUE(test::all_finite(d2.d2));
      for (float v : d2.d2) ASSERT_NEAR(v, 0.0f, 1e-3f);  // linear in the plane
    }
  }
}

TEST(MeshGradient, DuplicatePointsAreSkippedWithoutNaN) {
  auto p = test::random_points(400, 24);
  for (std::size_t i = 0; i < 100; ++i) p.push_back(p[i]);  // 100 exact duplicates
  const TetMesh m = test::points_only(p);
  const auto f = test::sample(p, linear);
  for (Gradient g : kMeshGradients) {
    const auto d = gradient_only(m, f, deriv::knn_neighbours(p, 16), g);
    expect_linear_gradient(d);
  }
  // Every point at the same place: no usable neighbour anywhere.
  const TetMesh same = test::points_only(std::vector<Vec3>(20, Vec3{0.5, 0.5, 0.5}));
  const std::vector<float> v(20, 1.0f);
  for (Gradient g : kMeshGradients) {
    const auto d = deriv::mesh_derivatives(same, v, deriv::knn_neighbours(same.points, 8),
                                           {.gradient = g, .second = SecondDerivative::hessian});
    EXPECT_EQ(d.degenerate, 20u);
    EXPECT_TRUE(test::all_finite(d.gx) && test::all_finite(d.gradmag) && test::all_finite(d.d2));
    EXPECT_EQ(d.gradmag[0], 0.0f);
  }
}

TEST(MeshGradient, KLargerThanPointCount) {
  // 4 points in general position: each has the other 3, enough for an exact gradient.
  const std::vector<Vec3> tet{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.3, 1}};
  const auto f = test::sample(tet, linear);
  for (Gradient g : kMeshGradients) {
    const auto d = gradient_only(test::points_only(tet), f, deriv::knn_neighbours(tet, 32), g);
    expect_linear_gradient(d);
    EXPECT_EQ(d.degenerate, 0u);
  }
  // 3 points: 2 neighbours each, rank 2 at best → counted, finite.
  const std::vector<Vec3> tri(tet.begin(), tet.begin() + 3);
  const auto d = gradient_only(test::points_only(tri), test::sample(tri, linear),
                               deriv::knn_neighbours(tri, 32), Gradient::knn_wls);
  EXPECT_EQ(d.degenerate, 3u);
  EXPECT_TRUE(test::all_finite(d.gx) && test::all_finite(d.gy) && test::all_finite(d.gz));
}

TEST(MeshGradient, RejectsGridEstimatorsAndMismatches) {
  const TetMesh m = test::points_only(test::random_points(50, 25));
  const auto f = test::sample(m.points, linear);
  const auto nb = deriv::knn_neighbours(m.points, 8);
  EXPECT_THROW(deriv::mesh_derivatives(m, f, nb, {.gradient = Gradient::prewitt}), Error);
  const std::vector<float> short_f(f.begin(), f.end() - 1);
  EXPECT_THROW(deriv::mesh_derivatives(m, short_f, nb, {}), Error);
  try {
    deriv::mesh_derivatives(m, f, nb, {.second = SecondDerivative::laplacian});
    FAIL() << "laplacian accepted on a mesh";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "laplacian f'' needs a grid; use twice or hessian");
  }
}

struct SphereStats {
  double rel_mag = 0, cosine = 0;
};
SphereStats sphere_stats(const deriv::Derivatives& d) {
  const auto& sc = test::sphere_case();
  std::vector<double> rel, cosine;
  const auto& p = sc.data.mesh().points;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!test::in_core(sc.sphere, p[i])) continue;
    const Vec3 ga = sc.sphere.gradient(p[i]);
    const double ma = std::sqrt(ga[0] * ga[0] + ga[1] * ga[1] + ga[2] * ga[2]);
    rel.push_back(std::abs(d.gradmag[i] - ma) / ma);
    if (d.gradmag[i] > 0)
      cosine.push_back((d.gx[i] * ga[0] + d.gy[i] * ga[1] + d.gz[i] * ga[2]) /
                       (ma * d.gradmag[i]));
  }
  return {test::median(rel), test::median(cosine)};
}

TEST(MeshGradient, BlurredSphereBoundaryRefinedKnn32) {
  const auto& sc = test::sphere_case();
  const auto& f = sc.data.steps[0].values;
  const auto ls = sphere_stats(gradient_only(sc.data.mesh(), f, sc.knn32, Gradient::knn_ls));
  const auto wls = sphere_stats(gradient_only(sc.data.mesh(), f, sc.knn32, Gradient::knn_wls));
  std::cout << "sphere k=32: knn-ls median rel |grad| err " << ls.rel_mag << ", median cos "
            << ls.cosine << "; knn-wls " << wls.rel_mag << ", " << wls.cosine << "\n";
  RecordProperty("knn_ls_rel_mag", std::to_string(ls.rel_mag));
  RecordProperty("knn_wls_rel_mag", std::to_string(wls.rel_mag));
  // Measured (seed 7): knn-ls 0.49 / 0.9919, knn-wls 0.47 / 0.9928. |∇f| is
  // underestimated by half because the k = 32 neighbourhood radius (~0.023 in the shell)
  // spans t ≈ ±3 of the erf profile, whose peak is ~1 wide in t: the plane fit averages
  // the peak away. The direction is radial by symmetry and survives (cos ≈ 0.99).
  EXPECT_LT(ls.rel_mag, 0.55);
  EXPECT_LT(wls.rel_mag, 0.55);
  EXPECT_GT(ls.cosine, 0.985);
  EXPECT_GT(wls.cosine, 0.985);
  // The source work's finding: WLS at least as good as LS in direction (and magnitude).
  EXPECT_GE(wls.cosine, ls.cosine);
  EXPECT_LE(wls.rel_mag, ls.rel_mag);
}

TEST(MeshGradient, IndependentOfThreadCount) {
  const TetMesh m = test::points_only(test::random_points(20000, 26));
  const auto f = test::sample(m.points, [](const Vec3& p) { return std::sin(7 * p[0]) * p[1]; });
  const auto nb = deriv::knn_neighbours(m.points, 32);
  for (SecondDerivative s : {SecondDerivative::twice, SecondDerivative::hessian}) {
    const MeshDerivativeOptions o{.gradient = Gradient::knn_wls, .second = s};
    const auto many = deriv::mesh_derivatives(m, f, nb, o);
    deriv::Derivatives single;
    {
      tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
      single = deriv::mesh_derivatives(m, f, nb, o);
    }
    EXPECT_EQ(many.gx, single.gx);
    EXPECT_EQ(many.gy, single.gy);
    EXPECT_EQ(many.gz, single.gz);
    EXPECT_EQ(many.d2, single.d2);
    EXPECT_EQ(many.degenerate, single.degenerate);
  }
}

}  // namespace
}  // namespace volsig
