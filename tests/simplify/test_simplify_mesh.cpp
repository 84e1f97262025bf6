// SPDX-License-Identifier: MIT
// Simplified meshes against invariants: valid tets (each interior face between two tets on
// opposite sides, nothing below the quality bound), a manifold boundary within the
// tolerance of the original, a linear field reproduced exactly, the zone's samples kept in
// it, and the histogram term keeping the histogram closer than the same collapses without it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "simplify/tet_geometry.hpp"
#include "volsig/error.hpp"
#include "volsig/simplify.hpp"
#include "volsig/synth.hpp"

namespace volsig::test {
namespace {

using Face = std::array<std::uint32_t, 3>;

const Dataset& sphere() {
  static const Dataset d = synth::sphere_mesh({}, synth::PointDistribution::homogeneous, 4000, 1);
  return d;
}

std::span<const float> values(const Dataset& d) { return d.steps[0].values.span(); }

// face (sorted) → the tets' opposite vertices.
std::map<Face, std::vector<std::uint32_t>> faces_of(const TetMesh& m) {
  std::map<Face, std::vector<std::uint32_t>> faces;
  for (const Tet& t : m.tets)
    for (int k = 0; k < 4; ++k) {
      Face f{};
      int j = 0;
      for (int i = 0; i < 4; ++i)
        if (i != k) f[static_cast<std::size_t>(j++)] = t[static_cast<std::size_t>(i)];
      std::sort(f.begin(), f.end());
      faces[f].push_back(t[static_cast<std::size_t>(k)]);
    }
  return faces;
}

double side(const TetMesh& m, const Face& f, std::uint32_t v) {
  return simplify::detail::tet_volume(m.points[f[0]], m.points[f[1]], m.points[f[2]], m.points[v]);
}

double total_volume(const TetMesh& m) {
  double v = 0;
  for (const Tet& t : m.tets) v += std::abs(signed_volume(m, t));
  return v;
}

// The checks every simplified mesh must pass.
void expect_valid(const TetMesh& before, const simplify::SimplifyResult& r, double quality_bound) {
  const TetMesh& m = r.mesh;
  ASSERT_FALSE(m.tets.empty());
  double worst = 1;
  for (const Tet& t : m.tets) {
    EXPECT_NE(signed_volume(m, t), 0.0);
    worst = std::min(worst, simplify::mean_ratio(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]));
  }
  EXPECT_GE(worst, quality_bound - 1e-12);
  EXPECT_NEAR(worst, r.min_quality_after, 1e-12);
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> boundary_edges;
  std::size_t boundary = 0;
  for (const auto& [f, opposite] : faces_of(m)) {
    ASSERT_LE(opposite.size(), 2u) << "a face shared by more than two tets";
    if (opposite.size() == 2) {
      // The two tets lie on opposite sides of their face: no overlap, no inversion.
      EXPECT_LT(side(m, f, opposite[0]) * side(m, f, opposite[1]), 0.0);
    } else {
      ++boundary;
      for (int e = 0; e < 3; ++e) ++boundary_edges[{f[static_cast<std::size_t>(e)], f[static_cast<std::size_t>((e + 1) % 3)]}];
    }
  }
  EXPECT_GT(boundary, 0u);
  for (const auto& [e, n] : boundary_edges)
    if (e.first < e.second) {
      const int both = n + boundary_edges[{e.second, e.first}];
      EXPECT_EQ(both, 2) << "boundary edge " << e.first << "-" << e.second << " in " << both << " boundary faces";
    }
  // The domain: within the boundary's tolerance of the original volume.
  EXPECT_NEAR(total_volume(m), total_volume(before), 0.02 * total_volume(before));
}

TEST(SimplifyMesh, SphereMeshIsValidAndReachesTheTarget) {
  const Dataset& d = sphere();
  simplify::SimplifyOptions o;
  o.target = 0.2;
  const auto r = simplify::simplify_mesh(d.mesh(), values(d), {}, o);
  EXPECT_TRUE(r.reached_target);
  EXPECT_LE(r.mesh.tets.size(), static_cast<std::size_t>(std::ceil(0.2 * static_cast<double>(d.mesh().tets.size()))));
  EXPECT_GT(r.mesh.tets.size(), d.mesh().tets.size() / 10);
  expect_valid(d.mesh(), r, std::min(o.min_quality, r.min_quality_before));
  // Half-edge collapses keep the kept vertices where they were, with their values.
  ASSERT_EQ(r.kept.size(), r.mesh.points.size());
  for (std::size_t i = 0; i < r.kept.size(); ++i) {
    EXPECT_EQ(r.mesh.points[i], d.mesh().points[r.kept[i]]);
    EXPECT_EQ(r.values[i], values(d)[r.kept[i]]);
  }
  EXPECT_EQ(r.kept.size() + r.removed.size(), d.mesh().points.size());
}

// A ball: random points inside and on its sphere, tetrahedralised, so that the boundary
// is curved and has vertices to remove (a cube's hull has only its corners).
TetMesh ball() {
  std::mt19937 rng(9);
  std::normal_distribution<double> n;
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> points;
  for (int i = 0; i < 3000; ++i) {
    Vec3 x{n(rng), n(rng), n(rng)};
    const double r = std::hypot(x[0], x[1], x[2]);
    const double to = i < 1000 ? 1.0 : std::cbrt(u(rng)) * 0.98;  // 1000 on the sphere
    for (double& c : x) c *= to / r;
    points.push_back(x);
  }
  return synth::delaunay(points);
}

TEST(SimplifyMesh, LinearFieldIsReproducedAndTheBoundaryStaysClose) {
  const TetMesh mesh = ball();
  std::vector<float> f(mesh.points.size());
  for (std::size_t i = 0; i < f.size(); ++i)
    f[i] = static_cast<float>(0.25 + mesh.points[i][0] - 2 * mesh.points[i][1] + 0.5 * mesh.points[i][2]);
  simplify::SimplifyOptions o;
  o.target = 0.1;
  const auto r = simplify::simplify_mesh(mesh, f, {}, o);
  expect_valid(mesh, r, std::min(o.min_quality, r.min_quality_before));
  const auto b = mesh.bounds();
  const double tol = o.surface_tolerance * std::hypot(b[1] - b[0], b[3] - b[2], b[5] - b[4]);
  std::vector<std::uint8_t> on_boundary(mesh.points.size(), 0);
  for (const auto& [face, opposite] : faces_of(mesh))
    if (opposite.size() == 1)
      for (std::uint32_t v : face) on_boundary[v] = 1;
  // The removed interior vertices lie inside the new mesh, where its interpolant is f
  // itself (to float rounding).
  std::vector<Vec3> pts;
  std::vector<float> exact;
  for (std::uint32_t v : r.removed)
    if (!on_boundary[v]) pts.push_back(mesh.points[v]), exact.push_back(f[v]);
  ASSERT_GT(pts.size(), 1000u);
  const auto e = simplify::interpolation_error(r.mesh, r.values, pts, exact);
  EXPECT_EQ(e.outside, 0u);
  EXPECT_LT(e.max, 1e-5);
  // Every removed boundary vertex lies within tol of the new boundary surface.
  std::vector<Face> surface;
  for (const auto& [face, opposite] : faces_of(r.mesh))
    if (opposite.size() == 1) surface.push_back(face);
  std::size_t checked = 0;
  for (std::uint32_t v : r.removed) {
    if (!on_boundary[v]) continue;
    double dist = 1e300;
    for (const Face& s : surface)
      dist = std::min(dist, simplify::detail::point_triangle_distance(mesh.points[v], r.mesh.points[s[0]],
                                                                      r.mesh.points[s[1]], r.mesh.points[s[2]]));
    EXPECT_LE(dist, tol * (1 + 1e-9));
    ++checked;
  }
  EXPECT_GT(checked, 0u);
}

// Points crowd the shell (the boundary-refined set).
const Dataset& refined_sphere() {
  static const Dataset d = synth::sphere_mesh({}, synth::PointDistribution::boundary, 20000, 1);
  return d;
}

TEST(SimplifyMesh, SamplesInTheZoneStayInIt) {
  const Dataset& d = refined_sphere();
  const auto g = simplify::ring_gradient_magnitude(d.mesh(), values(d), deriv::Gradient::knn_wls);
  // The shell: values between 0.2 and 0.8 with a high gradient (above a third of the 99th
  // percentile of |∇f|).
  std::vector<float> sorted = g;
  std::sort(sorted.begin(), sorted.end());
  const double g99 = sorted[sorted.size() * 99 / 100];
  const auto zone = simplify::box_zone(0.2, 0.8, g99 / 3, 10 * g99);
  std::size_t in = 0;
  for (std::size_t i = 0; i < g.size(); ++i) in += zone.contains(values(d)[i], g[i]) ? 1 : 0;
  ASSERT_GT(in, 100u);
  simplify::SimplifyOptions o;
  o.target = 0.2;
  const auto r = simplify::simplify_mesh(d.mesh(), values(d), zone, o);
  EXPECT_EQ(r.feature_samples, in);
  // Every kept vertex that was in the zone is in it by the simplified mesh's gradient.
  const auto g1 = simplify::ring_gradient_magnitude(r.mesh, r.values, deriv::Gradient::knn_wls);
  std::size_t kept_in = 0;
  for (std::size_t i = 0; i < r.kept.size(); ++i)
    if (zone.contains(values(d)[r.kept[i]], g[r.kept[i]])) {
      ++kept_in;
      EXPECT_TRUE(zone.contains(r.values[i], g1[i])) << "vertex " << r.kept[i] << " left the zone";
    }
  EXPECT_EQ(r.feature_samples_kept, kept_in);
}

TEST(SimplifyMesh, TheHistogramTermsKeepTheHistogramCloser) {
  // On the boundary-refined sphere the cheapest collapses for f alone are in the flat
  // inside and outside, which then lose their share of the histogram.
  const Dataset& d = refined_sphere();
  simplify::SimplifyOptions with, without;
  with.target = without.target = 0.2;
  without.histogram_weight = without.balance_weight = 0;
  const auto a = simplify::simplify_mesh(d.mesh(), values(d), {}, with);
  const auto b = simplify::simplify_mesh(d.mesh(), values(d), {}, without);
  const auto ca = simplify::compare_meshes(d.mesh(), values(d), a.mesh, a.values, {}, with.gradient);
  const auto cb = simplify::compare_meshes(d.mesh(), values(d), b.mesh, b.values, {}, with.gradient);
  EXPECT_LT(ca.l1, cb.l1);
  EXPECT_LT(ca.emd, cb.emd);
}

TEST(SimplifyMesh, BadInputIsAnError) {
  const Dataset& d = sphere();
  simplify::SimplifyOptions o;
  EXPECT_THROW(simplify::simplify_mesh(TetMesh{}, {}, {}, o), Error);
  EXPECT_THROW(simplify::simplify_mesh(d.mesh(), values(d).subspan(1), {}, o), Error);
  for (double t : {0.0, -1.0, 1.5, std::nan("")}) {
    o.target = t;
    EXPECT_THROW(simplify::simplify_mesh(d.mesh(), values(d), {}, o), Error) << t;
  }
  o = {};
  o.gradient = deriv::Gradient::prewitt;
  EXPECT_THROW(simplify::simplify_mesh(d.mesh(), values(d), {}, o), Error);
  EXPECT_THROW(simplify::box_zone(1, 0, 0, 1), Error);
}

}  // namespace
}  // namespace volsig::test
