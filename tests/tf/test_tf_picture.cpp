// SPDX-License-Identifier: MIT
// TF pictures (tf/picture.hpp): pixels checked where the documented layout puts them.
// Colour bars and timeline rows against colour × opacity composited over the documented
// checkerboard by hand (from the curve's own formula or from tables baked in the test),
// widget outlines on the pixels where a rectangle's u = 1 edge falls (computed from the
// pixel centres), the α = 0.5 contour of a sampled TF, the histogram under the TF at the
// right bins, and histograms over another space rejected.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "volsig/error.hpp"
#include "volsig/picture.hpp"
#include "volsig/tf/picture.hpp"

namespace volsig::tf {
namespace {

// The documented composite: round(255·(α·c + (1 − α)·grey)), grey by the checkerboard.
Rgb8 composite(const Rgba& c, int col, int row) {
  const double grey = (col / 8 + row / 8) % 2 == 0 ? 0.8 : 0.6;
  const auto ch = [&](double v) {
    return static_cast<std::uint8_t>(std::lround(255.0 * (c.a * v + (1 - c.a) * grey)));
  };
  return {ch(c.r), ch(c.g), ch(c.b)};
}

void expect_rgb(Rgb8 got, Rgb8 want, int tol, const std::string& where) {
  EXPECT_NEAR(got.r, want.r, tol) << where;
  EXPECT_NEAR(got.g, want.g, tol) << where;
  EXPECT_NEAR(got.b, want.b, tol) << where;
}

bool same(Rgb8 a, Rgb8 b) { return a.r == b.r && a.g == b.g && a.b == b.b; }

Space value_space(double lo, double hi, int bins) {
  return {.id = "value", .axes = {{.quantity = Quantity::value, .min = lo, .max = hi, .bins = bins}}};
}
Space vg_space() {
  return {.id = "vg",
          .axes = {{.quantity = Quantity::value, .min = 0, .max = 1, .bins = 64},
                   {.quantity = Quantity::gradmag, .min = 0, .max = 1, .bins = 64}}};
}

// red → blue over [0, 2], opacity 0 → 1.
Document ramp_document() {
  Document doc;
  doc.spaces = {value_space(0, 2, 64)};
  Curve1D c;
  c.colour = {{.x = 0, .r = 1, .g = 0, .b = 0}, {.x = 2, .r = 0, .g = 0, .b = 1}};
  c.opacity = {{.x = 0, .a = 0}, {.x = 2, .a = 1}};
  doc.tfs.push_back({.id = "ramp", .space = "value", .name = "", .body = c});
  doc.output = "ramp";
  return doc;
}

TEST(PlotTf, OneDimensionalColourBarAndCurve) {
  const Document doc = ramp_document();
  hist::Histogram h;
  h.axes = {{.quantity = Quantity::value, .bins = 64, .min = 0, .max = 2}};
  h.counts.assign(64, 0);
  h.counts[60] = 50;  // one full bar, at x ∈ [1.875, 1.90625)
  h.samples = 50;
  PlotOptions o;
  o.width = 200;
  const PlotGeometry g = plot_tf_geometry(doc, "ramp", &h, o);
  const Rgb8Image img = plot_tf(doc, "ramp", &h, o);
  EXPECT_EQ(g.width, 200);
  EXPECT_GT(g.bar_height, 0);
  EXPECT_GE(g.bar_y, g.y + g.height);
  EXPECT_GE(img.width, g.x + g.width);
  EXPECT_GE(img.height, g.bar_y + g.bar_height);
  EXPECT_DOUBLE_EQ(g.x_min, 0);
  EXPECT_DOUBLE_EQ(g.x_max, 2);
  for (int c : {0, 37, 100, 150, 199}) {
    const double x = (c + 0.5) / 200 * 2;
    const Rgba want{static_cast<float>(1 - x / 2), 0, static_cast<float>(x / 2), static_cast<float>(x / 2)};
    for (int r : {0, 7, 8, g.bar_height - 1})
      expect_rgb(img.get(g.x + c, g.bar_y + r), composite(want, c, r), 1,
                 "bar column " + std::to_string(c) + " row " + std::to_string(r));
    // The opacity curve: α = 1 on the plot's first row inside the frame, 0 on its last.
    const int row = g.y + 1 + static_cast<int>(std::lround((1 - x / 2) * (g.height - 2)));
    EXPECT_TRUE(same(img.get(g.x + c, row), {0, 0, 0})) << "curve at column " << c;
  }
  // Bars: the bin with counts is drawn grey to the bottom, empty bins leave it white.
  for (int c = 0; c < g.width; ++c) {
    const double x = (c + 0.5) / 200 * 2;
    const Rgb8 bottom = img.get(g.x + c, g.y + g.height - 1);
    if (h.axes[0].bin(x) == 60) {
      EXPECT_TRUE(same(bottom, {200, 200, 200})) << "column " << c;
    } else if (x > 0.2) {  // clear of the opacity curve, which runs along the bottom near 0
      EXPECT_TRUE(same(bottom, {255, 255, 255})) << "column " << c;
    }
  }
}

TEST(PlotTf, HistogramOverAnotherSpaceThrows) {
  Document doc;
  doc.spaces = {vg_space()};
  doc.tfs.push_back({.id = "w", .space = "vg", .name = "", .body = WidgetSet{}});
  hist::Histogram h;
  h.axes = {{.quantity = Quantity::value, .bins = 4, .min = 0, .max = 1},
            {.quantity = Quantity::d2, .bins = 4, .min = -1, .max = 1}};
  h.counts.assign(16, 1);
  try {
    plot_tf(doc, "w", &h);
    ADD_FAILURE() << "drew a value × gradmag TF over a value × d2 histogram";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("histogram is value × d2, TF is over value × gradmag"),
              std::string::npos)
        << e.what();
  }
  const Document ramp = ramp_document();
  EXPECT_THROW(plot_tf(ramp, "ramp", &h), Error);  // 1D TF, 2D histogram
}

TEST(PlotTf, WidgetOutlineOnTheRectangleEdges) {
  Document doc;
  doc.spaces = {vg_space()};
  Widget w;
  w.shape = WidgetShape::rectangle;
  w.centre = {0.5, 0.5, 0};
  w.half = {0.25, 0.125, 1};
  w.colour = {1, 1, 0, 0.8f};
  w.softness = 0;
  doc.tfs.push_back({.id = "w", .space = "vg", .name = "", .body = WidgetSet{{w}}});
  // One count, in bin (10, 10), outside the widget.
  hist::Histogram h;
  h.axes = {{.quantity = Quantity::value, .bins = 64, .min = 0, .max = 1},
            {.quantity = Quantity::gradmag, .bins = 64, .min = 0, .max = 1}};
  h.counts.assign(64 * 64, 0);
  h.counts[10 + 64 * 10] = 1;
  h.samples = 1;
  const PlotGeometry g = plot_tf_geometry(doc, "w", &h);
  const Rgb8Image img = plot_tf(doc, "w", &h);
  // render_histogram enlarges 64 bins to 2 pixels each (its plots are ≥ 128 pixels).
  ASSERT_EQ(g.width, 128);
  ASSERT_EQ(g.height, 128);
  // Pixel centres: x = (c + ½)/128 inside [0.25, 0.75] for c = 32 … 95; y = 1 − (r + ½)/128
  // inside [0.375, 0.625] for r = 48 … 79. The outline is the inside pixels on that border.
  const Rgb8 yellow{255, 255, 0}, black{0, 0, 0};
  for (int r : {48, 60, 79}) {
    EXPECT_TRUE(same(img.get(g.x + 32, g.y + r), yellow)) << "left edge, row " << r;
    EXPECT_TRUE(same(img.get(g.x + 95, g.y + r), yellow)) << "right edge, row " << r;
    EXPECT_TRUE(same(img.get(g.x + 31, g.y + r), black)) << "outside left, row " << r;
    EXPECT_TRUE(same(img.get(g.x + 96, g.y + r), black)) << "outside right, row " << r;
  }
  for (int c : {32, 50, 95}) {
    EXPECT_TRUE(same(img.get(g.x + c, g.y + 48), yellow)) << "top edge, column " << c;
    EXPECT_TRUE(same(img.get(g.x + c, g.y + 79), yellow)) << "bottom edge, column " << c;
    EXPECT_TRUE(same(img.get(g.x + c, g.y + 47), black)) << "above, column " << c;
    EXPECT_TRUE(same(img.get(g.x + c, g.y + 80), black)) << "below, column " << c;
  }
  // Inside: 0.8 of yellow over an empty (black) bin.
  expect_rgb(img.get(g.x + 60, g.y + 60), {204, 204, 0}, 1, "inside");
  // The histogram's one count, bin (10, 10): pixels 20–21 across, rows (63 − 10)·2 + 0–1.
  const Rgb8 full = picture::viridis(1.0);
  EXPECT_TRUE(same(img.get(g.x + 21, g.y + 107), full));
  EXPECT_TRUE(same(img.get(g.x + 20, g.y + 106), full));
  EXPECT_TRUE(same(img.get(g.x + 22, g.y + 107), black));
  EXPECT_TRUE(same(img.get(g.x + 21, g.y + 105), black));
  // Without a histogram: the same TF over black, same plot.
  const Rgb8Image alone = plot_tf(doc, "w", nullptr);
  const PlotGeometry ga = plot_tf_geometry(doc, "w", nullptr);
  EXPECT_TRUE(same(alone.get(ga.x + 32, ga.y + 60), yellow));
  EXPECT_TRUE(same(alone.get(ga.x + 21, ga.y + 107), black));
}

TEST(PlotTf, SampledTfGetsTheHalfOpacityContour) {
  Document doc;
  Space s = vg_space();
  s.axes[0].bins = 4;
  s.axes[1].bins = 4;
  doc.spaces = {s};
  SampledTF sampled;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) sampled.values.push_back({0, 0, 1, i >= 2 ? 1.0f : 0.0f});
  doc.tfs.push_back({.id = "s", .space = "vg", .name = "", .body = sampled});
  const PlotGeometry g = plot_tf_geometry(doc, "s", nullptr);
  const Rgb8Image img = plot_tf(doc, "s", nullptr);
  ASSERT_EQ(g.width, 128);
  // α is linear between the entry centres x = 0.375 (0) and 0.625 (1): α = 0.5 at x = 0.5,
  // between pixel columns 63 (x = 0.496) and 64 (x = 0.504).
  for (int r : {10, 64, 100}) {
    EXPECT_TRUE(same(img.get(g.x + 64, g.y + r), {255, 255, 255})) << "row " << r;
    EXPECT_FALSE(same(img.get(g.x + 63, g.y + r), {255, 255, 255})) << "row " << r;
    EXPECT_FALSE(same(img.get(g.x + 65, g.y + r), {255, 255, 255})) << "row " << r;
    // Column 100: x = 0.785, beyond the last centre: α = 1, pure blue over black.
    EXPECT_TRUE(same(img.get(g.x + 100, g.y + r), {0, 0, 255})) << "row " << r;
  }
}

TEST(PlotTimeline, RowsAtKeyTimesAreTheKeyTables) {
  Document doc;
  doc.spaces = {value_space(0, 1, 16)};
  Curve1D a, b;
  a.colour = {{.x = 0, .r = 1, .g = 0, .b = 0}};
  a.opacity = {{.x = 0, .a = 0.2f}};
  b.colour = {{.x = 0, .r = 0, .g = 1, .b = 0}, {.x = 1, .r = 0, .g = 0, .b = 1}};
  b.opacity = {{.x = 0, .a = 0}, {.x = 1, .a = 1}};
  doc.tfs.push_back({.id = "a", .space = "value", .name = "", .body = a});
  doc.tfs.push_back({.id = "b", .space = "value", .name = "", .body = b});
  Timeline tl;
  tl.space = "value";
  tl.keys = {{.time = 0, .ref = "a"}, {.time = 1, .ref = "b"}, {.time = 3, .ref = "a"}};
  tl.curves = {TransitionCurve{}, TransitionCurve{}};
  doc.timeline = tl;
  doc.output = kTimelineId;
  const int steps = 4, width = 64;  // steps at t = 0, 1, 2, 3
  const PlotGeometry g = plot_timeline_geometry(doc, steps, width);
  const Rgb8Image img = plot_timeline(doc, steps, width);
  ASSERT_EQ(g.width, width);
  ASSERT_GT(g.row_height, 0);
  ASSERT_EQ(g.height, steps * g.row_height);
  ASSERT_GE(img.height, g.y + g.height);
  const auto baked = [&](const std::string& node) {
    BakeRequest r;
    r.node = node;
    r.size = {width};
    return bake(doc, r);
  };
  const Table ta = baked("a"), tb = baked("b");
  for (int s = 0; s < steps; ++s)
    for (int dy : {0, g.row_height / 2, g.row_height - 1})
      for (int c : {0, 9, 31, 40, 63}) {
        Rgba want = s == 1 ? tb.rgba[c] : ta.rgba[c];
        if (s == 2) {  // halfway from b (t = 1) to a (t = 3), linear
          const Rgba &x = tb.rgba[c], &y = ta.rgba[c];
          want = {(x.r + y.r) / 2, (x.g + y.g) / 2, (x.b + y.b) / 2, (x.a + y.a) / 2};
        }
        const int r = s * g.row_height + dy;
        expect_rgb(img.get(g.x + c, g.y + r), composite(want, c, r), 1,
                   "step " + std::to_string(s) + " column " + std::to_string(c));
      }
  // Key ticks left of the strip at steps 0, 1 and 3; none at step 2.
  for (int s : {0, 1, 3})
    EXPECT_TRUE(same(img.get(g.x - 3, g.y + s * g.row_height + g.row_height / 2), {0, 0, 0})) << s;
  EXPECT_TRUE(same(img.get(g.x - 3, g.y + 2 * g.row_height + g.row_height / 2), {255, 255, 255}));
  EXPECT_THROW(plot_timeline(doc, 0, width), Error);
  Document none = doc;
  none.timeline.reset();
  EXPECT_THROW(plot_timeline(none), Error);
}

}  // namespace
}  // namespace volsig::tf
