// SPDX-License-Identifier: MIT
// TFs from arcs: on nested shells of known boundaries, the baked ensemble is opaque over
// each boundary's middle in its own colour and clear where the materials lie.
#include <gtest/gtest.h>

#include <set>

#include "volsig/arcs.hpp"
#include "volsig/error.hpp"
#include "volsig/statistics.hpp"
#include "volsig/synth.hpp"
#include "volsig/tf/arcs_tf.hpp"
#include "volsig/tf/bake.hpp"

namespace volsig::tf {
namespace {

TEST(ArcsTf, OneWidgetPerBoundaryOverItsMiddleAndNoneOverTheMaterials) {
  const synth::NestedShells s;  // values 0, 0.35, 0.6, 1
  stats::HistogramRequest r;
  r.bins_x = r.bins_y = 256;
  const hist::Histogram h = stats::compute_histogram(synth::shells_grid(s, 96), r).histogram;
  const auto found = arcs::detect_arcs(h);
  ASSERT_EQ(found.size(), 3u);
  const Document doc = tf_from_arcs(h, found);
  EXPECT_EQ(doc.output, "arcs");
  ASSERT_EQ(doc.tfs.size(), 3u);
  ASSERT_EQ(doc.ensembles.size(), 1u);
  EXPECT_EQ(doc.ensembles[0].members.size(), 3u);
  const Table t = bake(doc, {});
  std::set<std::tuple<float, float, float>> colours;
  for (const auto& a : found) {
    const double middle = 0.5 * (a.curve.v1 + a.curve.v2);
    // On the arc, halfway up its middle: opaque, in the arc's own colour.
    const Rgba on = t.lookup(middle, 0.5 * a.curve.gradient_at(middle));
    EXPECT_GT(on.a, 0.1f) << "middle " << middle;
    colours.insert({on.r, on.g, on.b});
  }
  EXPECT_EQ(colours.size(), 3u);
  const double g_low = 0.02 * (h.axes[1].max - h.axes[1].min);
  for (const double material : {0.0, 0.35, 0.6, 1.0}) EXPECT_EQ(t.lookup(material, g_low).a, 0.0f) << material;
}

TEST(ArcsTf, NoArcsIsAnError) {
  hist::Histogram h;
  h.axes = {hist::Axis{Quantity::value, 64, 0, 1}, hist::Axis{Quantity::gradmag, 64, 0, 1}};
  h.counts.assign(64 * 64, 0);
  try {
    tf_from_arcs(h, {});
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "arcs");
  }
}

}  // namespace
}  // namespace volsig::tf
