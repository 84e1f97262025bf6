// SPDX-License-Identifier: MIT
// The tetrahedral ray caster against closed forms (METHODS.md §8): a homogeneous medium
// of opacity α per Δs₀ along a path of length L inside the mesh has A = 1 − (1 − α)^(L/Δs₀)
// whatever the tets, so every pixel is checked against the path length through the
// mesh's boxes, computed here by slab clipping (an oracle independent of the walk).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "mesh_fixtures.hpp"
#include "volsig/error.hpp"
#include "volsig/render.hpp"

namespace volsig::render {
namespace {

using test::cube_tets;
using test::plain_options;
using test::table_1d;

using Box = std::array<double, 6>;

// Length of the ray inside an axis-aligned box (t ≥ 0).
double chord(const Ray& r, const Box& b) {
  double t0 = 0, t1 = INFINITY;
  for (int a = 0; a < 3; ++a) {
    const double lo = b[2 * a], hi = b[2 * a + 1], o = r.origin[a], d = r.direction[a];
    if (d == 0) {
      if (o < lo || o > hi) return 0;
      continue;
    }
    double n = (lo - o) / d, f = (hi - o) / d;
    if (n > f) std::swap(n, f);
    t0 = std::max(t0, n);
    t1 = std::min(t1, f);
  }
  return std::max(0.0, t1 - t0);
}

double homogeneous(double alpha, double length, double reference) {
  return 1 - std::pow(1 - alpha, length / reference);
}

SampleChannels constant(const TetMesh& m, float v) {
  SampleChannels c;
  c.value.assign(m.points.size(), v);
  return c;
}

// Max |A − closed form| over all pixels for a constant medium of opacity alpha inside the
// union of disjoint boxes.
double max_closed_form_error(const TetMesh& mesh, const std::vector<Box>& boxes,
                             const RenderOptions& o, double alpha, RenderStats* stats = nullptr) {
  const MeshRenderer r(mesh, constant(mesh, 0.5f));
  const tf::Rgba c{0.2f, 0.6f, 1.0f, static_cast<float>(alpha)};
  const RgbaFloatImage img = r.render(table_1d({c}), o, stats);
  const View view(o.camera, r.bounds());
  const double ref = o.reference_step * r.reference_length();
  double worst = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const Ray ray = view.ray(x + 0.5, y + 0.5);
      double length = 0;
      for (const Box& b : boxes) length += chord(ray, b);
      const double a = homogeneous(alpha, length, ref);
      const auto px = img.at(x, y);
      worst = std::max({worst, std::abs(px[3] - a), std::abs(px[0] - 0.2 * a), std::abs(px[2] - 1.0 * a)});
    }
  return worst;
}

constexpr double kClosedFormTolerance = 1e-4;
const Box kUnit{0, 1, 0, 1, 0, 1};

TEST(MeshRenderer, HomogeneousCubeAlongAnAxis) {
  // n = 5: the centre pixel's ray runs exactly along a line of mesh edges (x = z = ½),
  // the hardest case for the exit-face test.
  for (std::int64_t n : {4, 5}) {
    const TetMesh mesh = cube_tets(n);
    const RenderOptions o = plain_options(0, 0, 33);
    const MeshRenderer r(mesh, constant(mesh, 0.5f));
    const RgbaFloatImage img = r.render(table_1d({{1, 1, 1, 0.1f}}), o);
    const double expected = homogeneous(0.1, 1.0, r.reference_length());
    const double centre = img.at(16, 16)[3];
    std::cout << "n=" << n << " centre A " << centre << " closed form " << expected << "\n";
    EXPECT_NEAR(centre, expected, kClosedFormTolerance);
    const double worst = max_closed_form_error(mesh, {kUnit}, o, 0.1);
    std::cout << "n=" << n << " max |A - closed form| over all pixels " << worst << "\n";
    RecordProperty("axis_max_error_n" + std::to_string(n), std::to_string(worst));
    EXPECT_LT(worst, kClosedFormTolerance);
  }
}

TEST(MeshRenderer, HomogeneousCubeObliqueAndPerspective) {
  const TetMesh mesh = cube_tets(6);
  for (bool ortho : {true, false}) {
    RenderOptions o = plain_options(30, 20, 41);
    o.camera.orthographic = ortho;
    o.step = 0.37;  // sub-steps must not matter for a homogeneous medium
    const double worst = max_closed_form_error(mesh, {kUnit}, o, 0.15);
    std::cout << (ortho ? "orthographic" : "perspective") << " max error " << worst << "\n";
    RecordProperty(ortho ? "oblique_ortho_max_error" : "oblique_persp_max_error", std::to_string(worst));
    EXPECT_LT(worst, kClosedFormTolerance);
  }
  // The centre ray passes through the cube's centre: L = 1 / max |d_a|.
  const RenderOptions o = plain_options(30, 20, 41);
  const MeshRenderer r(mesh, constant(mesh, 0.5f));
  const RgbaFloatImage img = r.render(table_1d({{1, 1, 1, 0.15f}}), o);
  const double pi = std::acos(-1.0), az = 30 * pi / 180, el = 20 * pi / 180;
  const double dmax = std::max({std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el)});
  EXPECT_NEAR(img.at(20, 20)[3], homogeneous(0.15, 1 / dmax, r.reference_length()), kClosedFormTolerance);
}

TEST(MeshRenderer, TwoCubesAlongTheViewMultiplyTransmittance) {
  // Cube 1 at y ∈ [0, 1] (value ¼), cube 2 at y ∈ [2, 3] (value ¾); the camera looks along
  // +y, so cube 1 is in front. Entries at ¼ and ¾ are exact table centres.
  const TetMesh mesh = test::merged(cube_tets(4), cube_tets(4, 0, 1, {0, 2, 0}));
  SampleChannels ch;
  ch.value.assign(mesh.points.size(), 0.25f);
  std::fill(ch.value.own().begin() + static_cast<std::ptrdiff_t>(mesh.points.size() / 2), ch.value.own().end(), 0.75f);
  const MeshRenderer r(mesh, ch);
  const tf::Rgba c1{1, 0, 0, 0.2f}, c2{0, 0, 1, 0.4f};
  const RenderOptions o = plain_options(0, 0, 31);
  RenderStats stats;
  const RgbaFloatImage img = r.render(table_1d({c1, c2}), o, &stats);
  const View view(o.camera, r.bounds());
  const double ref = r.reference_length();
  double worst = 0;
  std::size_t both = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const Ray ray = view.ray(x + 0.5, y + 0.5);
      const double l1 = chord(ray, kUnit), l2 = chord(ray, {0, 1, 2, 3, 0, 1});
      const double a1 = homogeneous(0.2, l1, ref), a2 = homogeneous(0.4, l2, ref);
      if (l1 > 0 && l2 > 0) ++both;
      const auto px = img.at(x, y);
      worst = std::max({worst, std::abs(px[3] - (1 - (1 - a1) * (1 - a2))), std::abs(px[0] - a1),
                        std::abs(px[2] - (1 - a1) * a2)});
    }
  std::cout << "two cubes: max error " << worst << ", reentries " << stats.reentries
            << ", rays through both " << both << "\n";
  RecordProperty("two_cubes_max_error", std::to_string(worst));
  EXPECT_LT(worst, kClosedFormTolerance);
  EXPECT_GT(both, 0u);
  EXPECT_EQ(stats.reentries, both);  // each such ray re-enters exactly once
}

TEST(MeshRenderer, LShapedMeshReentersThroughTheNotch) {
  // 2 × 2 × 1 cells of side ½ without cell (1, 1): rays from cell (0, 1) leave through the
  // notch and re-enter cell (1, 0).
  GridGeometry g;
  g.dims = {3, 3, 2};
  g.spacing = {0.5, 0.5, 0.5};
  TetMesh mesh = grid_to_tets(g);
  mesh.tets.erase(mesh.tets.begin() + 15, mesh.tets.begin() + 20);  // cell 1 + 2·1 = 3
  const std::vector<Box> boxes{{0, 0.5, 0, 0.5, 0, 0.5}, {0.5, 1, 0, 0.5, 0, 0.5}, {0, 0.5, 0.5, 1, 0, 0.5}};
  RenderStats stats;
  const double worst = max_closed_form_error(mesh, boxes, plain_options(-120, 15, 48), 0.2, &stats);
  std::cout << "L shape: max error " << worst << ", reentries " << stats.reentries << "\n";
  RecordProperty("l_shape_max_error", std::to_string(worst));
  EXPECT_LT(worst, kClosedFormTolerance);
  EXPECT_GT(stats.reentries, 0u);
}

// A linear field, a ramp TF: what the degenerate-tet tests compare. Steps in world units
// (Δs₀ = 0.1, Δs = 0.02): added tets change the mean edge length, the reference length.
RgbaFloatImage ramp_render(const TetMesh& mesh, RenderStats* stats = nullptr) {
  SampleChannels ch;
  ch.value = test::sampled(mesh, [](const Vec3& p) { return p[0] + 0.5 * p[1] + 0.25 * p[2]; });
  const MeshRenderer r(mesh, ch);
  tf::Table t = table_1d({{0, 0, 1, 0.02f}, {1, 0.5f, 0, 0.3f}}, 0, 1.75);
  RenderOptions o = plain_options(30, 20, 41);
  o.reference_step = 0.1 / r.reference_length();
  o.step = 0.02 / r.reference_length();
  return r.render(t, o, stats);
}

double max_diff(const RgbaFloatImage& a, const RgbaFloatImage& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    for (std::size_t k = 0; k < 4; ++k)
      d = std::max(d, static_cast<double>(std::abs(a.pixels[i][k] - b.pixels[i][k])));
  return d;
}

TEST(MeshRenderer, InvertedTetsRenderTheSame) {
  const TetMesh clean = cube_tets(5);
  TetMesh inverted = clean;
  for (Tet& t : inverted.tets) std::swap(t[0], t[1]);
  ASSERT_LT(signed_volume(inverted, inverted.tets[0]) * signed_volume(clean, clean.tets[0]), 0);
  const double d = max_diff(ramp_render(clean), ramp_render(inverted));
  std::cout << "inverted: max difference " << d << "\n";
  RecordProperty("inverted_max_difference", std::to_string(d));
  EXPECT_LT(d, 1e-5);
}

TEST(MeshRenderer, FlatTetIsSteppedOver) {
  // Split an interior face (a, b, c) between tets T1 = (a, b, c, p) and T2: a new vertex
  // m at the face's centroid, T1 → three tets (a, b, m, p), (b, c, m, p), (c, a, m, p), and
  // a flat tet (a, b, c, m) between them and T2. Conforming, same linear field.
  const TetMesh clean = cube_tets(5);
  const FaceAdjacency adj = compute_face_adjacency(clean);
  std::size_t best_t = 0;
  int best_f = -1;
  double best_d = INFINITY;
  for (std::size_t t = 0; t < clean.tets.size(); ++t)
    for (int f = 0; f < 4; ++f) {
      if (adj.neighbour[4 * t + static_cast<std::size_t>(f)] < 0) continue;
      Vec3 c{0, 0, 0};
      for (int i = 0; i < 4; ++i)
        if (i != f)
          for (int a = 0; a < 3; ++a) c[a] += clean.points[clean.tets[t][i]][a] / 3;
      const double d = std::hypot(c[0] - 0.45, c[1] - 0.5, c[2] - 0.55);
      if (d < best_d) best_d = d, best_t = t, best_f = f;
    }
  ASSERT_GE(best_f, 0);
  TetMesh mesh = clean;
  const Tet t1 = clean.tets[best_t];
  std::uint32_t abc[3];
  int m = 0;
  for (int i = 0; i < 4; ++i)
    if (i != best_f) abc[m++] = t1[i];
  const std::uint32_t p = t1[best_f], mid = static_cast<std::uint32_t>(mesh.points.size());
  Vec3 c{0, 0, 0};
  for (std::uint32_t v : abc)
    for (int a = 0; a < 3; ++a) c[a] += clean.points[v][a] / 3;
  mesh.points.push_back(c);
  mesh.tets[best_t] = {abc[0], abc[1], mid, p};
  mesh.tets.push_back({abc[1], abc[2], mid, p});
  mesh.tets.push_back({abc[2], abc[0], mid, p});
  mesh.tets.push_back({abc[0], abc[1], abc[2], mid});
  ASSERT_NEAR(signed_volume(mesh, mesh.tets.back()), 0, 1e-15);
  ASSERT_EQ(compute_face_adjacency(mesh).boundary_faces, adj.boundary_faces);  // conforming

  RenderStats stats;
  const double d = max_diff(ramp_render(clean), ramp_render(mesh, &stats));
  std::cout << "flat tet: max difference " << d << ", degenerate steps " << stats.degenerate << "\n";
  RecordProperty("flat_max_difference", std::to_string(d));
  EXPECT_LT(d, 1e-5);
  EXPECT_GT(stats.degenerate, 0u);  // rays did cross the flat tet
}

TEST(MeshRenderer, TwoDimensionalTableUsesGradmagAxis) {
  // value ½ sits midway between the value entries (¼, ¾); gradmag 3 is the centre of the
  // second gradmag entry, so α = (0.1 + 0.3)/2 and the first gradmag row never shows.
  const TetMesh mesh = cube_tets(4);
  SampleChannels ch = constant(mesh, 0.5f);
  ch.gradmag.assign(mesh.points.size(), 3.0f);
  tf::Table t = tf::make_table({tf::SpaceAxis{tf::Quantity::value, 0, 1, 2},
                                tf::SpaceAxis{tf::Quantity::gradmag, 0, 4, 2}});
  t.at(0, 0) = {1, 1, 1, 0.9f};
  t.at(1, 0) = {1, 1, 1, 0.9f};
  t.at(0, 1) = {1, 1, 1, 0.1f};
  t.at(1, 1) = {1, 1, 1, 0.3f};
  const MeshRenderer r(mesh, ch);
  const RgbaFloatImage img = r.render(t, plain_options(0, 0, 33));
  EXPECT_NEAR(img.at(16, 16)[3], homogeneous(0.2, 1.0, r.reference_length()), kClosedFormTolerance);

  const MeshRenderer no_gradmag(mesh, constant(mesh, 0.5f));
  try {
    (void)no_gradmag.render(t, plain_options(0, 0, 8));
    FAIL() << "expected volsig::Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "render/table");
  }
}

TEST(MeshRenderer, StatsAndEarlyTermination) {
  const TetMesh mesh = cube_tets(5);
  const MeshRenderer r(mesh, constant(mesh, 0.5f));
  RenderOptions o = plain_options(0, 0, 33);
  RenderStats full, early;
  const RgbaFloatImage a = r.render(table_1d({{1, 1, 1, 0.9f}}), o, &full);
  o.termination = 0.5;
  const RgbaFloatImage b = r.render(table_1d({{1, 1, 1, 0.9f}}), o, &early);
  // The unit cube covers 19 × 19 of the 33² pixels of the bounding sphere's view, the box
  // test every pixel whose ray meets the padded box.
  EXPECT_GE(full.rays, 19u * 19u);
  EXPECT_LT(early.samples, full.samples);
  EXPECT_EQ(full.reentries, 0u);
  EXPECT_GE(b.at(16, 16)[3], 0.5f);
  EXPECT_LT(b.at(16, 16)[3], a.at(16, 16)[3]);
  EXPECT_GT(full.seconds, 0);
}

// Empty-space skipping (mesh_skip.hpp) must not change the image: a radial field on a
// cube of tets with a TF transparent below 0.9, so the tets within 0.45 of the centre are empty
// and rays enter and leave the rest through the skip region's boundary. Skipping on and
// off give the same pixels (to float rounding), and skipping takes fewer TF lookups.
TEST(MeshRenderer, EmptySpaceSkippingKeepsTheImage) {
  const TetMesh mesh = test::cube_tets(17);
  SampleChannels ch;
  ch.value = test::sampled(mesh, [](const Vec3& p) {
    const double dx = p[0] - 0.5, dy = p[1] - 0.5, dz = p[2] - 0.5;
    return std::min(1.0, 2.0 * std::sqrt(dx * dx + dy * dy + dz * dz));
  });
  std::vector<tf::Rgba> e;
  for (int i = 0; i < 64; ++i) {
    const double v = (i + 0.5) / 64;
    e.push_back({static_cast<float>(v), 0.5f, static_cast<float>(1 - v), v < 0.9 ? 0.0f : 0.3f});
  }
  const tf::Table table = test::table_1d(std::move(e));
  const MeshRenderer r(mesh, ch);
  for (const bool ortho : {true, false}) {
    RenderOptions o = test::plain_options(35, 25, 48);
    o.camera.orthographic = ortho;
    RenderStats with{}, without{};
    o.empty_space_skipping = true;
    const RgbaFloatImage a = r.render(table, o, &with);
    o.empty_space_skipping = false;
    const RgbaFloatImage b = r.render(table, o, &without);
    double d = 0, total = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i)
      for (std::size_t k = 0; k < 4; ++k) {
        d = std::max(d, static_cast<double>(std::abs(a.pixels[i][k] - b.pixels[i][k])));
        total += b.pixels[i][k];
      }
    EXPECT_LE(d, 1e-5) << (ortho ? "orthographic" : "perspective");
    EXPECT_GT(total, 1.0);  // the shell is visible
    EXPECT_LT(with.samples, without.samples) << (ortho ? "orthographic" : "perspective");
    std::cout << "mesh skipping: max |diff| " << d << ", samples " << with.samples << " vs "
              << without.samples << "\n";
  }
}

TEST(MeshRenderer, RejectsBadInput) {
  TetMesh mesh = cube_tets(3);
  EXPECT_THROW(MeshRenderer(mesh, SampleChannels{}), Error);  // no value channel
  SampleChannels short_ch;
  short_ch.value.assign(3, 0.0f);
  EXPECT_THROW(MeshRenderer(mesh, short_ch), Error);
  TetMesh bad = mesh;
  bad.tets[0][0] = 100000;
  EXPECT_THROW(MeshRenderer(bad, constant(mesh, 0)), Error);
  const MeshRenderer r(mesh, constant(mesh, 0.5f));
  RenderOptions o = plain_options(0, 0, 8);
  o.step = 0;
  EXPECT_THROW((void)r.render(table_1d({{1, 1, 1, 0.5f}}), o), Error);
}

}  // namespace
}  // namespace volsig::render
