// SPDX-License-Identifier: MIT
// Ensembles (METHODS.md §7): every operator against tables worked out by hand from the
// METHODS formulas on two 1D curves at 4 entries (their values: model_fixtures.hpp);
// weights before the operator, clamping after every step, the algebraic identities of
// add/and/xor, commutativity, nested ensembles and extrusion of a 1D member into 2D.
#include <gtest/gtest.h>

#include <algorithm>

#include "model_fixtures.hpp"
#include "volsig/error.hpp"
#include "volsig/tf.hpp"

namespace volsig::tf {
namespace {

using namespace fixtures;

Ensemble ensemble(std::string id, std::string space_id, std::vector<Member> members) {
  return Ensemble{.id = std::move(id), .space = std::move(space_id), .name = {},
                  .members = std::move(members)};
}
Member member(std::string ref, double weight = 1, Operator op = Operator::add) {
  return Member{.ref = std::move(ref), .weight = weight, .op = op};
}

// a op b over doc_ab(), baked at the space's 4 entries.
std::vector<Rgba> pair(Operator op, double wa = 1, double wb = 1, std::string first = "a",
                       std::string second = "b") {
  Document d = doc_ab();
  d.ensembles.push_back(ensemble("e", "v", {member(first, wa), member(second, wb, op)}));
  return bake_node(d, "e");
}

TEST(Operators, NamesRoundTrip) {
  for (const auto op : {Operator::add, Operator::and_, Operator::xor_, Operator::subtract,
                        Operator::max, Operator::multiply})
    EXPECT_EQ(parse_operator(operator_name(op)), op);
  EXPECT_STREQ(operator_name(Operator::and_), "and");
  EXPECT_STREQ(operator_name(Operator::xor_), "xor");
  EXPECT_FALSE(parse_operator("or"));
  EXPECT_FALSE(parse_operator("and_"));
}

TEST(Operators, CombineAndWeightedOnSingleEntries) {
  expect_near(combine(Operator::add, {0.7f, 0.2f, 0, 0.6f}, {0.5f, 0.1f, 0, 0.6f}),
              {1, 0.3f, 0, 1}, 1e-6, "add clamps above");
  expect_near(combine(Operator::subtract, {0.2f, 0.5f, 0, 0.1f}, {0.5f, 0.1f, 0, 0.3f}),
              {0, 0.4f, 0, 0}, 1e-6, "subtract clamps below");
  expect_near(weighted({0.5f, 0.8f, 1, 0.9f}, 2), {1, 1.6f, 2, 1.8f}, 1e-6, "weighted is not clamped");
}

TEST(Ensemble, AddHandComputed) {
  // r: .1+.5 .3+.5 .5+.5 .7+.5→1; g: .4+.9→1; b: .7+.2 .5+.2 .3+.2 .1+.2; α: .9 each.
  expect_tables_near(pair(Operator::add),
                     {{0.6f, 1, 0.9f, 0.9f}, {0.8f, 1, 0.7f, 0.9f}, {1, 1, 0.5f, 0.9f},
                      {1, 1, 0.3f, 0.9f}},
                     1e-6, "add");
}

TEST(Ensemble, AndHandComputed) {
  // Colour max, opacity min.
  expect_tables_near(pair(Operator::and_),
                     {{0.5f, 0.9f, 0.7f, 0.1f}, {0.5f, 0.9f, 0.5f, 0.3f}, {0.5f, 0.9f, 0.3f, 0.4f},
                      {0.7f, 0.9f, 0.2f, 0.2f}},
                     1e-6, "and");
}

TEST(Ensemble, XorHandComputed) {
  // x ⊕ y = max(min(x, 1−y), min(1−x, y)), e.g. α at entry 2: max(min(.5,.6), min(.5,.4)) = .5;
  // g: max(min(.4,.1), min(.6,.9)) = .6; b at entry 3: max(min(.1,.8), min(.9,.2)) = .2.
  expect_tables_near(pair(Operator::xor_),
                     {{0.5f, 0.6f, 0.7f, 0.8f}, {0.5f, 0.6f, 0.5f, 0.6f}, {0.5f, 0.6f, 0.3f, 0.5f},
                      {0.5f, 0.6f, 0.2f, 0.7f}},
                     1e-6, "xor");
}

TEST(Ensemble, SubtractHandComputedAndNotCommutative) {
  expect_tables_near(pair(Operator::subtract),
                     {{0, 0, 0.5f, 0}, {0, 0, 0.3f, 0}, {0, 0, 0.1f, 0.1f}, {0.2f, 0, 0, 0.5f}},
                     1e-6, "a − b");
  expect_tables_near(pair(Operator::subtract, 1, 1, "b", "a"),
                     {{0.4f, 0.5f, 0, 0.7f}, {0.2f, 0.5f, 0, 0.3f}, {0, 0.5f, 0, 0}, {0, 0.5f, 0.1f, 0}},
                     1e-6, "b − a");
}

TEST(Ensemble, MaxAndMultiplyHandComputed) {
  expect_tables_near(pair(Operator::max),
                     {{0.5f, 0.9f, 0.7f, 0.8f}, {0.5f, 0.9f, 0.5f, 0.6f}, {0.5f, 0.9f, 0.3f, 0.5f},
                      {0.7f, 0.9f, 0.2f, 0.7f}},
                     1e-6, "max");
  expect_tables_near(pair(Operator::multiply),
                     {{0.05f, 0.36f, 0.14f, 0.08f}, {0.15f, 0.36f, 0.10f, 0.18f},
                      {0.25f, 0.36f, 0.06f, 0.20f}, {0.35f, 0.36f, 0.02f, 0.14f}},
                     1e-6, "multiply");
}

TEST(Ensemble, WeightsScaleColourAndOpacityBeforeTheOperator) {
  // .5·A + .5·B: r (.1+.5)/2 …, g (.4+.9)/2 = .65, α (.1+.8)/2 = .45 …
  expect_tables_near(pair(Operator::add, 0.5, 0.5),
                     {{0.3f, 0.65f, 0.45f, 0.45f}, {0.4f, 0.65f, 0.35f, 0.45f},
                      {0.5f, 0.65f, 0.25f, 0.45f}, {0.6f, 0.65f, 0.15f, 0.45f}},
                     1e-6, "weights 0.5");
  // (.5·A)·(.5·B) = .25·A·B: a weight 1 result would be 4 times larger.
  expect_tables_near(pair(Operator::multiply, 0.5, 0.5),
                     {{0.0125f, 0.09f, 0.035f, 0.02f}, {0.0375f, 0.09f, 0.025f, 0.045f},
                      {0.0625f, 0.09f, 0.015f, 0.05f}, {0.0875f, 0.09f, 0.005f, 0.035f}},
                     1e-6, "multiply with weights 0.5");
  // 2·A + 0·B is clamped: r .2 .6 1 1.4→1, g .8, b 1.4→1 1 .6 .2, α .2 .6 1 1.4→1.
  expect_tables_near(pair(Operator::add, 2, 0),
                     {{0.2f, 0.8f, 1, 0.2f}, {0.6f, 0.8f, 1, 0.6f}, {1, 0.8f, 0.6f, 1},
                      {1, 0.8f, 0.2f, 1}},
                     1e-6, "weight 2, clamped");
}

TEST(Ensemble, LoneMemberWithLargeWeightIsClamped) {
  Document d = doc_ab();
  d.ensembles.push_back(ensemble("e", "v", {member("a", 2)}));
  for (const Rgba& c : bake_node(d, "e")) {
    EXPECT_LE(c.a, 1.0f);
    EXPECT_LE(c.b, 1.0f);
  }
  EXPECT_NEAR(bake_node(d, "e")[0].a, 0.2, 1e-6);
}

TEST(Ensemble, ClampsAfterEveryStepLeftToRight) {
  // (A − B) + B: the subtraction is clamped at 0 before B comes back, so α is
  // 0+.8, 0+.6, .1+.4, .5+.2 — not A's .1 .3 .5 .7.
  Document d = doc_ab();
  d.ensembles.push_back(
      ensemble("e", "v", {member("a"), member("b", 1, Operator::subtract), member("b")}));
  const auto t = bake_node(d, "e");
  const float want[4] = {0.8f, 0.6f, 0.5f, 0.7f};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(t[i].a, want[i], 1e-6) << i;
}

// TFs over space "v" with many distinct values for the identities below.
Document doc_identities() {
  Document d = doc_ab();
  Curve1D wavy{.colour = {{0, 0.9f, 0.1f, 0.3f}, {1.3, 0.2f, 0.7f, 1}, {2.2, 0.6f, 0, 0.5f},
                          {4, 0.1f, 0.9f, 0.2f}},
               .opacity = {{0, 0}, {0.9, 1}, {2.5, 0.3f}, {3.3, 0.75f}, {4, 0.05f}}};
  d.tfs.push_back(tf("wavy", "v", wavy));
  d.tfs.push_back(tf("black_opaque", "v",
                     Curve1D{.colour = {{0, 0, 0, 0}}, .opacity = {{0, 1}}}));
  d.tfs.push_back(tf("white_opaque", "v",
                     Curve1D{.colour = {{0, 1, 1, 1}}, .opacity = {{0, 1}}}));
  d.tfs.push_back(tf("black_clear", "v", Curve1D{.colour = {{0, 0, 0, 0}}, .opacity = {{0, 0}}}));
  d.tfs.push_back(tf("crisp", "v",
                     Curve1D{.colour = {{0, 1, 0.5f, 0}},
                             .opacity = {{0, 0}, {1.7, 0}, {1.7, 1}, {3.1, 1}, {3.1, 0}}}));
  return d;
}

std::vector<Rgba> combined(Document d, const std::string& x, Operator op, const std::string& y,
                           double wx = 1, double wy = 1) {
  d.ensembles.push_back(ensemble("e", "v", {member(x, wx), member(y, wy, op)}));
  return bake_node(d, "e", {64});
}

TEST(Ensemble, AndAddXorIdentities) {
  const Document d = doc_identities();
  const auto wavy = bake_node(d, "wavy", {64});
  // AND with opaque black: max(C, 0) = C, min(α, 1) = α.
  expect_tables_near(combined(d, "wavy", Operator::and_, "black_opaque"), wavy, 0, "and black");
  // AND with opaque white: opacity unchanged, colour max(C, 1) = white (METHODS' AND).
  const auto with_white = combined(d, "wavy", Operator::and_, "white_opaque");
  for (std::size_t i = 0; i < wavy.size(); ++i)
    expect_near(with_white[i], {1, 1, 1, wavy[i].a}, 0, "and white " + std::to_string(i));
  // ADD with transparent black.
  expect_tables_near(combined(d, "wavy", Operator::add, "black_clear"), wavy, 0, "add clear");
  // XOR with itself: max(min(α, 1−α), min(1−α, α)) = min(α, 1 − α).
  const auto self = combined(d, "wavy", Operator::xor_, "wavy");
  bool some_between = false;
  for (std::size_t i = 0; i < wavy.size(); ++i) {
    EXPECT_NEAR(self[i].a, std::min(wavy[i].a, 1 - wavy[i].a), 1e-7) << i;
    some_between = some_between || self[i].a > 0.1f;
  }
  EXPECT_TRUE(some_between);  // the identity was not checked on zeros only
  // A crisp TF (α ∈ {0, 1}) XOR itself has no opacity left.
  for (const Rgba& c : combined(d, "crisp", Operator::xor_, "crisp")) EXPECT_EQ(c.a, 0.0f);
}

TEST(Ensemble, CommutativeOperators) {
  const Document d = doc_identities();
  for (const auto op : {Operator::add, Operator::and_, Operator::xor_, Operator::max,
                        Operator::multiply}) {
    expect_tables_near(combined(d, "wavy", op, "a", 0.7, 1.3), combined(d, "a", op, "wavy", 1.3, 0.7),
                       1e-6, operator_name(op));
  }
  // Subtract is not: a − wavy differs from wavy − a somewhere.
  const auto ab = combined(d, "wavy", Operator::subtract, "a");
  const auto ba = combined(d, "a", Operator::subtract, "wavy");
  bool differ = false;
  for (std::size_t i = 0; i < ab.size(); ++i) differ = differ || std::abs(ab[i].a - ba[i].a) > 0.1f;
  EXPECT_TRUE(differ);
}

TEST(Ensemble, NestedEnsembleIsBakedRecursively) {
  Document d = doc_ab();
  d.ensembles.push_back(ensemble("inner", "v", {member("a"), member("b", 1, Operator::and_)}));
  d.ensembles.push_back(ensemble("outer", "v", {member("inner", 0.5), member("a", 1, Operator::max)}));
  // .5·(A and B) = α .05 .15 .2 .1, then max with A's α .1 .3 .5 .7 → A's α; r: max(.25, A.r).
  const auto t = bake_node(d, "outer");
  const float r[4] = {0.25f, 0.3f, 0.5f, 0.7f};
  const float a[4] = {0.1f, 0.3f, 0.5f, 0.7f};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(t[i].r, r[i], 1e-6) << i;
    EXPECT_NEAR(t[i].g, 0.45, 1e-6) << i;  // max(.5·.9, .4)
    EXPECT_NEAR(t[i].a, a[i], 1e-6) << i;
  }
  d.ensembles[0].members.push_back(member("outer"));  // a cycle: an error, not a crash
  EXPECT_THROW(bake_node(d, "outer"), Error);
  d.ensembles[0].members.back().ref = "missing";
  try {
    bake_node(d, "outer");
    ADD_FAILURE() << "no error for an unknown member";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "ensembles[0].members[2]");
    EXPECT_NE(std::string(e.what()).find("'missing'"), std::string::npos) << e.what();
  }
}

TEST(Ensemble, ExtrusionIsConstantAlongTheMissingAxis) {
  Document d = doc_ab();
  // The 2D ensemble's value axis has the 1D space's range, split in 4; gradmag has 3 bins.
  d.spaces.push_back(space("vg", {axis(Quantity::value, 0, 4, 4), axis(Quantity::gradmag, 0, 9, 3)}));
  d.ensembles.push_back(ensemble("e", "vg", {member("a")}));
  const auto t = bake_node(d, "e");
  ASSERT_EQ(t.size(), 12u);
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 4; ++i) expect_near(t[i + 4 * j], kA[i], 1e-6, "row " + std::to_string(j));
}

TEST(Ensemble, ExtrusionEvaluatesAtTheTargetCoordinates) {
  // The member's own space covers [0, 100]; the ensemble's value axis [0, 4] in 8
  // entries: the member is evaluated at the ensemble's centres .25 .75 …, not resampled.
  Document d = doc_ab();
  d.spaces[0].axes[0].max = 100;
  d.spaces[0].axes[0].bins = 3;
  d.spaces.push_back(space("vg", {axis(Quantity::value, 0, 4, 8), axis(Quantity::gradmag, 0, 1, 2)}));
  d.ensembles.push_back(ensemble("e", "vg", {member("a"), member("b", 1, Operator::max)}));
  const auto t = bake_node(d, "e");
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 8; ++i) {
      const float v = 0.25f + 0.5f * i;
      // A: α = .2·v, r = .2·v; B: α = .9 − .2·v.
      const Rgba& c = t[static_cast<std::size_t>(i + 8 * j)];
      EXPECT_NEAR(c.a, std::max(0.2f * v, 0.9f - 0.2f * v), 1e-6) << i;
      EXPECT_NEAR(c.r, std::max(0.2f * v, 0.5f), 1e-6) << i;
    }
}

TEST(Ensemble, IncompatibleSpacesAreAnError) {
  Document d = doc_ab();
  d.spaces.push_back(space("vc", {axis(Quantity::value, 0, 4, 4), axis(Quantity::cov, 0, 1, 2)}));
  d.spaces.push_back(space("vg", {axis(Quantity::value, 0, 4, 4), axis(Quantity::gradmag, 0, 1, 2)}));
  d.tfs.push_back(tf("c", "vc", SampledTF{.values = std::vector<Rgba>(8, Rgba{1, 1, 1, 1})}));
  d.ensembles.push_back(ensemble("e", "vg", {member("c")}));
  try {
    bake_node(d, "e");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "ensembles[0].members[0]");
    EXPECT_NE(std::string(e.what()).find("value-cov"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace volsig::tf
