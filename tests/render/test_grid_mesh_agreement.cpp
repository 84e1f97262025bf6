// SPDX-License-Identifier: MIT
// Grid and mesh ray casters agree (METHODS.md §8): on a linear field both
// interpolants are exact, so only the quadrature differs; on the blurred sphere the
// trilinear and the piecewise-linear (Delaunay) interpolants of the same nodes differ by
// O(h²) and the images by little. Both run with the same absolute Δs and Δs₀.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>

#include "mesh_fixtures.hpp"
#include "volsig/render.hpp"
#include "volsig/synth.hpp"

namespace volsig::render {
namespace {

// A smooth 1D table over [0, 1]: colour ramp, opacity from `alpha`.
template <class F>
tf::Table smooth_table(F alpha, int n = 128) {
  std::vector<tf::Rgba> e;
  for (int i = 0; i < n; ++i) {
    const double v = (i + 0.5) / n;
    e.push_back({static_cast<float>(v), static_cast<float>(1 - v), 0.5f, static_cast<float>(alpha(v))});
  }
  return test::table_1d(std::move(e));
}

// The same absolute steps on the mesh as on the grid (whose reference length is h).
RenderOptions for_mesh(RenderOptions o, double grid_ref, double mesh_ref) {
  o.step *= grid_ref / mesh_ref;
  o.reference_step *= grid_ref / mesh_ref;
  return o;
}

std::vector<Vec3> node_positions(const GridGeometry& g) {
  std::vector<Vec3> p;
  for (std::int64_t k = 0; k < g.dims[2]; ++k)
    for (std::int64_t j = 0; j < g.dims[1]; ++j)
      for (std::int64_t i = 0; i < g.dims[0]; ++i) p.push_back(g.position(i, j, k));
  return p;
}

double max_diff(const RgbaFloatImage& a, const RgbaFloatImage& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    for (std::size_t k = 0; k < 4; ++k)
      d = std::max(d, static_cast<double>(std::abs(a.pixels[i][k] - b.pixels[i][k])));
  return d;
}

TEST(GridMeshAgreement, LinearFieldMatchesGridCaster) {
  const GridGeometry grid = cube_grid(9);
  SampleChannels ch;
  for (const Vec3& p : node_positions(grid)) ch.value.push_back(static_cast<float>(p[0]));
  const GridRenderer g(grid, ch);
  const MeshRenderer m(grid_to_tets(grid), ch);
  const tf::Table t = smooth_table([](double v) { return 0.02 + 0.25 * v; });
  RenderOptions o = test::plain_options(30, 20, 48);
  o.step = 0.02;  // fine: only the quadrature differs
  o.empty_space_skipping = false;
  const RgbaFloatImage gi = g.render(t, o);
  const RgbaFloatImage mi = m.render(t, for_mesh(o, g.reference_length(), m.reference_length()));
  const double e = rmse(gi, mi), d = max_diff(gi, mi);
  std::cout << "linear field: grid vs mesh RMSE " << e << ", max difference " << d << "\n";
  RecordProperty("linear_rmse", std::to_string(e));
  RecordProperty("linear_max_difference", std::to_string(d));
  EXPECT_LT(e, 1e-3);
  EXPECT_LT(d, 5e-3);
}

struct SphereScene {
  Dataset grid;
  TetMesh mesh;
  SampleChannels channels;  // value per node
};

// The blurred sphere on an n³ grid and the Delaunay tetrahedralisation of the same nodes.
const SphereScene& sphere_scene() {
  static const SphereScene s = [] {
    constexpr std::int64_t kNodes = 64;
    SphereScene sc;
    const synth::BlurredSphere sphere;
    sc.grid = synth::sphere_grid(sphere, kNodes);
    const auto start = std::chrono::steady_clock::now();
    sc.mesh = synth::delaunay(node_positions(sc.grid.grid()));
    std::cout << "Delaunay of " << kNodes << "³ nodes: " << sc.mesh.tets.size() << " tets in "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() << " s\n";
    sc.channels.value = sc.grid.steps[0].values.to_vector();
    return sc;
  }();
  return s;
}

// Opacity on the sphere's boundary layer (f around ½), as a boundary TF would put it.
tf::Table boundary_table() {
  return smooth_table([](double v) { return 0.4 * std::exp(-std::pow((v - 0.5) / 0.2, 2)); });
}

TEST(GridMeshAgreement, BlurredSphereGridAndDelaunayAgree) {
  const SphereScene& s = sphere_scene();
  const GridRenderer g(s.grid.grid(), SampleChannels{.value = s.channels.value});
  const MeshRenderer m(s.mesh, SampleChannels{.value = s.channels.value});
  RenderOptions o = test::plain_options(30, 20, 96);
  o.camera.orthographic = false;
  o.termination = 0.99;
  const tf::Table t = boundary_table();
  RenderStats gs, ms;
  const RgbaFloatImage gi = g.render(t, o, &gs);
  const RgbaFloatImage mi = m.render(t, for_mesh(o, g.reference_length(), m.reference_length()), &ms);
  const double e = rmse(gi, mi), d = max_diff(gi, mi);
  std::cout << "sphere 64³: grid vs Delaunay mesh RMSE " << e << ", max difference " << d
            << " (grid " << gs.seconds * 1e3 << " ms, mesh " << ms.seconds * 1e3 << " ms, "
            << ms.samples << " mesh samples, " << ms.degenerate << " degenerate steps)\n";
  RecordProperty("sphere_rmse", std::to_string(e));
  RecordProperty("sphere_max_difference", std::to_string(d));
  // Measured 0.0076. The sphere's boundary layer is only ~2 voxels wide at 64³ (|t| < 2
  // spans b/3), so the trilinear and the Delaunay interpolants of the same nodes really
  // differ there: a 5-tet split of the same grid lies 0.0053 from the grid image and
  // 0.0084 from the Delaunay one, and halving neither step changes that; the differences
  // sit at the silhouette (tangent rays through the layer), the mean |ΔA| is ~1 %.
  EXPECT_LT(e, 0.012);
}

TEST(GridMeshAgreement, MeshImageIndependentOfThreadCount) {
  // The sphere on 20 000 random points (Delaunay), analytic gradient, shading on.
  const synth::BlurredSphere sphere;
  const Dataset d = synth::sphere_mesh(sphere, synth::PointDistribution::random, 20000, 3);
  SampleChannels ch;
  ch.value = d.steps[0].values.to_vector();
  for (const Vec3& p : d.mesh().points) {
    const Vec3 gr = sphere.gradient(p);
    ch.gx.push_back(static_cast<float>(gr[0]));
    ch.gy.push_back(static_cast<float>(gr[1]));
    ch.gz.push_back(static_cast<float>(gr[2]));
  }
  const MeshRenderer m(d.mesh(), ch);
  RenderOptions o = test::plain_options(-40, 35, 64);
  o.camera.orthographic = false;
  o.lighting.enabled = true;
  o.termination = 0.95;
  o.tile = 8;
  const tf::Table t = boundary_table();
  o.threads = 1;
  const RgbaFloatImage a = m.render(t, o);
  o.threads = 2;
  const RgbaFloatImage b = m.render(t, o);
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  EXPECT_EQ(std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(RgbaFloat)), 0);
  double coverage = 0;
  for (const RgbaFloat& p : a.pixels) coverage += p[3];
  EXPECT_GT(coverage, 100);  // the sphere is in the picture
}

}  // namespace
}  // namespace volsig::render
