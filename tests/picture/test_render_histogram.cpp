// SPDX-License-Identifier: MIT
// Histogram pictures: size, orientation (y up), bins brighter with more counts, empty bins
// black, text where text goes, 1D bars, 3D projection.
#include <cmath>
#include <numeric>

#include "picture/picture_test_util.hpp"
#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/picture.hpp"

namespace volsig::picture {
namespace {

using testing_util::luminance;
using testing_util::same;

hist::Histogram make2d(int nx, int ny) {
  hist::Histogram h;
  h.axes = {hist::Axis{.quantity = Quantity::value, .bins = nx, .min = 0, .max = 1},
            hist::Axis{.quantity = Quantity::gradmag, .bins = ny, .min = -2, .max = 5}};
  h.counts.resize(static_cast<std::size_t>(nx * ny));
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) h.counts[static_cast<std::size_t>(x + nx * y)] = (x * 7 + y * 3) % 50 * (x % 5);
  h.samples = h.total();
  return h;
}

// The plot's top-left pixel: just inside the first frame-grey pixel in reading order (the
// title and labels are black, and the colour bar's frame lies right of the plot's).
std::pair<int, int> plot_origin(const Rgb8Image& img) {
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (same(img.get(x, y), Rgb8{128, 128, 128})) return {x + 1, y + 1};
  return {-1, -1};
}

TEST(RenderHistogram, TwoDBinsFollowLogCounts) {
  const int nx = 40, ny = 24, s = 4;
  // Each plot side is at least 128 px: x keeps the asked scale (40·4 = 160), y is
  // stretched to ⌈128/24⌉ = 6 px per bin.
  const int sx = s, sy = 6;
  const hist::Histogram h = make2d(nx, ny);
  const Rgb8Image img = render_histogram(h, {.title = "value x gradmag", .scale = s});
  const auto [ox, oy] = plot_origin(img);
  ASSERT_GE(ox, 1);
  EXPECT_GT(img.width, ox + nx * sx);  // margins around the plot and the colour bar
  EXPECT_GT(img.height, oy + ny * sy);
  EXPECT_TRUE(same(img.get(ox + nx * sx, oy), Rgb8{128, 128, 128}));  // right frame
  EXPECT_TRUE(same(img.get(ox, oy + ny * sy), Rgb8{128, 128, 128}));  // bottom frame
  std::vector<std::pair<std::uint64_t, double>> seen;
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      // Bin (x, y) covers sx × sy pixels, y counted upwards from the bottom row.
      const Rgb8 c = img.get(ox + x * sx + sx / 2, oy + (ny - 1 - y) * sy + sy / 2);
      EXPECT_TRUE(same(c, img.get(ox + x * sx, oy + (ny - 1 - y) * sy + sy - 1)));
      const std::uint64_t n = h.at(x, y);
      if (n == 0) {
        EXPECT_TRUE(same(c, Rgb8{0, 0, 0})) << x << "," << y;
      } else {
        EXPECT_TRUE(same(c, viridis(std::log1p(double(n)) / std::log1p(double(h.max_count())))));
        seen.emplace_back(n, luminance(c));
      }
    }
  std::sort(seen.begin(), seen.end());
  for (std::size_t i = 1; i < seen.size(); ++i)
    if (seen[i].first > seen[i - 1].first + 2) {
      EXPECT_GT(seen[i].second, seen[i - 1].second - 5e-4);
    }
  EXPECT_GT(seen.back().second, seen.front().second + 0.3);  // more counts: clearly brighter
}

// A curve in the axes' units lands on the pixels of the bins it passes through, in its
// colour, one pixel wide; bins off the curve keep their colours; the label is drawn.
TEST(RenderHistogram, CurvesAreDrawnInAxisUnits) {
  const int nx = 40, ny = 32, s = 4;  // 160 × 128 px: 4 px per bin each way
  const hist::Histogram h = make2d(nx, ny);
  const Rgb8Image plain = render_histogram(h, {.scale = s});
  HistogramPictureOptions o{.scale = s};
  const Rgb8 red{255, 0, 0};
  // The horizontal line g = 1.5 (y axis [−2, 5]: (1.5 + 2)/7 of the height) from value
  // 0.25 to 0.75, and a label.
  o.curves.push_back({{{0.25, 1.5}, {0.75, 1.5}}, red, "7"});
  const Rgb8Image img = render_histogram(h, o);
  ASSERT_EQ(img.width, plain.width);
  const auto [ox, oy] = plot_origin(plain);
  const int row = oy + static_cast<int>(std::floor(ny * s * (1 - 3.5 / 7)));
  int on = 0, changed_elsewhere = 0;
  for (int x = 0; x < nx * s; ++x) {
    const bool inside = x >= nx * s / 4 + 1 && x < 3 * nx * s / 4 - 1;
    if (inside) on += same(img.get(ox + x, row), red);
    // Rows two pixels below the line are the plain picture's (the label sits above it).
    changed_elsewhere += !same(img.get(ox + x, row + 2), plain.get(ox + x, row + 2));
  }
  EXPECT_EQ(on, nx * s / 2 - 2);
  EXPECT_EQ(changed_elsewhere, 0);
  int label_ink = 0;  // the label's box: white with black text, somewhere above the line
  for (int y = oy; y < row; ++y)
    for (int x = ox; x < ox + nx * s; ++x) label_ink += same(img.get(x, y), Rgb8{255, 255, 255});
  EXPECT_GT(label_ink, 10);
}

TEST(RenderHistogram, TextIsDrawnWhereItGoes) {
  Rgb8Image img(80, 20, Rgb8{255, 255, 255});
  draw_text(img, 3, 4, "Hi 0.5", Rgb8{0, 0, 0}, 2);
  int inked = 0, outside = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      if (same(img.get(x, y), Rgb8{255, 255, 255})) continue;
      const bool in_box = x >= 3 && x < 3 + text_width("Hi 0.5", 2) && y >= 4 && y < 4 + text_height(2);
      (in_box ? inked : outside) += 1;
    }
  EXPECT_GT(inked, 40);
  EXPECT_EQ(outside, 0);
  EXPECT_EQ(text_width("Hi 0.5", 2), (6 * 6 - 1) * 2);
  EXPECT_EQ(text_width(""), 0);
  draw_text(img, 75, 15, "clipped", Rgb8{0, 0, 0});  // off the edge: clipped, no throw
  // Different letters, different pixels; every printable glyph has ink except the space.
  Rgb8Image a(8, 8, Rgb8{255, 255, 255}), b = a;
  draw_text(a, 1, 0, "A", Rgb8{0, 0, 0});
  draw_text(b, 1, 0, "B", Rgb8{0, 0, 0});
  EXPECT_NE(a.pixels, b.pixels);
  for (char c = '!'; c <= '~'; ++c) {
    Rgb8Image g(8, 8, Rgb8{255, 255, 255});
    draw_text(g, 1, 0, std::string(1, c), Rgb8{0, 0, 0});
    EXPECT_NE(g.pixels, Rgb8Image(8, 8, Rgb8{255, 255, 255}).pixels) << c;
  }
  // The title of a histogram picture shows up in its top rows.
  const hist::Histogram h = make2d(30, 20);
  const Rgb8Image with = render_histogram(h, {.title = "TITLE"}), without = render_histogram(h);
  EXPECT_NE(with.pixels, without.pixels);
}

TEST(RenderHistogram, OneDBarsGrowWithCounts) {
  hist::Histogram h;
  h.axes = {hist::Axis{.quantity = Quantity::value, .bins = 8, .min = 0, .max = 1}};
  h.counts = {0, 1, 10, 100, 1000, 100, 10, 1};
  for (const bool log_counts : {true, false}) {
    const Rgb8Image img = render_histogram(h, {.log_counts = log_counts});
    const auto [ox, oy] = plot_origin(img);
    ASSERT_GE(ox, 1);
    const int bw = 256 / 8;  // narrow histograms are widened to 256 pixels
    // Height of bar b: the run of non-white pixels up from the plot's bottom row, a quarter
    // into the bar (where the curve, passing through bar centres, is inside the bar or
    // separated from it by white).
    const auto bar = [&](int b) {
      int n = 0;
      for (int y = oy + 199; y >= oy && !same(img.get(ox + b * bw + bw / 4, y), Rgb8{255, 255, 255}); --y)
        ++n;
      return n;
    };
    EXPECT_EQ(bar(0), 0);
    EXPECT_GT(bar(2), bar(1));
    EXPECT_GT(bar(3), bar(2));
    EXPECT_GT(bar(4), bar(3));
    EXPECT_EQ(bar(3), bar(5));
    EXPECT_EQ(bar(4), 200);  // the max fills the plot height
    EXPECT_NEAR(bar(3), log_counts ? 200 * std::log1p(100.0) / std::log1p(1000.0) : 20.0, 1);
  }
}

TEST(RenderHistogram, ThreeDShowsProjectionAndSaysSo) {
  hist::Histogram h;
  h.axes = {hist::Axis{.quantity = Quantity::value, .bins = 6},
            hist::Axis{.quantity = Quantity::gradmag, .bins = 5},
            hist::Axis{.quantity = Quantity::d2, .bins = 3}};
  h.counts.resize(90);
  std::iota(h.counts.begin(), h.counts.end(), 0);
  hist::Histogram p;
  p.axes = {h.axes[0], h.axes[1]};
  p.counts.assign(30, 0);
  for (std::size_t i = 0; i < 90; ++i) p.counts[i % 30] += h.counts[i];
  const Rgb8Image a = render_histogram(h, {.title = "vol"});
  const Rgb8Image b = render_histogram(p, {.title = "vol (sum over d2)"});
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.pixels, b.pixels);
  // 6 × 5 bins are enlarged: 22 pixels a bin makes the longer side 132 ≥ 128 pixels.
  const auto [ox, oy] = plot_origin(a);
  EXPECT_TRUE(same(a.get(ox + 6 * 22, oy), Rgb8{128, 128, 128}));
  EXPECT_FALSE(same(a.get(ox + 6 * 22 - 1, oy), Rgb8{128, 128, 128}));
}

TEST(RenderHistogram, BoundsAndBadInput) {
  Rgb8Image img(4, 3, Rgb8{1, 2, 3});
  EXPECT_TRUE(same(img.get(3, 2), Rgb8{1, 2, 3}));
  EXPECT_THROW(img.set(4, 0, Rgb8{}), Error);
  EXPECT_THROW(img.get(0, -1), Error);
  EXPECT_THROW(Rgb8Image(0, 3, Rgb8{}), Error);
  hist::Histogram bad;
  bad.axes = {hist::Axis{.quantity = Quantity::value, .bins = 4}};
  bad.counts = {1, 2};
  EXPECT_THROW(render_histogram(bad), Error);
}

}  // namespace
}  // namespace volsig::picture
