// SPDX-License-Identifier: MIT
// Ill-conditioned mesh fits (docs/DERIVATIVES.md, "Ill-conditioned fits"): stretched cells
// put a point's k nearest neighbours on a line, and the k-NN fit then misses or amplifies
// the gradient across it. Such samples are refitted on the mesh's ring; healthy ones are
// left alone; coincident points do not disturb their twins' fits.
#include <cmath>
#include <random>

#include "deriv/mesh_test_support.hpp"
#include "support/test_support.hpp"

namespace volsig {
namespace {

using deriv::Gradient;
using deriv::SecondDerivative;

const Vec3 kG{1.5, -2.0, 0.7};
double linear(const Vec3& p) { return 0.3 + kG[0] * p[0] + kG[1] * p[1] + kG[2] * p[2]; }

// nx × ny × nz nodes with cells `aspect` times thinner along z than across (a boundary
// layer), x and y moved by up to `jitter` so that columns are not exactly straight.
TetMesh stretched(std::int64_t nx, std::int64_t ny, std::int64_t nz, double h, double aspect, double jitter) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec3> points;
  for (std::int64_t k = 0; k < nz; ++k)
    for (std::int64_t j = 0; j < ny; ++j)
      for (std::int64_t i = 0; i < nx; ++i)
        points.push_back({i * h + jitter * u(rng), j * h + jitter * u(rng), k * h / aspect});
  return grid_to_tets({nx, ny, nz}, points);
}

TEST(MeshConditioning, StretchedCellsGiveTheExactGradientOfALinearField) {
  // 100:1 cells: each point's 32 nearest neighbours lie in its own column (a line), so
  // the k-NN fit alone sees only ∂f/∂z.
  const TetMesh m = stretched(6, 6, 48, 1.0, 100.0, 0.0);
  const auto f = test::sample(m.points, linear);
  const auto nb = deriv::knn_neighbours(m.points, 32);
  for (Gradient g : {Gradient::knn_ls, Gradient::knn_wls, Gradient::knn_wls_dc}) {
    const auto d = deriv::mesh_derivatives(m, f, nb, {.gradient = g, .second = SecondDerivative::none});
    EXPECT_EQ(d.widened, m.points.size()) << "every column is a line";
    EXPECT_EQ(d.degenerate, 0u);
    // Float values (~1e-6 relative) over z offsets of 0.01: gz is good to ~1e-3.
    for (std::size_t i = 0; i < m.points.size(); ++i) {
      ASSERT_NEAR(d.gx[i], kG[0], 1e-3) << i;
      ASSERT_NEAR(d.gy[i], kG[1], 1e-3) << i;
      ASSERT_NEAR(d.gz[i], kG[2], 1e-3) << i;
    }
  }
}

TEST(MeshConditioning, NearlyCollinearNeighbourhoodsDoNotAmplifyTheGradient) {
  // Columns bent by 1e-4 of the cell width: the k-NN fit is solvable but ill-conditioned,
  // and f's curvature along the column leaks into the barely-spanned directions.
  const TetMesh m = stretched(10, 10, 60, 0.25, 100.0, 1e-4 * 0.25);
  const auto f = test::sample(m.points, [](const Vec3& p) {
    return std::sin(2 * p[0]) + std::cos(3 * p[1]) + 40 * p[2] * p[2];  // f_zz = 80
  });
  double exact_max = 0;
  std::vector<double> exact(m.points.size());
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    const Vec3& p = m.points[i];
    const double gx = 2 * std::cos(2 * p[0]), gy = -3 * std::sin(3 * p[1]), gz = 80 * p[2];
    exact[i] = std::sqrt(gx * gx + gy * gy + gz * gz);
    exact_max = std::max(exact_max, exact[i]);
  }
  const auto nb = deriv::knn_neighbours(m.points, 32);
  const auto d = deriv::mesh_derivatives(m, f, nb, {.gradient = Gradient::knn_wls, .second = SecondDerivative::none});
  EXPECT_GT(d.widened, m.points.size() / 2);
  std::vector<double> rel;
  double worst = 0;
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    worst = std::max(worst, static_cast<double>(d.gradmag[i]));
    rel.push_back(std::abs(d.gradmag[i] - exact[i]) / exact[i]);
  }
  EXPECT_LT(worst, 3 * exact_max) << "the largest |∇f| against the exact largest " << exact_max;
  EXPECT_LT(test::median(rel), 0.1);
}

TEST(MeshConditioning, HealthyNeighbourhoodsAreLeftAlone) {
  const auto& sc = test::sphere_case();
  const auto d = deriv::mesh_derivatives(sc.data.mesh(), sc.data.steps[0].values, sc.knn32,
                                         {.gradient = Gradient::knn_wls, .second = SecondDerivative::none});
  EXPECT_EQ(d.widened, 0u);
  EXPECT_EQ(d.degenerate, 0u);
}

TEST(MeshConditioning, WithoutTetsThereIsNoRingToWidenTo) {
  // The stretched grid's points alone: the fits stay k-NN ones, solved by pseudo-inverse.
  const TetMesh m = test::points_only(stretched(6, 6, 48, 1.0, 100.0, 0.0).points);
  const auto f = test::sample(m.points, linear);
  const auto d = deriv::mesh_derivatives(m, f, deriv::knn_neighbours(m.points, 32),
                                         {.gradient = Gradient::knn_wls, .second = SecondDerivative::none});
  EXPECT_EQ(d.widened, 0u);
  EXPECT_EQ(d.degenerate, m.points.size());
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    ASSERT_TRUE(std::isfinite(d.gradmag[i])) << i;
    ASSERT_NEAR(d.gz[i], kG[2], 1e-3) << i;  // the direction the line spans is still right
  }
}

TEST(MeshConditioning, CoincidentPointsKeepTheirTwinsExact) {
  // A Delaunay mesh with 40 points repeated at the same place (as PLOT3D grids collapse an
  // edge): the duplicates carry the same value and must not disturb any fit.
  TetMesh m = synth::delaunay(test::random_points(2000, 31));
  const std::size_t n = m.points.size();
  for (std::size_t i = 0; i < 40; ++i) m.points.push_back(m.points[i * 37]);
  const auto f = test::sample(m.points, linear);
  const auto d = deriv::mesh_derivatives(m, f, deriv::knn_neighbours(m.points, 32),
                                         {.gradient = Gradient::knn_wls, .second = SecondDerivative::hessian});
  EXPECT_EQ(d.degenerate, 0u);
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    ASSERT_NEAR(d.gx[i], kG[0], 1e-4) << i << (i >= n ? " (a duplicate)" : "");
    ASSERT_NEAR(d.gy[i], kG[1], 1e-4) << i;
    ASSERT_NEAR(d.gz[i], kG[2], 1e-4) << i;
  }
}

TEST(MeshConditioning, TwinsDoNotCrowdOutTheNeighbours) {
  // Every point of a Delaunay mesh repeated seven more times (outside any tet): with k = 9,
  // an unmerged search would give each row seven twins and two real neighbours, a fit no
  // ring can widen for the repeats. Merged, every row holds nine positions.
  TetMesh m = synth::delaunay(test::random_points(400, 17));
  const std::size_t n = m.points.size();
  for (int copy = 0; copy < 7; ++copy)
    for (std::size_t i = 0; i < n; ++i) m.points.push_back(m.points[i]);
  const auto f = test::sample(m.points, linear);
  const auto nb = deriv::knn_neighbours(m.points, 9);
  EXPECT_EQ(nb.merged, 7 * n);
  const auto d = deriv::mesh_derivatives(m, f, nb, {.gradient = Gradient::knn_wls, .second = SecondDerivative::none});
  EXPECT_EQ(d.degenerate, 0u);
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    ASSERT_NEAR(d.gx[i], kG[0], 1e-4) << i;
    ASSERT_NEAR(d.gy[i], kG[1], 1e-4) << i;
    ASSERT_NEAR(d.gz[i], kG[2], 1e-4) << i;
  }
}

}  // namespace
}  // namespace volsig
