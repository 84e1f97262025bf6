// SPDX-License-Identifier: MIT
// The grid ray caster (render.hpp, METHODS.md §8): the closed-form transmittance of a
// homogeneous cube (axis-aligned, oblique, rotated grid), convergence with the step on the
// blurred sphere, thread/tile invariance, empty-space skipping on vs off, a value × |∇f|
// table against a quadrature of the analytic field, and the progressive mode.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <numbers>
#include <set>

#include "volsig/error.hpp"
#include "volsig/render.hpp"
#include "volsig/synth.hpp"

namespace volsig::render {
namespace {

struct Scene {
  GridGeometry grid;
  SampleChannels channels;
};

// The blurred sphere on n³ nodes with its analytic value, |∇f| and gradient (so these
// tests do not depend on the derivative estimators).
Scene sphere_scene(std::int64_t n, const synth::BlurredSphere& sphere = {}) {
  Dataset d = synth::sphere_grid(sphere, n);
  Scene s{d.grid(), {}};
  for (auto& f : synth::sphere_analytic_arrays(sphere, d)) {
    if (f.name == "f_analytic") s.channels.value = f.values.to_vector();
    if (f.name == "gradmag_analytic") s.channels.gradmag = f.values.to_vector();
    if (f.name == "gradient_x_analytic") s.channels.gx = f.values.to_vector();
    if (f.name == "gradient_y_analytic") s.channels.gy = f.values.to_vector();
    if (f.name == "gradient_z_analytic") s.channels.gz = f.values.to_vector();
  }
  return s;
}

// A 1D table over value ∈ [0, 1] from a function of the entry centre.
template <class F>
tf::Table table_1d(int bins, F f) {
  tf::Table t = tf::make_table({tf::SpaceAxis{tf::Quantity::value, 0, 1, bins}});
  for (int i = 0; i < bins; ++i) t.at(i) = f((i + 0.5) / bins);
  return t;
}

// Peaked at the sphere's boundary value 0.5, with a colour ramp over value.
tf::Table boundary_tf() {
  return table_1d(128, [](double v) {
    const double a = 0.6 * std::exp(-std::pow((v - 0.5) / 0.12, 2));
    return tf::Rgba{float(v), float(1 - v), 0.5f, float(a)};
  });
}

RenderOptions options(int size, bool ortho = true) {
  RenderOptions o;
  o.camera.width = o.camera.height = size;
  o.camera.orthographic = ortho;
  return o;
}

double max_abs_diff(const RgbaFloatImage& a, const RgbaFloatImage& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    for (std::size_t k = 0; k < 4; ++k) m = std::max(m, double(std::abs(a.pixels[i][k] - b.pixels[i][k])));
  return m;
}

// --- closed form ------------------------------------------------------------------------

struct CubeCase {
  const char* name;
  double azimuth, elevation;
  bool ortho;
  double length;   // path length through the cube along the centre ray
  double rotate;   // grid rotation about z through the cube's centre, degrees
};

// A homogeneous cube of side 1 (9³ nodes, spacing 1/8), constant colour c and α per Δs₀:
// T = (1 − α)^(L/Δs₀) along the centre ray for any step, so A = 1 − T and C = c·A.
TEST(GridRenderer, HomogeneousCubeHasTheAnalyticTransmittance) {
  const tf::Rgba c{0.2f, 0.6f, 0.9f, 0.3f};
  const tf::Table table = table_1d(8, [&](double) { return c; });
  const double diagonal_elevation = std::atan(1 / std::sqrt(2.0)) * 180 / std::numbers::pi;
  const CubeCase cases[] = {{"axis", 0, 0, true, 1, 0},
                            {"diagonal", 45, diagonal_elevation, false, std::sqrt(3.0), 0},
                            {"face diagonal", 45, 0, true, std::sqrt(2.0), 0},
                            {"rotated grid", 30, 0, true, 1, 30}};
  for (const CubeCase& cc : cases) {
    GridGeometry g = cube_grid(9);
    const double a = cc.rotate * std::numbers::pi / 180, ca = std::cos(a), sa = std::sin(a);
    g.direction = {ca, -sa, 0, sa, ca, 0, 0, 0, 1};
    // Keep the cube's centre at (½, ½, ½): origin = centre − R·(½, ½, ½).
    g.origin = {0.5 - 0.5 * (ca - sa), 0.5 - 0.5 * (sa + ca), 0};
    SampleChannels ch;
    ch.value.assign(g.node_count(), 0.5f);
    const GridRenderer r(g, ch);
    EXPECT_DOUBLE_EQ(r.reference_length(), 0.125);
    for (double ref : {1.0, 0.5})
      for (double step : {1.0, 0.7, 0.5, 0.3, 0.11}) {
        RenderOptions o = options(33, cc.ortho);
        o.camera.azimuth = cc.azimuth, o.camera.elevation = cc.elevation;
        o.camera.look_at = Vec3{0.5, 0.5, 0.5};
        o.step = step, o.reference_step = ref, o.termination = 2, o.lighting.enabled = false;
        const RgbaFloatImage img = r.render(table, o);
        const double A = 1 - std::pow(1 - c.a, cc.length / (ref * 0.125));
        const auto px = img.at(16, 16);
        EXPECT_NEAR(px[3], A, 1e-4) << cc.name << " step " << step << " ref " << ref;
        EXPECT_NEAR(px[0], c.r * A, 1e-4) << cc.name;
        EXPECT_NEAR(px[1], c.g * A, 1e-4) << cc.name;
        EXPECT_NEAR(px[2], c.b * A, 1e-4) << cc.name;
      }
  }
}

// A constant cube of α = 0.5 per Δs₀ seen face-on, unshaded: every central ray crosses
// 8 cells.
struct FaceOnCube {
  GridRenderer renderer;
  tf::Table table;
  RenderOptions options;
};
FaceOnCube face_on_cube() {
  const GridGeometry g = cube_grid(9);
  SampleChannels ch;
  ch.value.assign(g.node_count(), 0.5f);
  FaceOnCube c{GridRenderer(g, ch), table_1d(4, [](double) { return tf::Rgba{1, 1, 1, 0.5f}; }), options(33)};
  c.options.camera.azimuth = 0, c.options.camera.elevation = 0, c.options.lighting.enabled = false;
  return c;
}

// Early termination stops at the first sample with A ≥ termination.
TEST(GridRenderer, EarlyTerminationStopsTheRay) {
  auto [r, table, o] = face_on_cube();
  o.step = 1, o.termination = 0.9;
  o.jitter = false;  // samples on whole steps from the entry, so they can be counted
  // α' = 0.5 per step: A = 0.5, 0.75, 0.875, 0.9375 → stops after 4 of the 8 samples.
  EXPECT_NEAR(r.render(table, o).at(16, 16)[3], 0.9375, 1e-6);
  o.termination = 2;
  EXPECT_NEAR(r.render(table, o).at(16, 16)[3], 1 - std::pow(0.5, 8), 1e-6);
}

// --- the blurred sphere ---------------------------------------------------------------------

// The default sphere's boundary is about two cells wide at 64³ (METHODS.md §9), so the
// default step resolves it only roughly; a wider boundary (b = 0.3, ≈ 6 cells) shows the
// midpoint rule's fast convergence. Bounds stated per case for the default step 0.5.
TEST(GridRenderer, ConvergesWithTheStep) {
  struct Case {
    const char* name;
    double width, bound;
  };
  for (const Case& c : {Case{"b = 0.09375 (default)", 0.09375, 0.02}, Case{"b = 0.3", 0.3, 4e-3}}) {
    synth::BlurredSphere sphere;
    sphere.width = c.width;
    const Scene s = sphere_scene(64, sphere);
    const GridRenderer r(s.grid, s.channels);
    const tf::Table table = boundary_tf();
    RenderOptions o = options(96, false);
    o.step = 0.05;
    const RgbaFloatImage reference = r.render(table, o);
    double previous = 1e9;
    double at_default = 0;
    for (double step : {1.0, 0.5, 0.25}) {
      o.step = step;
      const double e = rmse(r.render(table, o), reference);
      std::cout << "[ sphere " << c.name << ", 64³, 96² ] step " << step
                << ": RMSE vs step 0.05 = " << e << "\n";
      EXPECT_LT(e, previous) << c.name << ": halving the step must shrink the error";
      previous = e;
      if (step == RenderOptions{}.step) at_default = e;
    }
    ::testing::Test::RecordProperty(std::string("rmse_default_step ") + c.name, std::to_string(at_default));
    EXPECT_LT(at_default, c.bound) << c.name;
  }
}

// The jitter's leading partial step is α-corrected like the last one, so a homogeneous
// medium is still exact: A = 1 − 0.5^(L/Δs₀) over the path length L = 8 of a face-on ray.
TEST(GridRenderer, JitterKeepsAHomogeneousMediumExact) {
  auto [r, table, o] = face_on_cube();
  o.termination = 2;
  ASSERT_TRUE(o.jitter);
  for (const double step : {1.0, 0.7, 0.3}) {
    o.step = step;
    const RgbaFloatImage img = r.render(table, o);
    for (int y = 12; y <= 20; ++y)
      for (int x = 12; x <= 20; ++x) ASSERT_NEAR(img.at(x, y)[3], 1 - std::pow(0.5, 8), 2e-6) << step << " " << x << "," << y;
  }
}

// A thin layer across the view (the one node plane y = 4 at 1, a tent of one cell each
// side, α = f² through the TF): without jitter every face-on ray samples it at the same
// places, so the pixels agree and share one error; with jitter each pixel starts its steps
// elsewhere, the pixels differ, and their mean approaches the fine-step value, as an
// average over uniformly offset midpoint sums does (stratified sampling, unbiased).
TEST(GridRenderer, JitterOffsetsEachPixelsSamples) {
  const GridGeometry g = cube_grid(9);
  SampleChannels ch;
  ch.value.assign(g.node_count(), 0.0f);
  for (std::size_t k = 0; k < 9; ++k)
    for (std::size_t i = 0; i < 9; ++i) ch.value.own()[i + 9 * (4 + 9 * k)] = 1.0f;  // y = 4 (view along +y)
  const GridRenderer r(g, ch);
  const tf::Table table = table_1d(1024, [](double v) { return tf::Rgba{1, 1, 1, static_cast<float>(v * v)}; });
  RenderOptions o = options(33);
  o.camera.azimuth = 0, o.camera.elevation = 0, o.lighting.enabled = false, o.termination = 2;
  o.jitter = false;
  o.step = 0.02;
  const double reference = r.render(table, o).at(16, 16)[3];
  o.step = 1;
  const RgbaFloatImage locked = r.render(table, o);
  o.jitter = true;
  const RgbaFloatImage jittered = r.render(table, o);
  std::set<float> distinct;
  double mean = 0;
  for (int y = 12; y <= 20; ++y)
    for (int x = 12; x <= 20; ++x) {
      EXPECT_FLOAT_EQ(locked.at(x, y)[3], locked.at(16, 16)[3]) << x << "," << y;
      distinct.insert(jittered.at(x, y)[3]);
      mean += jittered.at(x, y)[3] / 81.0;
    }
  const double e_locked = std::abs(locked.at(16, 16)[3] - reference), e_mean = std::abs(mean - reference);
  std::cout << "[ layer, step 1 ] fine " << reference << ", locked " << locked.at(16, 16)[3] << ", jittered mean "
            << mean << " over " << distinct.size() << " distinct pixels\n";
  EXPECT_GE(distinct.size(), 20u);
  EXPECT_LT(e_mean, 0.5 * e_locked);
}

// Jitter on (the default): the per-pixel offsets depend on the pixel only.
TEST(GridRenderer, ImageDoesNotDependOnThreadsOrTiles) {
  const Scene s = sphere_scene(32);
  const GridRenderer r(s.grid, s.channels);
  const tf::Table table = boundary_tf();
  RenderOptions o = options(70, false);
  o.threads = 1, o.tile = 16;
  const RgbaFloatImage one = r.render(table, o);
  for (auto [threads, tile] : {std::pair{2, 16}, std::pair{2, 7}, std::pair{0, 64}, std::pair{3, 1}}) {
    o.threads = threads, o.tile = tile;
    const RgbaFloatImage other = r.render(table, o);
    EXPECT_EQ(one.pixels, other.pixels) << threads << " threads, tile " << tile;
  }
}

// The sphere is 0 inside and 1 outside (METHODS.md §9): a TF transparent below 0.3 skips
// the inside, one transparent above 0.7 the large outside.
TEST(GridRenderer, EmptySpaceSkippingDoesNotChangeTheImage) {
  const Scene s = sphere_scene(64);
  const GridRenderer r(s.grid, s.channels);
  const auto ramp = [](double v) {
    return tf::Rgba{float(v), 0.3f, 1 - float(v), float(0.05 + 0.2 * v)};
  };
  const tf::Table tables[] = {
      table_1d(64, [&](double v) { return v < 0.3 ? tf::Rgba{0, 0, 0, 0} : ramp(v); }),
      table_1d(64, [&](double v) { return v > 0.7 ? tf::Rgba{0, 0, 0, 0} : ramp(v); })};
  const char* names[] = {"transparent < 0.3", "transparent > 0.7"};
  for (int t = 0; t < 2; ++t)
    for (bool ortho : {true, false}) {
      const tf::Table& table = tables[t];
      const char* name = names[t];
      RenderOptions o = options(80, ortho);
      o.camera.azimuth = 17, o.camera.elevation = -33, o.camera.zoom = 1.3;
      o.empty_space_skipping = false;
      RenderStats off_stats, on_stats;
      const RgbaFloatImage off = r.render(table, o, &off_stats);
      o.empty_space_skipping = true;
      const RgbaFloatImage on = r.render(table, o, &on_stats);
      const double d = max_abs_diff(on, off);
      std::cout << "[ skipping, " << name << " ] ortho " << ortho << ": max |Δ| = " << d
                << ", samples " << off_stats.samples << " → " << on_stats.samples
                << ", macro-cells skipped " << on_stats.skipped << "\n";
      EXPECT_LE(d, 1e-6) << name;
      EXPECT_GT(on_stats.skipped, 0u) << name;
      EXPECT_EQ(off_stats.skipped, 0u);
      EXPECT_LT(on_stats.samples, off_stats.samples) << name;
      EXPECT_EQ(on_stats.rays, off_stats.rays);
      EXPECT_GT(on_stats.rays, 0u);
      float brightest = 0;
      for (const RgbaFloat& p : on.pixels) brightest = std::max({brightest, p[0], p[1], p[2], p[3]});
      EXPECT_GT(brightest, 0.1f);  // not empty
    }
}

// A value × |∇f| table that is opaque only at high |∇f| shows the boundary shell alone:
// the centre pixel matches a fine quadrature of the analytic field through the same table
// (two shell crossings), and a ray that misses the shell stays empty.
TEST(GridRenderer, GradmagTableShowsOnlyTheShell) {
  // A boundary about 6 cells wide (b = 0.3), so that the grid resolves |∇f| well enough
  // for a comparison with the analytic field.
  synth::BlurredSphere sphere;
  sphere.width = 0.3;
  const Scene s = sphere_scene(64, sphere);
  const GridRenderer r(s.grid, s.channels);
  const double gmax = sphere.gradient_magnitude_at_value(0.5);
  tf::Table table = tf::make_table({tf::SpaceAxis{tf::Quantity::value, 0, 1, 16},
                                    tf::SpaceAxis{tf::Quantity::gradmag, 0, 1.1 * gmax, 32}});
  const tf::Rgba colour{1.0f, 0.5f, 0.25f, 0.0f};
  for (int j = 0; j < 32; ++j)
    for (int i = 0; i < 16; ++i) {
      const double g = (j + 0.5) / 32 * 1.1 * gmax;
      tf::Rgba c = colour;
      c.a = g > 0.5 * gmax ? 0.2f : 0.0f;
      table.at(i, j) = c;
    }
  RenderOptions o = options(33);
  o.camera.azimuth = 0, o.camera.elevation = 0, o.termination = 2, o.lighting.enabled = false;
  o.step = 0.25;
  RenderStats st;
  const RgbaFloatImage img = r.render(table, o, &st);
  // Quadrature along the centre ray x = z = ½, y ∈ [0, 1].
  const double ref_step = 1.0 / 63, ds = 1e-5;
  double tau = 0;
  for (double y = ds / 2; y < 1; y += ds) {
    const Vec3 p{0.5, y, 0.5};
    const double a = table.lookup(sphere.value(p), sphere.gradient_magnitude(p)).a;
    tau += -std::log1p(-a) * ds / ref_step;
  }
  const double A = 1 - std::exp(-tau);
  const auto centre = img.at(16, 16);
  std::cout << "[ value × gradmag ] centre A = " << centre[3] << ", quadrature " << A << "\n";
  EXPECT_GT(A, 0.5);  // the table is not trivially transparent
  EXPECT_NEAR(centre[3], A, 0.02 * A);
  EXPECT_NEAR(centre[0], colour.r * centre[3], 1e-5);
  // Pixel 7 looks along x = ½ − 9·(√3/2)/16.5 ≈ 0.03: inside the box, far from the shell.
  EXPECT_EQ(img.at(7, 16)[3], 0.0f);
  EXPECT_GT(st.skipped, 0u);  // low |∇f| everywhere off the shell
  o.empty_space_skipping = false;
  EXPECT_LE(max_abs_diff(r.render(table, o), img), 1e-6);
}

TEST(GridRenderer, ProgressiveImageIsCloseToTheFullOne) {
  const Scene s = sphere_scene(64);
  const GridRenderer r(s.grid, s.channels);
  const tf::Table table = boundary_tf();
  RenderOptions o = options(128, false);
  const RgbaFloatImage full = r.render(table, o);
  o.subsample = 4;
  RenderStats st;
  const RgbaFloatImage coarse = r.render(table, o, &st);
  ASSERT_EQ(coarse.width, full.width);
  ASSERT_EQ(coarse.height, full.height);
  // Traced pixels are the full image's own.
  for (int y = 0; y < 128; y += 4)
    for (int x = 0; x < 128; x += 4) ASSERT_EQ(coarse.at(x, y), full.at(x, y));
  const double e = rmse(coarse, full);
  std::cout << "[ progressive ] subsample 4 RMSE vs full = " << e << ", rays " << st.rays << "\n";
  EXPECT_LT(e, 0.03);
  EXPECT_LT(st.rays, 33u * 33u + 1);
}

TEST(GridRenderer, LightingWithoutGradientIsUnshaded) {
  Scene s = sphere_scene(24);
  const tf::Table table = boundary_tf();
  RenderOptions o = options(40, false);
  const GridRenderer lit(s.grid, s.channels);
  const RgbaFloatImage shaded = lit.render(table, o);
  o.lighting.enabled = false;
  const RgbaFloatImage flat = lit.render(table, o);
  EXPECT_GT(max_abs_diff(shaded, flat), 0.01);  // shading does something
  s.channels.gx.clear(), s.channels.gy.clear(), s.channels.gz.clear();
  const GridRenderer unlit(s.grid, s.channels);
  o.lighting.enabled = true;
  EXPECT_EQ(unlit.render(table, o).pixels, flat.pixels);
}

TEST(GridRenderer, RejectsMissingChannelsAndBadGrids) {
  Scene s = sphere_scene(8);
  s.channels.gradmag.clear();
  const GridRenderer r(s.grid, s.channels);
  const tf::Table t2 = tf::make_table({tf::SpaceAxis{tf::Quantity::value, 0, 1, 4},
                                       tf::SpaceAxis{tf::Quantity::gradmag, 0, 1, 4}});
  try {
    r.render(t2, options(8));
    ADD_FAILURE() << "no error";
  } catch (const volsig::Error& e) {
    EXPECT_EQ(e.field(), "render/table");
    EXPECT_NE(std::string(e.what()).find("no gradmag"), std::string::npos) << e.what();
  }
  RenderOptions o = options(8);
  o.step = -1;
  EXPECT_THROW(r.render(boundary_tf(), o), volsig::Error);
  SampleChannels short_value = s.channels;
  short_value.value.own().pop_back();
  EXPECT_THROW(GridRenderer(s.grid, short_value), volsig::Error);
  GridGeometry flat = s.grid;
  flat.dims[2] = 1;
  SampleChannels flat_ch;
  flat_ch.value.assign(flat.node_count(), 0.0f);
  EXPECT_THROW(GridRenderer(flat, flat_ch), volsig::Error);
}

// Timing for the report (not a check): a 256² image of a 256³ grid, 1D TF, shading on.
}  // namespace
}  // namespace volsig::render
