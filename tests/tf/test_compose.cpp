// SPDX-License-Identifier: MIT
// Documents from documents (tf/compose.hpp): new_document's starting TFs, merge's id
// renaming and shared spaces, combine_documents' operators and weights (its bake equals
// combining the inputs' bakes by hand with tf::combine) and keyframe_documents' keys.
#include <gtest/gtest.h>

#include <functional>

#include "model_fixtures.hpp"
#include "volsig/error.hpp"
#include "volsig/tf/compose.hpp"

namespace volsig::tf {
namespace {

using fixtures::axis;
using fixtures::bake_node;
using fixtures::space;

std::string error_field(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.field();
  }
  return "(no error)";
}

// A document over space "v" (value ∈ [0, 4], 4 bins) with one TF "tf" as its output.
Document single(Curve1D c) {
  Document d;
  d.spaces.push_back(space("v", {axis(Quantity::value, 0, 4, 4)}));
  d.tfs.push_back(fixtures::tf("tf", "v", std::move(c)));
  d.output = "tf";
  return d;
}

// --- new_document -----------------------------------------------------------------------

TEST(Compose, NewDocument1DIsAGreyAndOpacityRamp) {
  const Document d = new_document(space("v", {axis(Quantity::value, -2, 6, 8)}));
  EXPECT_EQ(d.output, "tf");
  ASSERT_EQ(d.tfs.size(), 1u);
  const std::vector<Rgba> t = bake_node(d, "tf");
  ASSERT_EQ(t.size(), 8u);
  for (int i = 0; i < 8; ++i) {
    const float x = (i + 0.5f) / 8;  // the entry centre, normalised over [−2, 6]
    fixtures::expect_near(t[static_cast<std::size_t>(i)], Rgba{x, x, x, x}, 1e-6, "entry " + std::to_string(i));
  }
  // A colour preset replaces the colours only.
  const Document p = new_document(space("v", {axis(Quantity::value, -2, 6, 8)}), {"viridis"});
  const auto& c = std::get<Curve1D>(p.tfs[0].body);
  EXPECT_EQ(c.opacity, std::get<Curve1D>(d.tfs[0].body).opacity);
  EXPECT_NE(c.colour, std::get<Curve1D>(d.tfs[0].body).colour);
}

TEST(Compose, NewDocument2DIsOneWidgetInTheMiddle) {
  const Document g = new_document(space("vg", {axis(Quantity::value, 0, 10, 8), axis(Quantity::gradmag, 0, 4, 8)}));
  const auto& wg = std::get<WidgetSet>(g.tfs[0].body).widgets;
  ASSERT_EQ(wg.size(), 1u);
  EXPECT_EQ(wg[0].shape, WidgetShape::triangle);  // Kniss et al. over value × |∇f|
  EXPECT_EQ(wg[0].centre[0], 5);
  EXPECT_EQ(wg[0].half[1], 4);  // up to the top of the |∇f| axis
  // A boundary's arc peaks mid-value near the top of the axis (METHODS.md §9): the
  // starting widget must cover that peak, or the first render of a new document is empty.
  const double apex[2] = {5, 0.9 * 4};
  EXPECT_GT(wg[0].at(apex, 2).a, 0.0f) << "the triangle passes under the arc's top";
  const Document d2 = new_document(space("vd", {axis(Quantity::value, 0, 10, 8), axis(Quantity::d2, -2, 2, 8)}));
  const auto& wd = std::get<WidgetSet>(d2.tfs[0].body).widgets;
  ASSERT_EQ(wd.size(), 1u);
  EXPECT_EQ(wd[0].shape, WidgetShape::rectangle);
  EXPECT_EQ(wd[0].centre[1], 0);
  EXPECT_EQ(error_field([] { new_document(space("vg", {axis(Quantity::value, 0, 1, 4), axis(Quantity::gradmag, 0, 1, 4)}), {"viridis"}); }),
            "tf/new/presets");
}

// --- merge --------------------------------------------------------------------------------

TEST(Compose, MergeRenamesTakenIdsAndSharesEqualSpaces) {
  Document into = fixtures::doc_ab();  // space "v" (value 0–4, 4 bins), TFs "a", "b"
  Document from;
  from.spaces.push_back(space("v", {axis(Quantity::value, 0, 8, 8)}));  // same id, other axes
  from.spaces.push_back(space("u", {axis(Quantity::value, 0, 4, 4)}));  // into's "v" by axes
  from.tfs.push_back(fixtures::tf("a", "v", fixtures::curve_b()));
  from.tfs.push_back(fixtures::tf("c", "u", fixtures::curve_a()));
  from.ensembles.push_back(Ensemble{.id = "mix", .space = "u", .name = {},
                                    .members = {Member{.ref = "a", .weight = 0.5}, Member{.ref = "c", .weight = 1, .op = Operator::max}}});
  from.output = "mix";
  validate(from);

  into.output = merge(into, from);  // merge leaves the output to the caller
  EXPECT_EQ(into.output, "mix");
  ASSERT_EQ(into.spaces.size(), 2u);
  EXPECT_EQ(into.spaces[1].id, "v-2");
  EXPECT_EQ(into.spaces[1].axes, from.spaces[0].axes);
  ASSERT_EQ(into.tfs.size(), 4u);
  EXPECT_EQ(into.tfs[2].id, "a-2");
  EXPECT_EQ(into.tfs[2].space, "v-2");
  EXPECT_EQ(into.tfs[3].id, "c");
  EXPECT_EQ(into.tfs[3].space, "v");  // shared
  ASSERT_EQ(into.ensembles.size(), 1u);
  const Ensemble& e = into.ensembles[0];
  EXPECT_EQ(e.space, "v");
  ASSERT_EQ(e.members.size(), 2u);
  EXPECT_EQ(e.members[0].ref, "a-2");
  EXPECT_EQ(e.members[0].weight, 0.5);
  EXPECT_EQ(e.members[1].ref, "c");
  EXPECT_EQ(e.members[1].op, Operator::max);
  EXPECT_NO_THROW(validate(into));
  // Renaming changes no values: the merged nodes bake as they did in their own document.
  EXPECT_EQ(bake_node(into, "a-2"), bake_node(from, "a"));
  EXPECT_EQ(bake_node(into, "mix"), bake_node(from, "mix"));
  // into's own nodes are untouched.
  EXPECT_EQ(bake_node(into, "a"), bake_node(fixtures::doc_ab(), "a"));

  Document again = into;
  EXPECT_EQ(merge(again, from), "mix-2");
  EXPECT_EQ(again.tfs[4].id, "a-3");
}

TEST(Compose, MergeNeedsANonTimelineOutput) {
  Document into;
  Document from = fixtures::doc_ab();
  EXPECT_EQ(error_field([&] { merge(into, from); }), "output");
  from.output = kTimelineId;
  EXPECT_EQ(error_field([&] { merge(into, from); }), "output");
}

// --- combine_documents -------------------------------------------------------------------

TEST(Compose, CombinePutsOpsAndWeightsOnTheMembers) {
  const std::vector<Document> in = {single(fixtures::curve_a()), single(fixtures::curve_b()),
                                    single(fixtures::ramp(0, {0.2f, 0.1f, 0.9f, 0.6f}, 4, {0.9f, 0.3f, 0.1f, 0.2f}))};
  const Document d = combine_documents(in, {Operator::and_, Operator::max}, {1, 0.5, 2});
  ASSERT_EQ(d.spaces.size(), 1u);  // the three "v" are one space
  ASSERT_EQ(d.tfs.size(), 3u);
  EXPECT_EQ(d.tfs[0].id, "tf");
  EXPECT_EQ(d.tfs[1].id, "tf-2");
  EXPECT_EQ(d.tfs[2].id, "tf-3");
  ASSERT_EQ(d.ensembles.size(), 1u);
  const Ensemble& e = d.ensembles[0];
  EXPECT_EQ(d.output, e.id);
  EXPECT_EQ(e.space, "v");
  ASSERT_EQ(e.members.size(), 3u);
  const std::vector<std::string> refs = {"tf", "tf-2", "tf-3"};
  const std::vector<double> weights = {1, 0.5, 2};
  const std::vector<Operator> ops = {Operator::add, Operator::and_, Operator::max};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(e.members[i].ref, refs[i]) << i;
    EXPECT_EQ(e.members[i].weight, weights[i]) << i;
    if (i > 0) {
      EXPECT_EQ(e.members[i].op, ops[i]) << i;
    }
  }

  // The ensemble's bake is the inputs' bakes combined left to right by hand.
  std::vector<std::vector<Rgba>> parts;
  for (const Document& x : in) parts.push_back(bake_node(x, "tf"));
  const std::vector<Rgba> got = bake_node(d, e.id);
  ASSERT_EQ(got.size(), 4u);
  for (std::size_t i = 0; i < got.size(); ++i) {
    Rgba acc = weighted(parts[0][i], weights[0]);
    for (std::size_t m = 1; m < 3; ++m) acc = combine(ops[m], acc, weighted(parts[m][i], weights[m]));
    EXPECT_EQ(got[i], acc) << "entry " << i;
  }

  // One operator for all; weights default to 1.
  const Document one = combine_documents(in, {Operator::multiply}, {});
  for (std::size_t i = 1; i < 3; ++i) EXPECT_EQ(one.ensembles[0].members[i].op, Operator::multiply);
  for (const Member& m : one.ensembles[0].members) EXPECT_EQ(m.weight, 1);
}

TEST(Compose, CombineKeepsTheFirstRangeMapAndChoosesTheSpace) {
  std::vector<Document> in = {single(fixtures::curve_a()), fixtures::doc_ab()};
  in[1].spaces.push_back(space("vg", {axis(Quantity::value, 0, 4, 4), axis(Quantity::gradmag, 0, 1, 4)}));
  in[1].tfs.push_back(fixtures::tf("w", "vg", WidgetSet{{Widget{}}}));
  in[1].output = "w";
  in[0].range_map = RangeMap{.kind = RangeMap::Kind::piecewise, .points = {{0, 0}, {0.5, 0.8}, {1, 1}}};
  in[1].range_map = RangeMap{.kind = RangeMap::Kind::piecewise, .points = {{0, 0}, {1, 1}}};
  const Document first = combine_documents(in, {Operator::add}, {});
  EXPECT_EQ(first.range_map, in[0].range_map);
  EXPECT_EQ(first.ensembles[0].space, "v");  // the first input's output space
  // By kind: the 2D space, so the 1D member is extruded.
  const Document by_kind = combine_documents(in, {Operator::add}, {}, "value-gradmag");
  EXPECT_EQ(by_kind.space_of(by_kind.output).kind(), "value-gradmag");
  // By id.
  EXPECT_EQ(combine_documents(in, {Operator::add}, {}, "vg").ensembles[0].space, "vg");
  EXPECT_EQ(error_field([&] { combine_documents(in, {Operator::add}, {}, "value-d2"); }), "tf/combine/space");
}

TEST(Compose, CombineChecksItsArguments) {
  const std::vector<Document> two = {single(fixtures::curve_a()), single(fixtures::curve_b())};
  EXPECT_EQ(error_field([&] { combine_documents({two[0]}, {Operator::add}, {}); }), "inputs");
  EXPECT_EQ(error_field([&] { combine_documents(two, {}, {}); }), "tf/combine/ops");
  EXPECT_EQ(error_field([&] { combine_documents(two, {Operator::add}, {1, 2, 3}); }), "tf/combine/weights");
}

// --- keyframe_documents -------------------------------------------------------------------

TEST(Compose, KeyframeMakesOneKeyPerDocument) {
  std::vector<std::pair<double, Document>> keys = {
      {0, single(fixtures::curve_a())}, {2, single(fixtures::curve_b())}, {5, single(fixtures::curve_a())}};
  keys[1].second.range_map = RangeMap{.kind = RangeMap::Kind::piecewise, .points = {{0, 0}, {0.5, 0.9}, {1, 1}}};
  const TransitionCurve ease{.kind = TransitionCurve::Kind::ease_in_out, .points = {}};
  const Document d = keyframe_documents(keys, {ease});
  EXPECT_EQ(d.output, kTimelineId);
  ASSERT_TRUE(d.timeline);
  const Timeline& tl = *d.timeline;
  EXPECT_EQ(tl.space, "v");
  ASSERT_EQ(tl.keys.size(), 3u);
  EXPECT_EQ(tl.keys[0].ref, "tf");
  EXPECT_EQ(tl.keys[1].ref, "tf-2");
  EXPECT_EQ(tl.keys[2].ref, "tf-3");
  EXPECT_EQ(tl.keys[1].time, 2);
  EXPECT_FALSE(tl.keys[0].range_map);
  EXPECT_EQ(tl.keys[1].range_map, keys[1].second.range_map);
  ASSERT_EQ(tl.curves.size(), 2u);
  EXPECT_EQ(tl.curves[0], ease);
  EXPECT_EQ(tl.curves[1], ease);
  // At a key's time the timeline is that key's document, range map included.
  BakeRequest at;
  at.node = kTimelineId;
  at.time = 2;
  EXPECT_EQ(bake(d, at).rgba, bake(keys[1].second, {}).rgba);
  at.time = 5;
  EXPECT_EQ(bake(d, at).rgba, bake(keys[2].second, {}).rgba);

  EXPECT_EQ(error_field([&] { keyframe_documents({}, {ease}); }), "tf/keyframe/keys");
  EXPECT_EQ(error_field([&] { keyframe_documents(keys, {ease, ease, ease}); }), "tf/keyframe/curves");
}

}  // namespace
}  // namespace volsig::tf
