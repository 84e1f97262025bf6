// SPDX-License-Identifier: MIT
// 2D/3D widgets (METHODS.md §7, geometry in tf/model.hpp) at points whose normalised radius u
// is known: centres, edges, inside and on the softness ramp; overlaps (max opacity,
// opacity-weighted colour); sampled TFs and widget sets baked at entry centres.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>

#include "model_fixtures.hpp"
#include "volsig/error.hpp"
#include "volsig/tf.hpp"

namespace volsig::tf {
namespace {

using namespace fixtures;

float alpha(const Widget& w, double x, double y, double z = 0, int dims = 2) {
  const double p[3] = {x, y, z};
  return w.at(p, dims).a;
}

Widget widget(WidgetShape s, std::array<double, 3> c, std::array<double, 3> h, Rgba col,
              double softness) {
  return Widget{.shape = s, .centre = c, .half = h, .colour = col, .softness = softness};
}

TEST(Widget, RectangleHardAndSoft) {
  const Widget w = widget(WidgetShape::rectangle, {0.5, 0.5, 0}, {0.2, 0.1, 1}, {1, 0, 0, 0.8f}, 0.5);
  EXPECT_FLOAT_EQ(alpha(w, 0.5, 0.5), 0.8f);
  EXPECT_FLOAT_EQ(alpha(w, 0.6, 0.55), 0.8f);   // u = max(.5, .5) = 1 − softness: still full
  EXPECT_NEAR(alpha(w, 0.65, 0.5), 0.4, 1e-6);  // u = .75: half way down the ramp
  EXPECT_NEAR(alpha(w, 0.5, 0.59), 0.8 * 0.2, 1e-6);  // u = .9 along y
  EXPECT_NEAR(alpha(w, 0.7, 0.5), 0.0, 1e-6);   // on the edge, u = 1 (up to rounding)
  EXPECT_FLOAT_EQ(alpha(w, 0.71, 0.5), 0.0f);
  const double p[2] = {0.65, 0.5};
  const Rgba c = w.at(p, 2);
  EXPECT_EQ(c.r, 1.0f);
  EXPECT_EQ(c.g, 0.0f);
  EXPECT_EQ(c.b, 0.0f);

  // Binary-exact numbers, so that u = 1 exactly on the edge.
  const Widget hard = widget(WidgetShape::rectangle, {0.5, 0.5, 0}, {0.25, 0.125, 1}, {1, 1, 1, 0.6f}, 0);
  EXPECT_FLOAT_EQ(alpha(hard, 0.75, 0.5), 0.6f);  // u = 1 is inside a hard edge
  EXPECT_FLOAT_EQ(alpha(hard, 0.25, 0.625), 0.6f);
  EXPECT_FLOAT_EQ(alpha(hard, 0.7499, 0.6249), 0.6f);
  EXPECT_FLOAT_EQ(alpha(hard, 0.7501, 0.5), 0.0f);
  EXPECT_FLOAT_EQ(alpha(hard, 0.5, 0.3749), 0.0f);
}

TEST(Widget, EllipseRadius) {
  const Widget w = widget(WidgetShape::ellipse, {0, 0, 0}, {2, 1, 1}, {0, 1, 0, 1}, 0.5);
  EXPECT_FLOAT_EQ(alpha(w, 1, 0), 1.0f);  // u = .5
  const double u = std::sqrt(0.5);        // (1, .5): (1/2)² + (.5/1)²
  EXPECT_NEAR(alpha(w, 1, 0.5), (1 - u) / 0.5, 1e-6);
  EXPECT_NEAR(alpha(w, 0, -0.8), 0.4, 1e-6);  // u = .8
  EXPECT_FLOAT_EQ(alpha(w, 1.5, 0.75), 0.0f);  // u = sqrt(.5625 + .5625) > 1
  // A rectangle would cover the corner (1.9, 0.9); the ellipse does not.
  EXPECT_FLOAT_EQ(alpha(w, 1.9, 0.9), 0.0f);
}

TEST(Widget, GaussianAndItsCut) {
  const Widget w = widget(WidgetShape::gaussian, {1, 1, 0}, {0.5, 2, 1}, {0, 0, 1, 0.9f}, 0.7);
  EXPECT_FLOAT_EQ(alpha(w, 1, 1), 0.9f);
  EXPECT_NEAR(alpha(w, 1.5, 1), 0.9 * std::exp(-0.5), 1e-6);   // u = 1: one σ along x
  EXPECT_NEAR(alpha(w, 1, 1 - 4), 0.9 * std::exp(-2.0), 1e-6);  // u = 2 along y
  EXPECT_NEAR(alpha(w, 1, 1 + 2 * 2.9), 0.9 * std::exp(-0.5 * 2.9 * 2.9), 1e-7);
  EXPECT_FLOAT_EQ(alpha(w, 1 + 0.5 * 3.01, 1), 0.0f);  // cut beyond u = 3
}

TEST(Widget, TriangleOpensFromTheApex) {
  // Apex at (0.4, 0), half-width 0.2 at y = 1; centre[1] is not used.
  const Widget hard = widget(WidgetShape::triangle, {0.4, 123, 0}, {0.2, 1, 1}, {1, 1, 0, 0.5f}, 0);
  EXPECT_FLOAT_EQ(alpha(hard, 0.49, 0.5), 0.5f);  // half-width 0.1 at y = 0.5
  EXPECT_FLOAT_EQ(alpha(hard, 0.31, 0.5), 0.5f);
  EXPECT_FLOAT_EQ(alpha(hard, 0.51, 0.5), 0.0f);
  EXPECT_FLOAT_EQ(alpha(hard, 0.4, 0), 0.5f);     // the apex itself
  EXPECT_FLOAT_EQ(alpha(hard, 0.401, 0), 0.0f);
  EXPECT_FLOAT_EQ(alpha(hard, 0.4, -0.01), 0.0f);  // below the apex
  EXPECT_FLOAT_EQ(alpha(hard, 0.4, 1.01), 0.0f);   // above the top
  EXPECT_FLOAT_EQ(alpha(hard, 0.59, 1.0), 0.5f);

  const Widget soft = widget(WidgetShape::triangle, {0.4, 0, 0}, {0.2, 1, 1}, {1, 1, 0, 0.5f}, 0.5);
  EXPECT_NEAR(alpha(soft, 0.55, 1.0), 0.25, 1e-6);   // u = .15/.2 = .75
  EXPECT_NEAR(alpha(soft, 0.4 + 0.08, 0.5), 0.2, 1e-6);  // u = .08/.1 = .8
  EXPECT_FLOAT_EQ(alpha(soft, 0.45, 0.5), 0.5f);     // u = .5
}

TEST(Widget, ThirdAxisIn3D) {
  const Widget box = widget(WidgetShape::rectangle, {0, 0, 5}, {1, 1, 2}, {1, 1, 1, 1}, 0.5);
  EXPECT_FLOAT_EQ(alpha(box, 0, 0, 5, 3), 1.0f);
  EXPECT_NEAR(alpha(box, 0.2, 0.1, 6.5, 3), 0.5, 1e-6);  // u = 1.5/2 along z
  EXPECT_FLOAT_EQ(alpha(box, 0, 0, 7.5, 3), 0.0f);
  EXPECT_FLOAT_EQ(alpha(box, 0, 0, 7.5, 2), 1.0f);  // a 2D space ignores the third axis

  const Widget ball = widget(WidgetShape::ellipse, {0, 0, 0}, {1, 2, 4}, {1, 1, 1, 1}, 0.5);
  const double u = std::sqrt(0.75);  // 0.5 of each radius
  EXPECT_NEAR(alpha(ball, 0.5, 1, 2, 3), (1 - u) / 0.5, 1e-6);

  const Widget tri = widget(WidgetShape::triangle, {0, 0, 1}, {1, 1, 0.5}, {1, 1, 1, 1}, 0);
  EXPECT_FLOAT_EQ(alpha(tri, 0, 0.5, 1.4, 3), 1.0f);
  EXPECT_FLOAT_EQ(alpha(tri, 0, 0.5, 1.6, 3), 0.0f);
}

TEST(WidgetSet, MaxOpacityAndWeightedColour) {
  WidgetSet s;
  s.widgets.push_back(widget(WidgetShape::rectangle, {0, 0, 0}, {1, 1, 1}, {1, 0, 0, 0.8f}, 0));
  s.widgets.push_back(widget(WidgetShape::rectangle, {1, 0, 0}, {1, 1, 1}, {0, 0, 1, 0.4f}, 0));
  const double both[2] = {0.5, 0}, blue[2] = {1.5, 0}, none[2] = {5, 5};
  expect_near(s.at(both, 2), {2.0f / 3, 0, 1.0f / 3, 0.8f}, 1e-6, "overlap");
  expect_near(s.at(blue, 2), {0, 0, 1, 0.4f}, 1e-6, "blue only");
  EXPECT_EQ(s.at(none, 2), Rgba{});
  EXPECT_EQ(WidgetSet{}.at(both, 2), Rgba{});
}

TEST(Widget, ShapeNames) {
  for (const auto s : {WidgetShape::triangle, WidgetShape::rectangle, WidgetShape::ellipse,
                       WidgetShape::gaussian})
    EXPECT_EQ(parse_widget_shape(widget_shape_name(s)), s);
  EXPECT_STREQ(widget_shape_name(WidgetShape::ellipse), "ellipse");
  EXPECT_FALSE(parse_widget_shape("circle"));
}

TEST(Bake, WidgetSetAtEntryCentres) {
  Document d;
  d.spaces.push_back(space("vg", {axis(Quantity::value, 0, 4, 4), axis(Quantity::gradmag, 0, 2, 2)}));
  WidgetSet ws;
  // Covers value centres 1.5, 2.5 at gradmag centre 0.5 only; soft: u = .25 → full.
  ws.widgets.push_back(widget(WidgetShape::rectangle, {2, 0.5, 0}, {2, 0.6, 1}, {0, 1, 0, 0.5f}, 0.5));
  d.tfs.push_back(tf("w", "vg", ws));
  const auto t = bake_node(d, "w");
  ASSERT_EQ(t.size(), 8u);
  // Row y = 0.5: u = max(|v − 2|/2, 0) → .75, .25, .25, .75 → α = .25, .5, .5, .25
  const float row0[4] = {0.25f, 0.5f, 0.5f, 0.25f};
  for (int i = 0; i < 4; ++i) {
    expect_near(t[i], {0, 1, 0, row0[i]}, 1e-6, "row 0");
    EXPECT_EQ(t[4 + i], Rgba{}) << "row 1 entry " << i;  // |1.5 − .5|/.6 > 1
  }
}

TEST(Bake, SampledTFIsMultilinearBetweenBinCentres) {
  Document d;
  d.spaces.push_back(space("vg", {axis(Quantity::value, 0, 2, 2), axis(Quantity::gradmag, 0, 2, 2)}));
  // Samples at bin centres (.5|1.5, .5|1.5): α = .1 + .2 i + .4 j.
  SampledTF s;
  s.values = {{0, 0, 0, 0.1f}, {1, 0, 0, 0.3f}, {0, 1, 0, 0.5f}, {1, 1, 0, 0.7f}};
  d.tfs.push_back(tf("s", "vg", s));
  const auto t = bake_node(d, "s", {4, 4});  // centres .25 .75 1.25 1.75 on both axes
  // Fractions between the sample centres, clamped: 0, .25, .75, 1.
  const float f[4] = {0, 0.25f, 0.75f, 1};
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
      expect_near(t[static_cast<std::size_t>(i + 4 * j)],
                  {f[i], f[j], 0, 0.1f + 0.2f * f[i] + 0.4f * f[j]}, 1e-6,
                  "entry " + std::to_string(i + 4 * j));
  d.tfs[0].body = SampledTF{.values = {{0, 0, 0, 1}}};  // 1 sample for 4 bins
  EXPECT_THROW(bake_node(d, "s"), Error);
}

TEST(Bake, SameTableForAnyThreadCount) {
  Document d;
  d.spaces.push_back(space("vg", {axis(Quantity::value, 0, 1, 64), axis(Quantity::gradmag, 0, 1, 64)}));
  WidgetSet ws;
  ws.widgets.push_back(widget(WidgetShape::ellipse, {0.4, 0.5, 0}, {0.3, 0.2, 1}, {1, 0.5f, 0, 0.9f}, 0.4));
  ws.widgets.push_back(widget(WidgetShape::triangle, {0.6, 0, 0}, {0.2, 0.8, 1}, {0, 0.5f, 1, 0.7f}, 0.3));
  d.tfs.push_back(tf("w", "vg", ws));
  const auto many = bake_node(d, "w", {1024, 512});  // large enough to run in parallel
  std::vector<Rgba> one;
  {
    tbb::global_control serial(tbb::global_control::max_allowed_parallelism, 1);
    one = bake_node(d, "w", {1024, 512});
  }
  EXPECT_EQ(many, one);
  bool some = false;
  for (const Rgba& c : one) some = some || c.a > 0.5f;
  EXPECT_TRUE(some);
}

}  // namespace
}  // namespace volsig::tf
