// SPDX-License-Identifier: MIT
// validate(): one test per rule of docs/TF_FORMAT.md "Constraints". Each breaks one rule
// of a small valid document and checks the exact JSON path of the offending member and
// that the message says what was expected.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "document_fixtures.hpp"
#include "volsig/error.hpp"
#include "volsig/tf.hpp"
#include "volsig/tf/document.hpp"

namespace volsig::tf {
namespace {

using test::axis;
using test::small_document;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void expect_invalid(const Document& d, const std::string& field, const std::string& says) {
  try {
    validate(d);
    ADD_FAILURE() << "accepted; expected an error at " << field;
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(e.detail().find(says), std::string::npos)
        << "message: " << e.what() << "\nwanted: " << says;
  }
}

Curve1D& curve(Document& d) { return std::get<Curve1D>(d.tfs[0].body); }
WidgetSet& widgets(Document& d) { return std::get<WidgetSet>(d.tfs[1].body); }

Timeline two_keys() {
  return {.space = "value",
          .keys = {{.time = 0, .ref = "ramp", .range_map = std::nullopt},
                   {.time = 10, .ref = "e", .range_map = std::nullopt}},
          .curves = {{.kind = TransitionCurve::Kind::ease_in_out, .points = {}}}};
}

TEST(Validate, FixturesAreValid) {
  EXPECT_NO_THROW(validate(small_document()));
  EXPECT_NO_THROW(validate(test::rich_document()));
  Document d = small_document();
  d.timeline = two_keys();
  d.output = "timeline";
  EXPECT_NO_THROW(validate(d));
  EXPECT_NO_THROW(validate(Document{}));  // no TFs: output may be empty
}

// --- ids ---------------------------------------------------------------------------------

TEST(Validate, IdsMustNotBeEmpty) {
  Document d = small_document();
  d.tfs[1].id = "";
  expect_invalid(d, "tfs[1].id", "must not be empty");
  d = small_document();
  d.spaces[0].id = "";
  expect_invalid(d, "spaces[0].id", "must not be empty");
}

TEST(Validate, NodeIdsAreUniqueAcrossTfsAndEnsembles) {
  Document d = small_document();
  d.ensembles[0].id = "w";
  expect_invalid(d, "ensembles[0].id", "duplicate id 'w' (also tfs[1].id)");
  d = small_document();
  d.tfs[1].id = "ramp";
  expect_invalid(d, "tfs[1].id", "duplicate id 'ramp'");
}

TEST(Validate, TimelineIsAReservedId) {
  Document d = small_document();
  d.ensembles[0].id = "timeline";
  expect_invalid(d, "ensembles[0].id", "reserved");
}

TEST(Validate, SpaceIdsAreUnique) {
  Document d = small_document();
  d.spaces[1].id = "value";
  expect_invalid(d, "spaces[1].id", "duplicate space id 'value'");
}

// --- spaces ------------------------------------------------------------------------------

TEST(Validate, SpacesHaveOneToThreeAxes) {
  Document d = small_document();
  d.spaces[1].axes.clear();
  expect_invalid(d, "spaces[1].axes", "expected 1 to 3 axes, got 0");
  d = small_document();
  d.spaces[1].axes.push_back(axis(Quantity::d2, 0, 1, 4));
  d.spaces[1].axes.push_back(axis(Quantity::cov, 0, 1, 4));
  expect_invalid(d, "spaces[1].axes", "expected 1 to 3 axes, got 4");
}

TEST(Validate, FirstAxisIsValue) {
  Document d = small_document();
  d.spaces[1].axes[0].quantity = Quantity::gradmag;
  d.spaces[1].axes[1].quantity = Quantity::value;
  expect_invalid(d, "spaces[1].axes[0].quantity", "the first axis must be value");
}

TEST(Validate, SpaceKindIsOneOfTheFive) {
  Document d = small_document();
  d.spaces[1].axes.push_back(axis(Quantity::cov, 0, 1, 4));  // value-gradmag-cov
  expect_invalid(d, "spaces[1].axes", "'value-gradmag-cov' is not a space kind");
  d = small_document();
  d.spaces[1].axes[1].quantity = Quantity::value;  // value-value
  expect_invalid(d, "spaces[1].axes", "'value-value' is not a space kind");
  d = small_document();
  d.spaces[1].axes[1].quantity = Quantity::time;  // no histogram a TF lives over
  expect_invalid(d, "spaces[1].axes", "'value-time' is not a space kind");
}

TEST(Validate, AxisRangeIsFiniteAndIncreasing) {
  Document d = small_document();
  d.spaces[1].axes[1].min = 2;  // = max
  expect_invalid(d, "spaces[1].axes[1].max", "must be > min (2)");
  d = small_document();
  d.spaces[0].axes[0].min = -kInf;
  expect_invalid(d, "spaces[0].axes[0].min", "must be finite");
  d = small_document();
  d.spaces[0].axes[0].max = kNaN;
  expect_invalid(d, "spaces[0].axes[0].max", "must be finite");
}

TEST(Validate, BinsAreBetween1And4096) {
  Document d = small_document();
  d.spaces[1].axes[1].bins = 0;
  expect_invalid(d, "spaces[1].axes[1].bins", "must be in [1, 4096]");
  d.spaces[1].axes[1].bins = 4097;
  expect_invalid(d, "spaces[1].axes[1].bins", "must be in [1, 4096]");
  d.spaces[1].axes[1].bins = 4096;
  EXPECT_NO_THROW(validate(d));
}

// --- TFs ---------------------------------------------------------------------------------

TEST(Validate, TfSpaceExists) {
  Document d = small_document();
  d.tfs[1].space = "vg2";
  expect_invalid(d, "tfs[1].space", "unknown space 'vg2'");
}

TEST(Validate, CurveNeedsA1DSpaceAndWidgetsA2DOr3DOne) {
  Document d = small_document();
  d.tfs[0].space = "vg";
  expect_invalid(d, "tfs[0].space", "a curve needs a 1D space; 'vg' has 2 axes");
  d = small_document();
  d.tfs[1].space = "value";
  expect_invalid(d, "tfs[1].space", "widgets need a 2D or 3D space; 'value' has 1 axis");
}

TEST(Validate, PointXIsFiniteAndNonDecreasing) {
  Document d = small_document();
  curve(d).opacity[2].x = 0.4;  // after 0.5
  expect_invalid(d, "tfs[0].opacity[2][0]", "must be ≥ the previous point's x (0.5)");
  d = small_document();
  curve(d).colour[0].x = kNaN;
  expect_invalid(d, "tfs[0].colour[0][0]", "must be finite");
  d = small_document();
  curve(d).colour[1].x = 0;  // a step at 0: allowed
  EXPECT_NO_THROW(validate(d));
}

TEST(Validate, CurveColoursAndOpacitiesInUnitRange) {
  Document d = small_document();
  curve(d).colour[1].g = 1.5f;
  expect_invalid(d, "tfs[0].colour[1][2]", "must be in [0, 1]");
  d = small_document();
  curve(d).opacity[1].a = -0.01f;
  expect_invalid(d, "tfs[0].opacity[1][1]", "must be in [0, 1]");
  d = small_document();
  curve(d).colour[0].b = std::numeric_limits<float>::quiet_NaN();
  expect_invalid(d, "tfs[0].colour[0][3]", "must be in [0, 1]");
}

TEST(Validate, WidgetHalfIsPositive) {
  Document d = small_document();
  widgets(d).widgets[0].half[1] = 0;
  expect_invalid(d, "tfs[1].widgets[0].half[1]", "must be > 0");
  widgets(d).widgets[0].half[1] = -1;
  expect_invalid(d, "tfs[1].widgets[0].half[1]", "must be > 0");
  widgets(d).widgets[0].half[1] = kInf;
  expect_invalid(d, "tfs[1].widgets[0].half[1]", "must be finite");
}

TEST(Validate, WidgetCentreIsFinite) {
  Document d = small_document();
  widgets(d).widgets[1].centre[0] = kNaN;
  expect_invalid(d, "tfs[1].widgets[1].centre[0]", "must be finite");
}

TEST(Validate, WidgetUnusedAxesHoldTheirDefaults) {
  Document d = small_document();
  widgets(d).widgets[1].centre[2] = 0.5;
  expect_invalid(d, "tfs[1].widgets[1].centre[2]", "must be 0: the space has 2 axes");
  d = small_document();
  widgets(d).widgets[1].half[2] = 2;
  expect_invalid(d, "tfs[1].widgets[1].half[2]", "must be 1: the space has 2 axes");
}

TEST(Validate, WidgetSoftnessColourAndOpacityInUnitRange) {
  Document d = small_document();
  widgets(d).widgets[0].softness = 1.5;
  expect_invalid(d, "tfs[1].widgets[0].softness", "must be in [0, 1]");
  d = small_document();
  widgets(d).widgets[0].colour.b = 2;
  expect_invalid(d, "tfs[1].widgets[0].colour[2]", "must be in [0, 1]");
  d = small_document();
  widgets(d).widgets[1].colour.a = -1;
  expect_invalid(d, "tfs[1].widgets[1].opacity", "must be in [0, 1]");
}

TEST(Validate, SampledHasOneEntryPerBin) {
  Document d = small_document();
  d.tfs.push_back(
      {.id = "s", .space = "vg", .name = "", .body = SampledTF{.values = std::vector<Rgba>(127)}});
  expect_invalid(d, "tfs[2].values",
                 "expected 128 RGBA entries (512 numbers) for the space's 16×8 bins, got 127");
  std::get<SampledTF>(d.tfs[2].body).values.resize(128);
  EXPECT_NO_THROW(validate(d));
}

TEST(Validate, SampledComponentsInUnitRange) {
  Document d = small_document();
  std::vector<Rgba> values(16, Rgba{0.5f, 0.5f, 0.5f, 0.5f});
  values[3].b = 1.25f;  // entry 3, component 2 → number 4·3 + 2 of the flat JSON array
  d.tfs.push_back({.id = "s", .space = "value", .name = "", .body = SampledTF{.values = values}});
  expect_invalid(d, "tfs[2].values[14]", "must be in [0, 1]");
}

// --- ensembles ---------------------------------------------------------------------------

TEST(Validate, EnsembleSpaceExists) {
  Document d = small_document();
  d.ensembles[0].space = "nowhere";
  expect_invalid(d, "ensembles[0].space", "unknown space 'nowhere'");
}

TEST(Validate, EnsembleHasMembers) {
  Document d = small_document();
  d.ensembles[0].members.clear();
  expect_invalid(d, "ensembles[0].members", "must have at least 1 member");
}

TEST(Validate, MemberRefsResolve) {
  Document d = small_document();
  d.ensembles[0].members[1].ref = "ww";
  expect_invalid(d, "ensembles[0].members[1].ref", "unknown TF or ensemble 'ww'");
  d.ensembles[0].members[1].ref = "timeline";  // not a member kind
  expect_invalid(d, "ensembles[0].members[1].ref", "unknown TF or ensemble 'timeline'");
}

// The example.
TEST(Validate, NegativeWeightIsRejectedAtItsPath) {
  Document d = small_document();
  d.ensembles[0].members[2].weight = -1;
  expect_invalid(d, "ensembles[0].members[2].weight", "must be ≥ 0");
  d.ensembles[0].members[2].weight = kInf;
  expect_invalid(d, "ensembles[0].members[2].weight", "must be finite");
  d.ensembles[0].members[2].weight = 0;
  EXPECT_NO_THROW(validate(d));
}

TEST(Validate, EnsembleCyclesAreRejected) {
  Document d = small_document();
  d.ensembles[0].members.push_back({.ref = "f", .weight = 1, .op = Operator::add});
  d.ensembles.push_back({.id = "f",
                         .space = "vg",
                         .name = "",
                         .members = {{.ref = "e", .weight = 1, .op = Operator::add}}});
  expect_invalid(d, "ensembles[1].members[0].ref", "cycle e → f → e");
  d = small_document();
  d.ensembles[0].members[1].ref = "e";
  expect_invalid(d, "ensembles[0].members[1].ref", "cycle e → e");
}

TEST(Validate, NestedEnsemblesWithoutCyclesAreAccepted) {
  Document d = small_document();
  d.ensembles.push_back({.id = "f",
                         .space = "vg",
                         .name = "",
                         .members = {{.ref = "e", .weight = 1, .op = Operator::add},
                                     {.ref = "e", .weight = 1, .op = Operator::add}}});
  d.ensembles.push_back({.id = "g",
                         .space = "value",
                         .name = "",
                         .members = {{.ref = "f", .weight = 1, .op = Operator::add}}});
  EXPECT_NO_THROW(validate(d));  // a diamond e ← f twice, g → f: no cycle
}

TEST(Validate, MemberSpacesMustExtrudeOrReduce) {
  Document d = small_document();
  d.spaces.push_back(
      {.id = "vc", .axes = {axis(Quantity::value, 0, 1, 4), axis(Quantity::cov, 0, 1, 4)}});
  d.tfs.push_back({.id = "c", .space = "vc", .name = "", .body = WidgetSet{}});
  d.ensembles[0].members[2].ref = "c";
  expect_invalid(d, "ensembles[0].members[2].ref",
                 "cannot combine space value-cov into value-gradmag");
  // Reduction (value-gradmag into value) and extrusion (value into value-gradmag) are fine.
  d = small_document();
  d.ensembles.push_back({.id = "r",
                         .space = "value",
                         .name = "",
                         .members = {{.ref = "w", .weight = 1, .op = Operator::add},
                                     {.ref = "e", .weight = 1, .op = Operator::add}}});
  EXPECT_NO_THROW(validate(d));
}

// --- timeline ----------------------------------------------------------------------------

TEST(Validate, TimelineSpaceExistsAndHasKeys) {
  Document d = small_document();
  d.timeline = two_keys();
  d.timeline->space = "v";
  expect_invalid(d, "timeline.space", "unknown space 'v'");
  d.timeline = Timeline{.space = "value", .keys = {}, .curves = {}};
  expect_invalid(d, "timeline.keys", "must have at least 1 key");
}

TEST(Validate, KeyTimesAreFiniteAndStrictlyIncreasing) {
  Document d = small_document();
  d.timeline = two_keys();
  d.timeline->keys[1].time = 0;
  expect_invalid(d, "timeline.keys[1].time", "must be > the previous key's time (0)");
  d.timeline->keys[1].time = kInf;
  expect_invalid(d, "timeline.keys[1].time", "must be finite");
}

TEST(Validate, KeyRefsResolveWithCompatibleSpaces) {
  Document d = small_document();
  d.timeline = two_keys();
  d.timeline->keys[0].ref = "nope";
  expect_invalid(d, "timeline.keys[0].ref", "unknown TF or ensemble 'nope'");
  d = small_document();
  d.spaces.push_back(
      {.id = "vc", .axes = {axis(Quantity::value, 0, 1, 4), axis(Quantity::cov, 0, 1, 4)}});
  d.tfs.push_back({.id = "c", .space = "vc", .name = "", .body = WidgetSet{}});
  d.timeline = two_keys();
  d.timeline->space = "vg";
  d.timeline->keys[1].ref = "c";
  expect_invalid(d, "timeline.keys[1].ref", "cannot combine space value-cov into value-gradmag");
}

TEST(Validate, OneCurveBetweenEachPairOfKeys) {
  Document d = small_document();
  d.timeline = two_keys();
  d.timeline->curves.clear();
  expect_invalid(d, "timeline.curves", "expected 1 curve (one between each pair of keys), got 0");
  d.timeline->keys.pop_back();
  EXPECT_NO_THROW(validate(d));  // one key, no curve
}

TEST(Validate, CurvesValidateAtTheirPath) {
  Document d = small_document();
  d.timeline = two_keys();
  d.timeline->curves[0] = {.kind = TransitionCurve::Kind::monotone,
                           .points = {{0, 0}, {0.6, 0.5}, {0.4, 0.7}, {1, 1}}};
  try {
    validate(d);
    ADD_FAILURE() << "a monotone curve with decreasing x was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field().rfind("timeline.curves[0].points", 0), 0u) << e.what();
  }
  d.timeline->curves[0] = {.kind = TransitionCurve::Kind::hold, .points = {{0, 0}, {1, 1}}};
  expect_invalid(d, "timeline.curves[0].points", "a 'hold' curve has no points");
}

TEST(Validate, RangeMapsValidateAtTheirPath) {
  Document d = small_document();
  d.timeline = two_keys();
  d.timeline->keys[1].range_map = RangeMap{.kind = RangeMap::Kind::piecewise,
                                           .points = {{0, 0}, {0.5, 0.8}, {0.7, 0.6}, {1, 1}}};
  try {
    validate(d);
    ADD_FAILURE() << "a decreasing key range map was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field().rfind("timeline.keys[1].range_map.points", 0), 0u) << e.what();
  }
  d = small_document();
  d.range_map = RangeMap{.kind = RangeMap::Kind::piecewise, .points = {{0, 0}, {0.5, 1.5}, {1, 1}}};
  try {
    validate(d);
    ADD_FAILURE() << "a range map outside [0, 1] was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field().rfind("range_map.points", 0), 0u) << e.what();
  }
  d.range_map = RangeMap{.kind = RangeMap::Kind::identity, .points = {{0, 0}, {1, 1}}};
  expect_invalid(d, "range_map.points", "an identity range map has no points");
}

// --- output ------------------------------------------------------------------------------

TEST(Validate, OutputResolves) {
  Document d = small_document();
  d.output = "x";
  expect_invalid(d, "output", "unknown TF or ensemble 'x'");
  d.output = "";
  expect_invalid(d, "output", "must name a TF, an ensemble or \"timeline\"");
  d.output = "timeline";
  expect_invalid(d, "output", "the document has no timeline");
  d.timeline = two_keys();
  EXPECT_NO_THROW(validate(d));
  d.output = "ramp";
  EXPECT_NO_THROW(validate(d));
}

}  // namespace
}  // namespace volsig::tf
