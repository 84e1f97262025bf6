// SPDX-License-Identifier: MIT
// Range maps (METHODS.md §7): equalisation flattens the distribution it was made from
// (re-histogrammed by numpy), the 2D case sums the other axes, invalid control points
// are rejected with their JSON path, blends are the pointwise convex combination and
// monotone, and baking with a map equals the TF at the mapped coordinates.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "model_fixtures.hpp"
#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/histogram.hpp"
#include "volsig/tf.hpp"

namespace volsig::tf {
namespace {

using namespace fixtures;
using Points = std::vector<std::pair<double, double>>;

RangeMap piecewise(Points p) { return RangeMap{.kind = RangeMap::Kind::piecewise, .points = std::move(p)}; }

TEST(RangeMap, ApplyInterpolatesThroughThePoints) {
  const RangeMap m = piecewise({{0, 0}, {0.5, 0.8}, {1, 1}});
  EXPECT_NO_THROW(m.validate());
  EXPECT_DOUBLE_EQ(m.apply(0.25), 0.4);
  EXPECT_DOUBLE_EQ(m.apply(0.5), 0.8);
  EXPECT_DOUBLE_EQ(m.apply(0.75), 0.9);
  EXPECT_DOUBLE_EQ(m.apply(-3), 0.0);  // x clamped to [0, 1]
  EXPECT_DOUBLE_EQ(m.apply(7), 1.0);
  EXPECT_DOUBLE_EQ(RangeMap{}.apply(0.3), 0.3);
  EXPECT_NO_THROW(RangeMap{}.validate());
}

TEST(RangeMap, EqualisationFlattensTheSamplesItCameFrom) {
  // Density 2(1 − v) on [0, 1] (v = 1 − sqrt(1 − u)): four times more samples near 0
  // than near 0.75.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uniform(0, 1);
  std::vector<float> v(200000);
  for (float& s : v) s = static_cast<float>(1 - std::sqrt(1 - uniform(rng)));
  const hist::Axis value{Quantity::value, 64, 0, 1};
  const hist::Histogram h = hist::histogram({value}, {std::span<const float>(v)});
  const RangeMap m = equalize(h);
  EXPECT_EQ(m.kind, RangeMap::Kind::equalize);
  EXPECT_NO_THROW(m.validate());
  ASSERT_EQ(m.points.size(), 65u);
  std::vector<float> mapped(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) mapped[i] = static_cast<float>(m.apply(v[i]));

  volsig::test::TempDir dir;
  const auto write = [&](const std::string& name, const std::vector<float>& data) {
    std::ofstream(dir / name, std::ios::binary)
        .write(reinterpret_cast<const char*>(data.data()),
               static_cast<std::streamsize>(data.size() * sizeof(float)));
    return (dir / name).string();
  };
  const auto r = volsig::test::run_python(R"(
import numpy as np, sys
for f in sys.argv[1:]:
    h, _ = np.histogram(np.fromfile(f, dtype=np.float32), bins=8, range=(0, 1))
    print(*h)
)",
                                          {write("raw.f32", v), write("mapped.f32", mapped)});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream in(r.out);
  std::vector<double> raw(8), flat(8);
  for (double& c : raw) in >> c;
  for (double& c : flat) in >> c;
  ASSERT_TRUE(in) << r.out;
  const double expected = v.size() / 8.0;
  // Before: far from flat (the test can fail); after: flat within 2 %.
  EXPECT_GT(raw.front() / raw.back(), 5.0);
  for (int b = 0; b < 8; ++b) EXPECT_NEAR(flat[b], expected, 0.02 * expected) << "bin " << b;
}

TEST(RangeMap, EqualisationSumsTheOtherAxes) {
  hist::Histogram h;
  h.axes = {{Quantity::value, 2, 0, 1}, {Quantity::gradmag, 2, 0, 1}};
  h.counts = {1, 3, 2, 2};  // x fastest: value bin 0 holds 1 + 2, value bin 1 holds 3 + 2
  const RangeMap m = equalize(h);
  ASSERT_EQ(m.points.size(), 3u);
  EXPECT_EQ(m.points[0], (std::pair<double, double>{0, 0}));
  EXPECT_DOUBLE_EQ(m.points[1].first, 0.5);
  EXPECT_DOUBLE_EQ(m.points[1].second, 3.0 / 8);
  EXPECT_EQ(m.points[2], (std::pair<double, double>{1, 1}));
  h.counts.assign(4, 0);
  EXPECT_THROW(equalize(h), Error);
}

TEST(RangeMap, InvalidControlPointsAreRejected) {
  const auto field_of = [](const RangeMap& m) -> std::string {
    try {
      m.validate("keys[1].range_map");
    } catch (const Error& e) {
      return e.field();
    }
    return "(valid)";
  };
  EXPECT_EQ(field_of(piecewise({{0, 0}, {0.5, 0.6}, {0.7, 0.4}, {1, 1}})),
            "keys[1].range_map.points[2]");  // y decreases
  EXPECT_EQ(field_of(piecewise({{0, 0}, {0.5, 0.2}, {0.5, 0.4}, {1, 1}})),
            "keys[1].range_map.points[2]");  // x repeats
  EXPECT_EQ(field_of(piecewise({{0, 0}, {0.6, 0.2}, {0.4, 0.4}, {1, 1}})),
            "keys[1].range_map.points[2]");  // x decreases
  EXPECT_EQ(field_of(piecewise({{0.1, 0}, {1, 1}})), "keys[1].range_map.points[0]");  // no x = 0
  EXPECT_EQ(field_of(piecewise({{0, 0}, {0.9, 1}})), "keys[1].range_map.points[1]");  // no x = 1
  EXPECT_EQ(field_of(piecewise({{0, 0}, {0.5, 1.2}, {1, 1.2}})), "keys[1].range_map.points[1]");
  EXPECT_EQ(field_of(piecewise({{-0.1, 0}, {1, 1}})), "keys[1].range_map.points[0]");
  EXPECT_EQ(field_of(piecewise({{0, 0}, {0.5, NAN}, {1, 1}})), "keys[1].range_map.points[1]");
  EXPECT_EQ(field_of(piecewise({{0, 0}})), "keys[1].range_map.points");
  EXPECT_EQ(field_of(RangeMap{.kind = RangeMap::Kind::identity, .points = {{0, 0}, {1, 1}}}),
            "keys[1].range_map.points");
  EXPECT_EQ(field_of(piecewise({{0, 0.2}, {1 - 1e-13, 0.3}})), "(valid)");  // within 1e-12
  EXPECT_EQ(field_of(piecewise({{0, 0}, {0.5, 0.5}, {1, 1}})), "(valid)");
}

TEST(RangeMap, BlendIsThePointwiseConvexCombination) {
  const RangeMap a = piecewise({{0, 0}, {0.3, 0.6}, {1, 1}});
  const RangeMap b = piecewise({{0, 0}, {0.7, 0.2}, {1, 1}});
  const RangeMap m = blend(a, b, 0.25);
  EXPECT_NO_THROW(m.validate());
  // At a's break point: .75·.6 + .25·(.3/.7·.2); at b's: .75·(.6 + .4·(.4/.7)) + .25·.2.
  EXPECT_NEAR(m.apply(0.3), 0.45 + 0.25 * (0.3 / 0.7 * 0.2), 1e-12);
  EXPECT_NEAR(m.apply(0.7), 0.75 * (0.6 + 0.4 * (0.4 / 0.7)) + 0.05, 1e-12);
  double last = -1;
  for (int i = 0; i <= 1000; ++i) {
    const double x = i / 1000.0;
    const double want = 0.75 * a.apply(x) + 0.25 * b.apply(x);
    EXPECT_NEAR(m.apply(x), want, 1e-12) << x;
    EXPECT_GE(m.apply(x), last) << x;  // monotone
    last = m.apply(x);
  }
  // With the identity (points (0,0), (1,1)): half way between a and y = x.
  EXPECT_NEAR(blend(a, RangeMap{}, 0.5).apply(0.3), 0.45, 1e-12);
  EXPECT_NEAR(blend(RangeMap{}, RangeMap{}, 0.5).apply(0.3), 0.3, 1e-12);
}

TEST(RangeMap, BakingComposesTheMapExactly) {
  Document d;
  d.spaces.push_back(space("v", {axis(Quantity::value, 0, 10, 5)}));
  d.tfs.push_back(tf("t", "v", ramp(0, {0, 0, 1, 0}, 10, {1, 0, 0, 1})));
  d.range_map = piecewise({{0, 0}, {0.5, 0.8}, {1, 1}});
  // Centres 1 3 5 7 9 → x .1 .3 .5 .7 .9 → y .16 .48 .8 .88 .96 → v' = 10·y; the ramp
  // gives α = v'/10 = y, r = y, b = 1 − y.
  BakeRequest r;
  r.node = "t";
  const Table t = bake(d, r);
  const double y[5] = {0.16, 0.48, 0.8, 0.88, 0.96};
  for (int i = 0; i < 5; ++i) {
    const auto f = static_cast<float>(y[i]);
    expect_near(t.at(i), {f, 0, 1 - f, f}, 1e-6, "entry " + std::to_string(i));
  }
  r.apply_range_map = false;
  const Table plain = bake(d, r);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(plain.at(i).a, 0.1 + 0.2 * i, 1e-6);
}

TEST(RangeMap, BakingAnEnsembleWarpsOverTheEnsemblesValueAxis) {
  // The member's space covers [0, 100]; the map is over the ensemble's [0, 4].
  Document d = doc_ab();
  d.spaces[0].axes[0].max = 100;
  d.spaces.push_back(space("e4", {axis(Quantity::value, 0, 4, 4)}));
  d.ensembles.push_back(Ensemble{.id = "e", .space = "e4", .name = {}, .members = {{"a", 1, Operator::add}}});
  d.range_map = piecewise({{0, 0}, {0.5, 0.8}, {1, 1}});
  // Centres .5 1.5 2.5 3.5 → x .125 .375 .625 .875 → y .2 .6 .85 .95 → v' = 4y; A: α = .2 v'.
  const auto t = bake_node(d, "e");
  const double y[4] = {0.2, 0.6, 0.85, 0.95};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(t[i].a, 0.8 * y[i], 1e-6) << i;
}

}  // namespace
}  // namespace volsig::tf
