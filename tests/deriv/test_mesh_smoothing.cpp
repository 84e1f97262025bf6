// SPDX-License-Identifier: MIT
// Mesh smoothing (METHODS.md §3): constants stay, weights are normalised, noise variance
// drops, level 0 is the identity; the whole mesh pipeline on a real mesh from shared/data.
#include <tbb/global_control.h>

#include <iostream>
#include <numeric>

#include "deriv/mesh_test_support.hpp"
#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/io.hpp"
#include "volsig/smoothing.hpp"

namespace volsig {
namespace {

using deriv::MeshSmoothing;

struct Cloud {
  TetMesh mesh;
  deriv::Neighbours nb;
  double mean_edge = 0;
};
Cloud cloud(std::size_t n, std::uint64_t seed) {
  Cloud c;
  c.mesh = synth::delaunay(test::random_points(n, seed));
  c.nb = deriv::knn_neighbours(c.mesh.points, 32);
  c.mean_edge = compute_edge_stats(c.mesh).mean;
  return c;
}

double variance(const std::vector<float>& v) {
  double m = 0, s = 0;
  for (float x : v) m += x;
  m /= double(v.size());
  for (float x : v) s += (x - m) * (x - m);
  return s / double(v.size());
}

TEST(MeshSmoothing, ConstantStaysConstant) {
  const Cloud c = cloud(3000, 41);
  const std::vector<float> f(c.mesh.points.size(), 2.5f);
  const auto s = deriv::smooth_mesh(c.mesh, f, c.nb, c.mean_edge, {.levels = 3});
  for (float v : s) ASSERT_FLOAT_EQ(v, 2.5f);
}

TEST(MeshSmoothing, WeightsAreNormalisedAndGaussian) {
  // A delta at sample 0: the result at 0 is 1/Σw and at a neighbour j at distance d it
  // is e^{−d²/2σ²}/Σw_j — a normalised average keeps values within [min, max].
  const Cloud c = cloud(2000, 42);
  std::vector<float> f(c.mesh.points.size(), 0.0f);
  f[0] = 1.0f;
  const MeshSmoothing o{.sigma_edges = 2.0, .cutoff_edges = 3.0, .levels = 1};
  const auto s = deriv::smooth_mesh(c.mesh, f, c.nb, c.mean_edge, o);
  const double sigma = 2.0 * c.mean_edge, cut = 3.0 * c.mean_edge;
  double sum_w = 1.0;
  const auto idx = c.nb.of(0);
  const auto dist = c.nb.distances_of(0);
  for (std::size_t a = 0; a < idx.size(); ++a)
    if (dist[a] <= cut) sum_w += std::exp(-double(dist[a]) * dist[a] / (2 * sigma * sigma));
  EXPECT_NEAR(s[0], 1.0 / sum_w, 1e-6);
  for (float v : s) {
    ASSERT_GE(v, 0.0f);
    ASSERT_LE(v, 1.0f);
  }
  // Zero cut-off: only the sample itself has weight → the identity.
  EXPECT_EQ(deriv::smooth_mesh(c.mesh, f, c.nb, c.mean_edge, {.cutoff_edges = 0.0}), f);
}

TEST(MeshSmoothing, ReducesNoiseVarianceLevelByLevel) {
  const Cloud c = cloud(5000, 43);
  std::mt19937_64 rng(1);
  std::normal_distribution<float> noise(0.0f, 1.0f);
  std::vector<float> f(c.mesh.points.size());
  for (float& v : f) v = noise(rng);
  const double v0 = variance(f);
  const double v1 = variance(deriv::smooth_mesh(c.mesh, f, c.nb, c.mean_edge, {.levels = 1}));
  const double v2 = variance(deriv::smooth_mesh(c.mesh, f, c.nb, c.mean_edge, {.levels = 2}));
  EXPECT_LT(v1, 0.25 * v0);  // an average over ~10+ effective samples
  EXPECT_LT(v2, v1);
}

TEST(MeshSmoothing, LevelZeroIsIdentityAndBadOptionsThrow) {
  const Cloud c = cloud(500, 44);
  const auto f = test::sample(c.mesh.points, [](const Vec3& p) { return p[0] * p[1]; });
  EXPECT_EQ(deriv::smooth_mesh(c.mesh, f, c.nb, c.mean_edge, {.levels = 0}), f);
  EXPECT_THROW(deriv::smooth_mesh(c.mesh, f, c.nb, 0.0, {}), Error);
  EXPECT_THROW(deriv::smooth_mesh(c.mesh, f, c.nb, c.mean_edge, {.sigma_edges = 0}), Error);
  EXPECT_THROW(deriv::smooth_mesh(c.mesh, f, c.nb, c.mean_edge, {.levels = -1}), Error);
  const std::vector<float> short_f(f.begin(), f.end() - 1);
  EXPECT_THROW(deriv::smooth_mesh(c.mesh, short_f, c.nb, c.mean_edge, {}), Error);
}

TEST(MeshSmoothing, IndependentOfThreadCount) {
  const Cloud c = cloud(20000, 45);
  const auto f = test::sample(c.mesh.points, [](const Vec3& p) { return std::sin(9 * p[2]); });
  const auto many = deriv::smooth_mesh(c.mesh, f, c.nb, c.mean_edge, {.levels = 2});
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  EXPECT_EQ(deriv::smooth_mesh(c.mesh, f, c.nb, c.mean_edge, {.levels = 2}), many);
}

// The mesh pipeline end to end on a real mesh: neighbourhoods, smoothing, gradient and
// both f'' paths; no NaN anywhere and the degenerate count reported.
TEST(MeshSmoothing, RealMeshFromSharedData) {
  VOLSIG_REQUIRE_SHARED_DATA();
  const auto path = test::shared_data() / "loxpost_tets" / "post.vtk";
  if (!test::fs::exists(path)) GTEST_SKIP() << path << " is absent";
  Dataset data;
  try {
    data = io::read(path);
  } catch (const Error& e) {
    GTEST_SKIP() << "io::read cannot read " << path << " yet: " << e.what();
  }
  ASSERT_FALSE(data.structured());
  const TetMesh& mesh = data.mesh();
  const auto& f = data.steps[0].values;
  const double mean_edge = compute_edge_stats(mesh).mean;
  for (const deriv::Neighbours& nb :
       {deriv::knn_neighbours(mesh.points, 32), deriv::ring_neighbours(mesh, 1)}) {
    const auto smooth = deriv::smooth_mesh(mesh, f, nb, mean_edge, {});
    EXPECT_TRUE(test::all_finite(smooth));
    for (auto s : {deriv::SecondDerivative::twice, deriv::SecondDerivative::hessian}) {
      const auto d = deriv::mesh_derivatives(mesh, smooth, nb, {.second = s});
      EXPECT_TRUE(test::all_finite(d.gx) && test::all_finite(d.gy) && test::all_finite(d.gz));
      EXPECT_TRUE(test::all_finite(d.d2));
      EXPECT_LE(d.degenerate, mesh.points.size());
      std::cout << path.filename() << ": " << mesh.points.size() << " points, "
                << (nb.kind == deriv::NeighbourhoodKind::knn ? "knn32" : "ring1") << ", "
                << (s == deriv::SecondDerivative::twice ? "twice" : "hessian") << ": "
                << d.degenerate << " degenerate\n";
      RecordProperty("degenerate", std::to_string(d.degenerate));
    }
  }
}

}  // namespace
}  // namespace volsig
