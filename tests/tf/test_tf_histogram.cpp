// SPDX-License-Identifier: MIT
// Histograms of a dataset over TF spaces (tf/histogram.hpp): histogram_over has the
// space's axes exactly (so bake() accepts it for reductions) and the counts that
// hist::histogram gives for the same per-sample arrays (the value, and |∇f| from the
// statistics pipeline's own estimator), on a grid and on a mesh.
#include <gtest/gtest.h>

#include <span>

#include "volsig/error.hpp"
#include "volsig/statistics.hpp"
#include "volsig/synth.hpp"
#include "volsig/tf/bake.hpp"
#include "volsig/tf/histogram.hpp"

namespace volsig::tf {
namespace {

Space value_space() {
  return Space{.id = "v", .axes = {SpaceAxis{.quantity = Quantity::value, .min = 0.1, .max = 0.9, .bins = 20}}};
}
Space value_gradmag_space() {
  return Space{.id = "vg",
               .axes = {SpaceAxis{.quantity = Quantity::value, .min = 0, .max = 1, .bins = 16},
                        SpaceAxis{.quantity = Quantity::gradmag, .min = 0, .max = 1.5, .bins = 12}}};
}

void expect_axes_of(const hist::Histogram& h, const Space& s) {
  ASSERT_EQ(h.axes.size(), s.axes.size());
  for (std::size_t a = 0; a < s.axes.size(); ++a) {
    EXPECT_EQ(h.axes[a].quantity, s.axes[a].quantity) << "axis " << a;
    EXPECT_EQ(h.axes[a].bins, s.axes[a].bins) << "axis " << a;
    EXPECT_EQ(h.axes[a].min, s.axes[a].min) << "axis " << a;
    EXPECT_EQ(h.axes[a].max, s.axes[a].max) << "axis " << a;
  }
}

std::vector<hist::Axis> axes_of(const Space& s) {
  std::vector<hist::Axis> out;
  for (const SpaceAxis& a : s.axes)
    out.push_back(hist::Axis{.quantity = a.quantity, .bins = a.bins, .min = a.min, .max = a.max});
  return out;
}

void check(const Dataset& d) {
  const FloatBuffer& values = d.steps[0].values;
  const Space v = value_space();
  const hist::Histogram h1 = histogram_over(d, v);
  expect_axes_of(h1, v);
  EXPECT_EQ(h1.counts, hist::histogram(axes_of(v), {std::span<const float>(values)}).counts);
  EXPECT_GT(h1.out_of_range, 0u) << "the range is the space's, not the data's";

  const Space vg = value_gradmag_space();
  const hist::Histogram h2 = histogram_over(d, vg);
  expect_axes_of(h2, vg);
  const stats::DeriveResult der = stats::derive(d, {});
  const hist::Histogram want = hist::histogram(
      axes_of(vg), {std::span<const float>(der.values), std::span<const float>(der.derivatives.gradmag)});
  EXPECT_EQ(h2.counts, want.counts);
  EXPECT_GT(h2.samples, 0u);

  // What reductions weigh by: bake() takes it for a 2D member of a 1D ensemble.
  Document doc;
  doc.spaces = {v, vg};
  doc.tfs.push_back(TransferFunction{
      .id = "w", .space = "vg", .name = {},
      .body = WidgetSet{{Widget{.shape = WidgetShape::rectangle, .centre = {0.5, 0.5, 0}, .half = {0.3, 0.5, 1}}}}});
  doc.ensembles.push_back(Ensemble{.id = "e", .space = "v", .name = {}, .members = {Member{.ref = "w"}}});
  doc.output = "e";
  const auto hs = reduction_histograms(doc, "e", d);
  ASSERT_EQ(hs.size(), 1u);
  EXPECT_EQ(hs.at("vg").counts, h2.counts);
  BakeRequest r;
  r.histograms = hs;
  EXPECT_NO_THROW(bake(doc, r));
}

TEST(TfHistogram, GridCountsAreTheHistogramOfTheSameArrays) { check(synth::sphere_grid({}, 17)); }

TEST(TfHistogram, MeshCountsAreTheHistogramOfTheSameArrays) {
  check(synth::sphere_mesh({}, synth::PointDistribution::random, 3000, 7));
}

TEST(TfHistogram, SpaceFromDataCoversTheData) {
  const Dataset d = synth::sphere_grid({}, 17);
  const Space s = space_from_data(d, "auto", {Quantity::value, Quantity::gradmag}, {32, 8});
  ASSERT_EQ(s.dims(), 2);
  EXPECT_EQ(s.id, "auto");
  EXPECT_EQ(s.axes[0].bins, 32);
  EXPECT_EQ(s.axes[1].bins, 8);
  EXPECT_EQ(s.axes[1].min, 0) << "|∇f| axes start at 0";
  const hist::Histogram h = histogram_over(d, s);
  EXPECT_EQ(h.out_of_range, 0u);
  EXPECT_EQ(h.samples, d.sample_count());
}

}  // namespace
}  // namespace volsig::tf
