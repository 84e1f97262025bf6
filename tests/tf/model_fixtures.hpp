// SPDX-License-Identifier: MIT
#pragma once
// Small documents for the TF model tests: spaces, two 1D curves whose values at the
// entry centres are worked out by hand, baking helpers and an RGBA comparison.
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "volsig/tf.hpp"

namespace volsig::tf::fixtures {

inline SpaceAxis axis(Quantity q, double min, double max, int bins) {
  return SpaceAxis{.quantity = q, .min = min, .max = max, .bins = bins};
}
inline Space space(std::string id, std::vector<SpaceAxis> axes) {
  return Space{.id = std::move(id), .axes = std::move(axes)};
}
inline TransferFunction tf(std::string id, std::string space_id,
                           std::variant<Curve1D, WidgetSet, SampledTF> body) {
  return TransferFunction{.id = std::move(id), .space = std::move(space_id), .name = {},
                          .body = std::move(body)};
}
// A curve linear from x0 to x1 in colour and opacity.
inline Curve1D ramp(double x0, Rgba c0, double x1, Rgba c1) {
  return Curve1D{.colour = {{x0, c0.r, c0.g, c0.b}, {x1, c1.r, c1.g, c1.b}},
                 .opacity = {{x0, c0.a}, {x1, c1.a}}};
}

// Over value ∈ [0, 4], baked at 4 entries (centres 0.5, 1.5, 2.5, 3.5):
// A: colour (0, .4, .8) at 0 → (.8, .4, 0) at 4, opacity 0 → .8:
//    r = .1 .3 .5 .7, g = .4, b = .7 .5 .3 .1, α = .1 .3 .5 .7
// B: colour (.5, .9, .2), opacity .9 at 0 → .1 at 4: α = .8 .6 .4 .2
inline Curve1D curve_a() { return ramp(0, {0, 0.4f, 0.8f, 0}, 4, {0.8f, 0.4f, 0, 0.8f}); }
inline Curve1D curve_b() { return ramp(0, {0.5f, 0.9f, 0.2f, 0.9f}, 4, {0.5f, 0.9f, 0.2f, 0.1f}); }
inline const std::vector<Rgba> kA = {
    {0.1f, 0.4f, 0.7f, 0.1f}, {0.3f, 0.4f, 0.5f, 0.3f}, {0.5f, 0.4f, 0.3f, 0.5f}, {0.7f, 0.4f, 0.1f, 0.7f}};
inline const std::vector<Rgba> kB = {
    {0.5f, 0.9f, 0.2f, 0.8f}, {0.5f, 0.9f, 0.2f, 0.6f}, {0.5f, 0.9f, 0.2f, 0.4f}, {0.5f, 0.9f, 0.2f, 0.2f}};

// A document with space "v" (value ∈ [0, 4], 4 bins) and TFs "a", "b" over it.
inline Document doc_ab() {
  Document d;
  d.spaces.push_back(space("v", {axis(Quantity::value, 0, 4, 4)}));
  d.tfs.push_back(tf("a", "v", curve_a()));
  d.tfs.push_back(tf("b", "v", curve_b()));
  return d;
}

inline std::vector<Rgba> bake_node(const Document& d, const std::string& node,
                                   std::vector<int> size = {}) {
  BakeRequest r;
  r.node = node;
  r.size = std::move(size);
  return bake(d, r).rgba;
}

inline void expect_near(const Rgba& got, const Rgba& want, double tol, const std::string& where) {
  EXPECT_NEAR(got.r, want.r, tol) << where << " (r)";
  EXPECT_NEAR(got.g, want.g, tol) << where << " (g)";
  EXPECT_NEAR(got.b, want.b, tol) << where << " (b)";
  EXPECT_NEAR(got.a, want.a, tol) << where << " (a)";
}
inline void expect_tables_near(const std::vector<Rgba>& got, const std::vector<Rgba>& want,
                               double tol, const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t i = 0; i < got.size(); ++i)
    expect_near(got[i], want[i], tol, what + " entry " + std::to_string(i));
}

}  // namespace volsig::tf::fixtures
