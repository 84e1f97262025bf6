// SPDX-License-Identifier: MIT
// Dimensional reduction (METHODS.md §7): T_red(v) = Σ_g T(v, g)·H(v, g) / Σ_g H(v, g),
// with the counts of real hist::histogram() runs. The METHODS case "two samples, one
// covered → half", empty bins, 3D → 2D and 3D → 1D, multilinear lookup at the target
// coordinates, the errors for a missing or mismatched histogram, and reduction_spaces.
#include <gtest/gtest.h>

#include <span>

#include "model_fixtures.hpp"
#include "volsig/error.hpp"
#include "volsig/histogram.hpp"
#include "volsig/tf.hpp"

namespace volsig::tf {
namespace {

using namespace fixtures;

hist::Histogram counts(const std::vector<hist::Axis>& axes,
                       const std::vector<std::vector<float>>& cols) {
  std::vector<std::span<const float>> spans;
  for (const auto& c : cols) spans.emplace_back(c);
  return hist::histogram(axes, spans);
}

Widget box(std::array<double, 3> centre, std::array<double, 3> half, Rgba c) {
  return Widget{.shape = WidgetShape::rectangle, .centre = centre, .half = half, .colour = c,
                .softness = 0};
}

// Value ∈ [0, 3] in 3 bins × gradmag ∈ [0, 2] in 2 bins. Value bin 0 holds one sample
// at gradmag .5 and one at 1.5; value bin 1 three samples at gradmag 1.5; bin 2 none.
// TF "w" covers gradmag bin 0 only (all values).
struct TwoSamples {
  Document doc;
  BakeRequest req;
  TwoSamples() {
    doc.spaces.push_back(space("v", {axis(Quantity::value, 0, 3, 3)}));
    doc.spaces.push_back(
        space("vg", {axis(Quantity::value, 0, 3, 3), axis(Quantity::gradmag, 0, 2, 2)}));
    WidgetSet ws;
    ws.widgets.push_back(box({1.5, 0.5, 0}, {2, 0.6, 1}, {0.8f, 0.6f, 0.4f, 1}));
    doc.tfs.push_back(tf("w", "vg", ws));
    doc.ensembles.push_back(Ensemble{.id = "e", .space = "v", .name = {},
                                     .members = {Member{.ref = "w", .weight = 1, .op = Operator::add}}});
    req.node = "e";
    req.histograms["vg"] = counts({{Quantity::value, 3, 0, 3}, {Quantity::gradmag, 2, 0, 2}},
                                  {{0.5f, 0.5f, 1.5f, 1.5f, 1.5f}, {0.5f, 1.5f, 1.5f, 1.5f, 1.5f}});
  }
};

TEST(Reduction, TwoSamplesOneCoveredGiveHalf) {
  TwoSamples f;
  ASSERT_EQ(f.req.histograms["vg"].at(0, 0), 1u);  // the fixture is what it says
  ASSERT_EQ(f.req.histograms["vg"].at(0, 1), 1u);
  ASSERT_EQ(f.req.histograms["vg"].at(1, 1), 3u);
  const Table t = bake(f.doc, f.req);
  ASSERT_EQ(t.rgba.size(), 3u);
  // Bin 0: (1·(.8,.6,.4,1) + 1·0) / 2; bin 1: its samples are all uncovered; bin 2: none.
  expect_near(t.at(0), {0.4f, 0.3f, 0.2f, 0.5f}, 1e-6, "half covered");
  EXPECT_EQ(t.at(1), Rgba{});
  EXPECT_EQ(t.at(2), Rgba{});
}

TEST(Reduction, ReducedTableIsLookedUpAtTheTargetCoordinates) {
  TwoSamples f;
  f.req.size = {6};  // centres .25 .75 1.25 …; the reduced entries sit at .5 1.5 2.5
  const Table t = bake(f.doc, f.req);
  EXPECT_NEAR(t.at(0).a, 0.5, 1e-6);    // clamped before the first centre
  EXPECT_NEAR(t.at(1).a, 0.375, 1e-6);  // ¾·.5 + ¼·0
  EXPECT_NEAR(t.at(1).r, 0.3, 1e-6);
  EXPECT_NEAR(t.at(2).a, 0.125, 1e-6);
  EXPECT_EQ(t.at(5), Rgba{});
}

TEST(Reduction, WeightedByCountsNotByBins) {
  // One sample under the widget, three beside it in the same value bin → a quarter.
  TwoSamples f;
  f.req.histograms["vg"] = counts({{Quantity::value, 3, 0, 3}, {Quantity::gradmag, 2, 0, 2}},
                                  {{2.5f, 2.5f, 2.5f, 2.5f}, {0.5f, 1.5f, 1.5f, 1.5f}});
  const Table t = bake(f.doc, f.req);
  expect_near(t.at(2), {0.2f, 0.15f, 0.1f, 0.25f}, 1e-6, "one of four");
  EXPECT_EQ(t.at(0), Rgba{});
}

TEST(Reduction, ThreeDimensionsToTwoAndOne) {
  Document d;
  d.spaces.push_back(space("v", {axis(Quantity::value, 0, 2, 2)}));
  d.spaces.push_back(space("vg", {axis(Quantity::value, 0, 2, 2), axis(Quantity::gradmag, 0, 2, 2)}));
  d.spaces.push_back(space("vgd", {axis(Quantity::value, 0, 2, 2), axis(Quantity::gradmag, 0, 2, 2),
                                   axis(Quantity::d2, -1, 1, 2)}));
  // Covers d2 < 0 only, for every value and gradmag.
  WidgetSet ws;
  ws.widgets.push_back(box({1, 1, -0.5}, {2, 2, 0.6}, {1, 1, 1, 1}));
  d.tfs.push_back(tf("w3", "vgd", ws));
  d.ensembles.push_back(Ensemble{.id = "e2", .space = "vg", .name = {}, .members = {{"w3", 1, Operator::add}}});
  d.ensembles.push_back(Ensemble{.id = "e1", .space = "v", .name = {}, .members = {{"w3", 1, Operator::add}}});
  // Samples (value, gradmag, d2): in (v0, g0): d2 −.5, −.5, +.5 → 2/3; in (v0, g1): +.5 → 0;
  // in (v1, g1): −.5 → 1; (v1, g0) empty.
  BakeRequest r;
  r.histograms["vgd"] = counts({{Quantity::value, 2, 0, 2},
                                {Quantity::gradmag, 2, 0, 2},
                                {Quantity::d2, 2, -1, 1}},
                               {{0.5f, 0.5f, 0.5f, 0.5f, 1.5f},
                                {0.5f, 0.5f, 0.5f, 1.5f, 1.5f},
                                {-0.5f, -0.5f, 0.5f, 0.5f, -0.5f}});
  r.node = "e2";
  const Table t2 = bake(d, r);
  ASSERT_EQ(t2.rgba.size(), 4u);
  EXPECT_NEAR(t2.at(0, 0).a, 2.0 / 3, 1e-6);
  EXPECT_NEAR(t2.at(0, 1).a, 0.0, 1e-7);
  EXPECT_NEAR(t2.at(1, 0).a, 0.0, 1e-7);
  EXPECT_NEAR(t2.at(1, 1).a, 1.0, 1e-6);
  // Value bin 0: 2 of 4 samples covered; value bin 1: 1 of 1.
  r.node = "e1";
  const Table t1 = bake(d, r);
  EXPECT_NEAR(t1.at(0).a, 0.5, 1e-6);
  EXPECT_NEAR(t1.at(1).a, 1.0, 1e-6);
}

TEST(Reduction, MissingHistogramNamesEnsembleMemberAndSpace) {
  TwoSamples f;
  f.req.histograms.clear();
  try {
    bake(f.doc, f.req);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'e'"), std::string::npos) << what;
    EXPECT_NE(what.find("'w'"), std::string::npos) << what;
    EXPECT_NE(what.find("needs the histogram of space 'vg' (pass --histogram-of FILE)"),
              std::string::npos)
        << what;
    EXPECT_EQ(e.field(), "ensembles[0].members[0]");
  }
}

TEST(Reduction, HistogramAxesMustMatchTheSpace) {
  const auto expect_axis_error = [](std::vector<hist::Axis> axes, const std::string& part) {
    TwoSamples f;
    hist::Histogram h;
    h.axes = axes;
    std::size_t n = 1;
    for (const auto& a : axes) n *= static_cast<std::size_t>(a.bins);
    h.counts.assign(n, 1);
    f.req.histograms["vg"] = h;
    try {
      bake(f.doc, f.req);
      ADD_FAILURE() << "no error for " << part;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expect_axis_error({{Quantity::value, 3, 0, 3}, {Quantity::gradmag, 4, 0, 2}}, "axis 1 (gradmag) has 4 bins");
  expect_axis_error({{Quantity::value, 3, 0, 3}, {Quantity::gradmag, 2, 0, 2.5}}, "axis 1 (gradmag) covers");
  expect_axis_error({{Quantity::value, 3, -1, 3}, {Quantity::gradmag, 2, 0, 2}}, "axis 0 (value) covers");
  expect_axis_error({{Quantity::value, 3, 0, 3}, {Quantity::d2, 2, 0, 2}}, "axis 1 is 'd2'");
  expect_axis_error({{Quantity::value, 3, 0, 3}}, "has 1 axes");
  // Within the relative tolerance it is the same range.
  TwoSamples f;
  f.req.histograms["vg"].axes[1].max = 2 * (1 + 1e-12);
  EXPECT_NO_THROW(bake(f.doc, f.req));
}

TEST(Reduction, ReductionSpacesListsWhatBakingNeeds) {
  TwoSamples f;
  EXPECT_EQ(reduction_spaces(f.doc, "e"), std::vector<std::string>{"vg"});
  EXPECT_TRUE(reduction_spaces(f.doc, "w").empty());  // baked in its own space
  // Nested: an ensemble over vg holding a 3D member needs vgd; the outer 1D one needs vg too.
  f.doc.spaces.push_back(space("vgd", {axis(Quantity::value, 0, 3, 3), axis(Quantity::gradmag, 0, 2, 2),
                                       axis(Quantity::d2, -1, 1, 2)}));
  f.doc.tfs.push_back(tf("w3", "vgd", WidgetSet{}));
  f.doc.ensembles.push_back(Ensemble{.id = "inner", .space = "vg", .name = {}, .members = {{"w3", 1, Operator::add}}});
  f.doc.ensembles.push_back(Ensemble{.id = "outer", .space = "v", .name = {},
                                     .members = {{"inner", 1, Operator::add}, {"w", 1, Operator::max}}});
  EXPECT_EQ(reduction_spaces(f.doc, "outer"), (std::vector<std::string>{"vg", "vgd"}));
  EXPECT_EQ(reduction_spaces(f.doc, "inner"), std::vector<std::string>{"vgd"});
  EXPECT_THROW(reduction_spaces(f.doc, "nope"), Error);
}

}  // namespace
}  // namespace volsig::tf
