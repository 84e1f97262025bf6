// SPDX-License-Identifier: MIT
// Histogram ↔ space linking (METHODS.md §11): region text, membership (closed ranges, the
// even–odd rule on a concave polygon against its closed form), the selection of the
// blurred sphere's nodes against a numpy count, positions, and the blend over an image.
#include <cmath>
#include <iostream>

#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/highlight.hpp"
#include "volsig/synth.hpp"

namespace volsig::test {
namespace {

using render::parse_region;
using render::Region;

TEST(HighlightRegion, ParsesTheValidForms) {
  Region r = parse_region("value=0.4:0.6,gradmag=10:inf");
  EXPECT_EQ(r.value_min, 0.4);
  EXPECT_EQ(r.value_max, 0.6);
  EXPECT_EQ(r.gradmag_min, 10);
  EXPECT_EQ(r.gradmag_max, INFINITY);
  EXPECT_TRUE(r.polygon.empty());

  r = parse_region(" gradmag = :5 ");  // value left out, an empty end is open
  EXPECT_EQ(r.value_min, -INFINITY);
  EXPECT_EQ(r.value_max, INFINITY);
  EXPECT_EQ(r.gradmag_min, -INFINITY);
  EXPECT_EQ(r.gradmag_max, 5);

  r = parse_region("value=-inf:-2.5e-1");
  EXPECT_EQ(r.value_min, -INFINITY);
  EXPECT_EQ(r.value_max, -0.25);
  EXPECT_EQ(r.gradmag_max, INFINITY);

  r = parse_region("gradmag=+1:+inf,value=3:");
  EXPECT_EQ(r.gradmag_min, 1);
  EXPECT_EQ(r.value_min, 3);
  EXPECT_EQ(r.value_max, INFINITY);

  r = parse_region("polygon=0:0;1.5:0;1:2");
  ASSERT_EQ(r.polygon.size(), 3u);
  EXPECT_EQ(r.polygon[1][0], 1.5);
  EXPECT_EQ(r.polygon[2][1], 2);
}

TEST(HighlightRegion, BadTextNamesTheOption) {
  for (const char* bad : {"", "value", "value=", "value=1", "value=1:0", "value=a:b", "value=1:2:3",
                          "value=nan:1", "colour=1:2", "value=1:2,value=2:3", "value=1:2,",
                          "polygon=0:0;1:1", "polygon=0:0;1:inf;2:2", "polygon=0:0;1:1;2", "polygon=",
                          "polygon=0:0;1:0;x:1"}) {
    try {
      parse_region(bad, "--my-option");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), "--my-option") << bad;
      EXPECT_FALSE(e.detail().empty()) << bad;
      std::cout << "'" << bad << "' → " << e.what() << "\n";
    }
  }
}

TEST(HighlightRegion, RangesAreClosed) {
  const Region r = parse_region("value=0.4:0.6,gradmag=10:inf");
  EXPECT_TRUE(r.contains(0.4, 10));
  EXPECT_TRUE(r.contains(0.6, 1e30));
  EXPECT_TRUE(r.contains(0.5, INFINITY));
  EXPECT_FALSE(r.contains(std::nextafter(0.4, 0.0), 10));
  EXPECT_FALSE(r.contains(std::nextafter(0.6, 1.0), 10));
  EXPECT_FALSE(r.contains(0.5, std::nextafter(10.0, 0.0)));
  EXPECT_FALSE(r.contains(NAN, 20));
  EXPECT_FALSE(r.contains(0.5, NAN));
}

// A "U": the square [0,3]² without the notch (1,2) × (1,3]. Its closed form decides every
// point of a lattice that lands on edges, on vertices and on horizontal rays through
// vertices (y = 1, y = 3), where a crossing count is easiest to get wrong.
TEST(HighlightRegion, ConcavePolygonEvenOdd) {
  const Region r = parse_region("polygon=0:0;3:0;3:3;2:3;2:1;1:1;1:3;0:3");
  const auto inside = [](double x, double y) {
    return x >= 0 && x <= 3 && y >= 0 && y <= 3 && !(x > 1 && x < 2 && y > 1);
  };
  int checked = 0, in = 0;
  for (int a = -4; a <= 28; ++a)
    for (int b = -4; b <= 28; ++b) {
      const double x = a * 0.125, y = b * 0.125;
      EXPECT_EQ(r.contains(x, y), inside(x, y)) << "(" << x << ", " << y << ")";
      ++checked;
      in += inside(x, y);
    }
  std::cout << "U polygon: " << checked << " lattice points, " << in << " inside\n";
  // The same shape reversed (clockwise) and scaled far from 1 answers the same.
  const Region big = parse_region("polygon=0:3e6;1e6:3e6;1e6:1e6;2e6:1e6;2e6:3e6;3e6:3e6;3e6:0;0:0");
  EXPECT_TRUE(big.contains(0.5e6, 2e6));
  EXPECT_FALSE(big.contains(1.5e6, 2e6));
  EXPECT_TRUE(big.contains(1.5e6, 1e6));  // on the notch's bottom edge
  EXPECT_FALSE(big.contains(-1, 1e6));
}

// numpy counts the same float32 arrays, compared in double as select_samples does.
constexpr const char* kNumpyCount = R"(
import sys
import numpy as np
v = np.fromfile(sys.argv[1], dtype=np.float32).astype(np.float64)
g = np.fromfile(sys.argv[2], dtype=np.float32).astype(np.float64)
lo, hi, glo, ghi = (float(a) for a in sys.argv[3:7])
print(int(np.count_nonzero((v >= lo) & (v <= hi) & (g >= glo) & (g <= ghi))))
)";

void dump(const fs::path& p, std::span<const float> v) {
  const auto* b = reinterpret_cast<const unsigned char*>(v.data());
  write_bytes(p, std::vector<unsigned char>(b, b + v.size() * sizeof(float)));
}

TEST(HighlightSelect, SphereSelectionMatchesNumpyAndTheRegionEverywhere) {
  const Dataset d = synth::sphere_grid({}, 40);
  const auto ch = render::make_channels(d, 0, {.gradient = true});
  const Region r = parse_region("value=0.3:0.7,gradmag=4:inf");
  const auto sel = render::select_samples(ch, r);
  // Invariant over all samples: selected exactly where both ranges hold (checked here by
  // the comparisons themselves, not by Region::contains), in increasing order.
  std::size_t next = 0, mismatches = 0;
  for (std::size_t i = 0; i < ch.value.size(); ++i) {
    const bool picked = next < sel.size() && sel[next] == i;
    if (picked) ++next;
    const bool want = ch.value[i] >= 0.3 && ch.value[i] <= 0.7 && ch.gradmag[i] >= 4;
    mismatches += picked != want;
  }
  EXPECT_EQ(next, sel.size()) << "indices are not increasing or out of range";
  EXPECT_EQ(mismatches, 0u);
  ASSERT_GT(sel.size(), 100u) << "the region should hold the sphere's boundary shell";
  EXPECT_LT(sel.size(), ch.value.size() / 2);

  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir tmp;
  dump(tmp / "v.f32", ch.value);
  dump(tmp / "g.f32", ch.gradmag);
  const auto py = run_python(kNumpyCount, {(tmp / "v.f32").string(), (tmp / "g.f32").string(), "0.3",
                                           "0.7", "4", "inf"});
  ASSERT_EQ(py.exit_code, 0) << py.err;
  std::cout << "sphere 40^3: " << sel.size() << " nodes selected, numpy counts " << py.out;
  EXPECT_EQ(std::stoul(py.out), sel.size());
}

TEST(HighlightSelect, GradmagNeededOnlyWhenTheRegionLimitsIt) {
  render::SampleChannels ch;
  ch.value = {0.1f, 0.5f, 0.9f, 0.5f};
  const auto sel = render::select_samples(ch, parse_region("value=0.4:0.6"));
  EXPECT_EQ(sel, (std::vector<std::size_t>{1, 3}));
  EXPECT_THROW(render::select_samples(ch, parse_region("value=0.4:0.6,gradmag=1:2")), Error);
  EXPECT_THROW(render::select_samples(ch, parse_region("polygon=0:0;1:0;1:1")), Error);
}

TEST(HighlightSelect, PositionsOfGridNodesAndMeshVertices) {
  Dataset d;
  GridGeometry g;
  g.dims = {3, 4, 5};
  g.origin = {1, 2, 3};
  g.spacing = {0.5, 0.25, 2};
  d.geometry = g;
  d.steps.resize(1);
  d.steps[0].values = std::vector<float>(g.node_count(), 0.0f);
  const auto p = render::sample_positions(d, {0, g.index(2, 3, 4), g.index(1, 2, 3)});
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0], (Vec3{1, 2, 3}));
  EXPECT_EQ(p[1], (Vec3{2, 2.75, 11}));
  EXPECT_EQ(p[2], (Vec3{1.5, 2.5, 9}));
  EXPECT_THROW(render::sample_positions(d, {g.node_count()}), Error);

  Dataset m;
  m.geometry = TetMesh{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 7}}, {{0, 1, 2, 3}}};
  m.steps.resize(1);
  m.steps[0].values = std::vector<float>(4, 0.0f);
  EXPECT_EQ(render::sample_positions(m, {3, 1}), (std::vector<Vec3>{{0, 0, 7}, {1, 0, 0}}));
}

// Azimuth 0, elevation 0 looks along +y with +z up, so image right is +x and up is +z. An
// odd image puts the look-at point at the centre of pixel (32, 32).
TEST(HighlightDraw, BlendsTheDiscAtTheProjectedPixel) {
  render::Camera cam;
  cam.azimuth = 0;
  cam.elevation = 0;
  cam.orthographic = true;
  cam.width = cam.height = 65;
  const Vec3 p{0.4, 0.5, 0.6};
  cam.look_at = p;
  const render::View view(cam, {0, 1, 0, 1, 0, 1});
  const auto q = view.project(p);
  ASSERT_TRUE(q);
  EXPECT_NEAR((*q)[0], 32.5, 1e-9);
  EXPECT_NEAR((*q)[1], 32.5, 1e-9);
  // 10 pixels to the right along world +x, 8 up along +z (rows go down).
  const double px = view.half_height() / 32.5;
  const Vec3 right{p[0] + 10 * px, p[1], p[2]}, up{p[0], p[1], p[2] + 8 * px};
  const Vec3 outside{p[0] + 40 * px, p[1], p[2]};

  const std::array<float, 4> c{0.2f, 0.4f, 0.1f, 0.5f};
  RgbaFloatImage img(65, 65, c);
  const render::HighlightStyle style{.colour = {1.0f, 0.25f, 0.1f}, .opacity = 0.8f, .radius = 2};
  EXPECT_EQ(render::draw_highlight(img, view, {p, right, up, outside}, style), 3u);
  const float o = style.opacity;
  const auto blended = [&](int x, int y) {
    const auto v = img.at(x, y);
    for (int k = 0; k < 3; ++k)
      if (v[static_cast<std::size_t>(k)] != (1 - o) * c[static_cast<std::size_t>(k)] + o * style.colour[static_cast<std::size_t>(k)]) return false;
    return v[3] == c[3] + (1 - c[3]) * o;
  };
  const auto untouched = [&](int x, int y) { return img.at(x, y) == c; };
  for (int dy = -3; dy <= 3; ++dy)
    for (int dx = -3; dx <= 3; ++dx) {
      const bool in_disc = dx * dx + dy * dy <= 4;
      EXPECT_EQ(blended(32 + dx, 32 + dy), in_disc) << dx << "," << dy;
      EXPECT_EQ(untouched(32 + dx, 32 + dy), !in_disc) << dx << "," << dy;
    }
  EXPECT_TRUE(blended(42, 32));
  EXPECT_TRUE(blended(44, 32));
  EXPECT_TRUE(untouched(45, 32));
  EXPECT_TRUE(blended(32, 24));
  EXPECT_TRUE(blended(32, 22));
  EXPECT_TRUE(untouched(32, 21));
  EXPECT_TRUE(untouched(64, 32));
}

TEST(HighlightDraw, PointsBehindTheEyeAreSkipped) {
  render::Camera cam;
  cam.width = cam.height = 33;
  const render::View view(cam, {0, 1, 0, 1, 0, 1});
  const Vec3& e = view.eye();
  const Vec3& f = view.forward();
  const Vec3 behind{e[0] - f[0], e[1] - f[1], e[2] - f[2]};
  const Vec3 ahead{e[0] + 2 * f[0], e[1] + 2 * f[1], e[2] + 2 * f[2]};
  const std::array<float, 4> c{0, 0, 0, 0};
  RgbaFloatImage img(33, 33, c);
  EXPECT_EQ(render::draw_highlight(img, view, {behind, ahead, behind}, {.opacity = 1.0f, .radius = 0}), 1u);
  int changed = 0;
  for (int y = 0; y < 33; ++y)
    for (int x = 0; x < 33; ++x)
      if (!(img.at(x, y) == c)) {
        ++changed;
        EXPECT_EQ(x, 16);
        EXPECT_EQ(y, 16);
        EXPECT_EQ(img.at(x, y)[0], 1.0f);  // opacity 1: exactly the colour
        EXPECT_EQ(img.at(x, y)[3], 1.0f);
      }
  EXPECT_EQ(changed, 1);
}

}  // namespace
}  // namespace volsig::test
