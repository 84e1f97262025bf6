// SPDX-License-Identifier: MIT
// Key-frames (METHODS.md §7): at key times the table is the key's own, before the first
// and after the last key the end keys hold, between keys (1 − w)·T_k + w·T_{k+1} with
// w = curve(s) (hand-computed tables), key-framed range maps blended and then composed,
// and keys over other spaces (extrusion, reduction with its histogram).
#include <gtest/gtest.h>

#include <span>

#include "model_fixtures.hpp"
#include "volsig/error.hpp"
#include "volsig/histogram.hpp"
#include "volsig/tf.hpp"

namespace volsig::tf {
namespace {

using namespace fixtures;
using Kind = TransitionCurve::Kind;

TransitionCurve curve(Kind k) { return TransitionCurve{.kind = k, .points = {}}; }
Key key(double t, std::string ref, std::optional<RangeMap> m = std::nullopt) {
  return Key{.time = t, .ref = std::move(ref), .range_map = std::move(m)};
}
RangeMap m0() {
  return RangeMap{.kind = RangeMap::Kind::piecewise, .points = {{0, 0}, {0.5, 0.8}, {1, 1}}};
}

// Keys a @ 0, b @ 10, c @ 20 over space "v"; c is constant (1, 0, 0, .3).
Document doc_abc() {
  Document d = doc_ab();
  d.tfs.push_back(tf("c", "v", ramp(0, {1, 0, 0, 0.3f}, 4, {1, 0, 0, 0.3f})));
  d.timeline = Timeline{.space = "v", .keys = {key(0, "a"), key(10, "b"), key(20, "c")},
                        .curves = {curve(Kind::linear), curve(Kind::hold)}};
  d.output = kTimelineId;
  return d;
}

std::vector<Rgba> at_time(const Document& d, std::optional<double> t) {
  BakeRequest r;
  r.time = t;
  return bake(d, r).rgba;
}

TEST(Timeline, AtKeyTimesTheKeysOwnTable) {
  const Document d = doc_abc();
  EXPECT_EQ(at_time(d, 0), bake_node(d, "a"));
  EXPECT_EQ(at_time(d, 10), bake_node(d, "b"));
  EXPECT_EQ(at_time(d, 20), bake_node(d, "c"));
  expect_tables_near(at_time(d, 10), kB, 1e-6, "key 1 by hand");
}

TEST(Timeline, EndKeysHoldOutside) {
  const Document d = doc_abc();
  expect_tables_near(at_time(d, -5), kA, 1e-6, "before the first key");
  expect_tables_near(at_time(d, std::nullopt), kA, 1e-6, "default time: the first key's");
  expect_tables_near(at_time(d, 1e6), std::vector<Rgba>(4, Rgba{1, 0, 0, 0.3f}), 1e-6,
                     "after the last key");
}

TEST(Timeline, BlendsBetweenKeys) {
  const Document d = doc_abc();
  // t = 5, linear: w = .5, the mean of A and B.
  expect_tables_near(at_time(d, 5),
                     {{0.3f, 0.65f, 0.45f, 0.45f}, {0.4f, 0.65f, 0.35f, 0.45f},
                      {0.5f, 0.65f, 0.25f, 0.45f}, {0.6f, 0.65f, 0.15f, 0.45f}},
                     1e-6, "t = 5");
  // t = 2.5: w = .25: α = .75·A + .25·B = .275 .375 .475 .575.
  const auto q = at_time(d, 2.5);
  const float want[4] = {0.275f, 0.375f, 0.475f, 0.575f};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(q[i].a, want[i], 1e-6) << i;
  // Hold from b to c: b until t = 20.
  expect_tables_near(at_time(d, 15), kB, 1e-6, "hold, s = .5");
  expect_tables_near(at_time(d, 19.999), kB, 1e-6, "hold, s → 1");
}

// w recovered from the baked table of a two-key timeline a → b (entry 0: α .1 → .8).
double w_at(Kind k, double s, std::vector<std::pair<double, double>> points = {}) {
  Document d = doc_ab();
  d.timeline = Timeline{.space = "v", .keys = {key(2, "a"), key(6, "b")},
                        .curves = {TransitionCurve{.kind = k, .points = std::move(points)}}};
  BakeRequest r;
  r.node = kTimelineId;
  r.time = 2 + 4 * s;
  return (bake(d, r).rgba[0].a - 0.1) / 0.7;
}

TEST(Timeline, CurvesAtZeroHalfAndOne) {
  constexpr double tol = 1e-6;
  EXPECT_NEAR(w_at(Kind::linear, 0), 0, tol);
  EXPECT_NEAR(w_at(Kind::linear, 0.5), 0.5, tol);
  EXPECT_NEAR(w_at(Kind::linear, 1), 1, tol);
  EXPECT_NEAR(w_at(Kind::ease_in_out, 0), 0, tol);
  EXPECT_NEAR(w_at(Kind::ease_in_out, 0.5), 0.5, tol);
  EXPECT_NEAR(w_at(Kind::ease_in_out, 1), 1, tol);
  EXPECT_NEAR(w_at(Kind::ease_in_out, 0.25), 0.15625, tol);  // 3s² − 2s³
  EXPECT_NEAR(w_at(Kind::hold, 0), 0, tol);
  EXPECT_NEAR(w_at(Kind::hold, 0.5), 0, tol);
  EXPECT_NEAR(w_at(Kind::hold, 1), 1, tol);
  // Monotone through (.5, .2): passes through its control point.
  EXPECT_NEAR(w_at(Kind::monotone, 0.5, {{0, 0}, {0.5, 0.2}, {1, 1}}), 0.2, tol);
}

TEST(Timeline, KeyFramedRangeMapsAreBlendedThenComposed) {
  Document d = doc_ab();
  d.timeline = Timeline{.space = "v", .keys = {key(0, "a", m0()), key(10, "b")},
                        .curves = {curve(Kind::linear)}};
  BakeRequest r;
  r.node = kTimelineId;
  // t = 0: key a through m0: centres x = .125 .375 .625 .875 → y .2 .6 .85 .95 → α = .8·y.
  r.time = 0;
  const auto t0 = bake(d, r).rgba;
  const double y0[4] = {0.2, 0.6, 0.85, 0.95};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(t0[i].a, 0.8 * y0[i], 1e-6) << i;
  // t = 10: key b without a map, no document map: identity.
  r.time = 10;
  expect_tables_near(bake(d, r).rgba, kB, 1e-6, "t = 10");
  // t = 5: map ½(m0 + id): y = .1625 .4875 .7375 .9125, v' = 4y, both keys evaluated at
  // v': r = ½·.2·v' + ½·.5 = .4y + .25, α = ½·.2v' + ½(.9 − .2v') = .45.
  r.time = 5;
  const auto t5 = bake(d, r).rgba;
  const double y5[4] = {0.1625, 0.4875, 0.7375, 0.9125};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(t5[i].r, 0.4 * y5[i] + 0.25, 1e-6) << i;
    EXPECT_NEAR(t5[i].a, 0.45, 1e-6) << i;
  }
  r.apply_range_map = false;
  expect_tables_near(bake(d, r).rgba,
                     {{0.3f, 0.65f, 0.45f, 0.45f}, {0.4f, 0.65f, 0.35f, 0.45f},
                      {0.5f, 0.65f, 0.25f, 0.45f}, {0.6f, 0.65f, 0.15f, 0.45f}},
                     1e-6, "t = 5 without the map");
}

TEST(Timeline, KeysWithoutAMapUseTheDocumentsMap) {
  Document d = doc_ab();
  d.range_map = m0();
  d.timeline = Timeline{.space = "v", .keys = {key(0, "a"), key(10, "a", RangeMap{})},
                        .curves = {curve(Kind::linear)}};
  BakeRequest r;
  r.node = kTimelineId;
  r.time = 0;
  const auto t0 = bake(d, r).rgba;
  EXPECT_NEAR(t0[1].a, 0.8 * 0.6, 1e-6);  // the document's m0
  r.time = 10;
  const auto t10 = bake(d, r).rgba;
  EXPECT_NEAR(t10[1].a, 0.3, 1e-6);  // the key's own identity map
}

TEST(Timeline, KeysOverOtherSpacesAreExtrudedOrReduced) {
  Document d = doc_ab();
  d.spaces.push_back(space("vg", {axis(Quantity::value, 0, 4, 4), axis(Quantity::gradmag, 0, 2, 2)}));
  WidgetSet ws;  // covers gradmag bin 0 (centre .5) at every value
  ws.widgets.push_back(Widget{.shape = WidgetShape::rectangle, .centre = {2, 0.5, 0},
                              .half = {3, 0.6, 1}, .colour = {0.8f, 0.6f, 0.4f, 1}, .softness = 0});
  d.tfs.push_back(tf("w", "vg", ws));
  d.timeline = Timeline{.space = "v", .keys = {key(0, "a"), key(10, "w")},
                        .curves = {curve(Kind::linear)}};
  EXPECT_EQ(reduction_spaces(d, kTimelineId), std::vector<std::string>{"vg"});
  BakeRequest r;
  r.node = kTimelineId;
  r.time = 5;
  try {
    bake(d, r);
    ADD_FAILURE() << "no error without the histogram";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("timeline key 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("space 'vg'"), std::string::npos) << e.what();
  }
  // Value bin 0: samples at gradmag .5 and 1.5 → half covered; other value bins empty.
  const std::vector<float> v = {0.5f, 0.5f}, g = {0.5f, 1.5f};
  r.histograms["vg"] = hist::histogram({{Quantity::value, 4, 0, 4}, {Quantity::gradmag, 2, 0, 2}},
                                       {std::span<const float>(v), std::span<const float>(g)});
  r.time = 10;
  expect_tables_near(bake(d, r).rgba, {{0.4f, 0.3f, 0.2f, 0.5f}, {}, {}, {}}, 1e-6, "key w, reduced");
  r.time = 5;  // ½·A + ½·reduced
  const auto mid = bake(d, r).rgba;
  EXPECT_NEAR(mid[0].a, 0.5 * 0.1 + 0.5 * 0.5, 1e-6);
  EXPECT_NEAR(mid[1].a, 0.5 * 0.3, 1e-6);

  // A 2D timeline extrudes the 1D key: every gradmag row is A.
  d.timeline->space = "vg";
  r.time = 0;
  const auto t2 = bake(d, r).rgba;
  ASSERT_EQ(t2.size(), 8u);
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 4; ++i) expect_near(t2[i + 4 * j], kA[i], 1e-6, "row " + std::to_string(j));
  EXPECT_TRUE(reduction_spaces(d, kTimelineId).empty());
}

}  // namespace
}  // namespace volsig::tf
