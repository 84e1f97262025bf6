// SPDX-License-Identifier: MIT
// TF documents as JSON (docs/TF_FORMAT.md): parse ∘ serialise is the identity on a document
// with every member kind; a hand-written text keeps every value (checked against the
// literals in the text and, member by member, by an independent JSON parse); defaults;
// strict reading with JSON-path errors.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <functional>
#include <string>
#include <vector>

#include "document_fixtures.hpp"
#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/tf.hpp"
#include "volsig/tf/document.hpp"

namespace volsig::tf {
namespace {

using nlohmann::json;  // std::map objects: comparisons ignore member order

// A hand-written document (every member explicit, members in an order of its own,
// integers where the writer prints doubles).
const char* const kHandWritten = R"({
  "version": 1, "schema": "volsig-tf", "name": "hand",
  "spaces": [
    {"axes": [{"quantity": "value", "min": -1, "max": 3.5, "bins": 100}], "id": "value"},
    {"id": "vg", "axes": [{"quantity": "value", "min": 0, "max": 1, "bins": 4},
                          {"quantity": "gradmag", "min": 0, "max": 2, "bins": 2}]}
  ],
  "tfs": [
    {"id": "ramp", "space": "value", "name": "Ramp", "kind": "curve",
     "colour": [[-1, 0, 0.25, 1], [0.5, 0.3, 0.6, 0.9], [3.5, 1, 1, 0]],
     "opacity": [[-1, 0], [0.5, 0.75], [0.5, 0.1], [3.5, 1]]},
    {"id": "w", "space": "vg", "name": "", "kind": "widgets",
     "widgets": [{"shape": "triangle", "centre": [0.5, 0], "half": [0.1, 2.0],
                  "colour": [1, 0.5, 0], "opacity": 0.8, "softness": 0.25},
                 {"shape": "gaussian", "centre": [0.2, 1.5], "half": [0.05, 0.3],
                  "colour": [0, 0.2, 0.4], "opacity": 1, "softness": 0}]},
    {"id": "s", "space": "vg", "name": "", "kind": "sampled",
     "values": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1, 0, 0.5,
                0, 0, 0, 0, 1, 1, 1, 1, 0.25, 0.5, 0.75, 1, 0.125, 0.375, 0.625, 0.875,
                0.3, 0.3, 0.3, 0.3]}
  ],
  "ensembles": [{"id": "e", "space": "vg", "name": "mix",
                 "members": [{"ref": "ramp", "weight": 1, "op": "add"},
                             {"weight": 0.5, "ref": "w", "op": "and"},
                             {"ref": "s", "weight": 2, "op": "xor"}]}],
  "timeline": {"space": "value",
               "keys": [{"time": 0, "ref": "ramp"},
                        {"time": 10, "ref": "e", "range_map": {"kind": "piecewise", "points": [[0, 0], [0.5, 0.8], [1, 1]]}}],
               "curves": [{"kind": "monotone", "points": [[0, 0], [0.25, 0.5], [1, 1]]}]},
  "range_map": {"kind": "equalize", "points": [[0, 0], [0.1, 0.5], [1, 1]]},
  "output": "e"
})";

// What the text says, written out by hand.
Document hand_written_expected() {
  Document d;
  d.name = "hand";
  d.spaces = {
      {.id = "value", .axes = {test::axis(Quantity::value, -1, 3.5, 100)}},
      {.id = "vg",
       .axes = {test::axis(Quantity::value, 0, 1, 4), test::axis(Quantity::gradmag, 0, 2, 2)}}};
  Curve1D ramp{
      .colour = {{.x = -1, .r = 0, .g = 0.25f, .b = 1},
                 {.x = 0.5, .r = 0.3f, .g = 0.6f, .b = 0.9f},
                 {.x = 3.5, .r = 1, .g = 1, .b = 0}},
      .opacity = {
          {.x = -1, .a = 0}, {.x = 0.5, .a = 0.75f}, {.x = 0.5, .a = 0.1f}, {.x = 3.5, .a = 1}}};
  WidgetSet w{
      .widgets = {test::widget(WidgetShape::triangle, 0.5, 0, 0.1, 2, {1, 0.5f, 0, 0.8f}, 0.25),
                  test::widget(WidgetShape::gaussian, 0.2, 1.5, 0.05, 0.3, {0, 0.2f, 0.4f, 1}, 0)}};
  SampledTF s{.values = {{0.1f, 0.2f, 0.3f, 0.4f},
                         {0.5f, 0.6f, 0.7f, 0.8f},
                         {0.9f, 1, 0, 0.5f},
                         {0, 0, 0, 0},
                         {1, 1, 1, 1},
                         {0.25f, 0.5f, 0.75f, 1},
                         {0.125f, 0.375f, 0.625f, 0.875f},
                         {0.3f, 0.3f, 0.3f, 0.3f}}};
  d.tfs = {{.id = "ramp", .space = "value", .name = "Ramp", .body = ramp},
           {.id = "w", .space = "vg", .name = "", .body = w},
           {.id = "s", .space = "vg", .name = "", .body = s}};
  d.ensembles = {{.id = "e",
                  .space = "vg",
                  .name = "mix",
                  .members = {{.ref = "ramp", .weight = 1, .op = Operator::add},
                              {.ref = "w", .weight = 0.5, .op = Operator::and_},
                              {.ref = "s", .weight = 2, .op = Operator::xor_}}}};
  d.timeline = Timeline{.space = "value",
                        .keys = {{.time = 0, .ref = "ramp", .range_map = std::nullopt},
                                 {.time = 10,
                                  .ref = "e",
                                  .range_map = RangeMap{.kind = RangeMap::Kind::piecewise,
                                                        .points = {{0, 0}, {0.5, 0.8}, {1, 1}}}}},
                        .curves = {{.kind = TransitionCurve::Kind::monotone,
                                    .points = {{0, 0}, {0.25, 0.5}, {1, 1}}}}};
  d.range_map = RangeMap{.kind = RangeMap::Kind::equalize, .points = {{0, 0}, {0.1, 0.5}, {1, 1}}};
  d.output = "e";
  return d;
}

void expect_parse_error(const std::string& text, const std::string& field,
                        const std::string& says) {
  try {
    parse_document(text, "tf.json");
    ADD_FAILURE() << "accepted; expected an error at " << field;
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), "tf.json");
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(e.detail().find(says), std::string::npos)
        << "message: " << e.what() << "\nwanted: " << says;
  }
}

// The small fixture's JSON, with one edit made through nlohmann.
template <typename F>
std::string small_json_with(F edit) {
  json j = json::parse(serialise_document(test::small_document()));
  edit(j);
  return j.dump();
}

TEST(DocumentJson, ParseOfSerialiseIsTheIdentity) {
  const Document d = test::rich_document();
  const std::string text = serialise_document(d);
  const Document back = parse_document(text);
  EXPECT_TRUE(back == d);
  // And the text is stable: writing the parsed document again gives the same bytes.
  EXPECT_EQ(serialise_document(back), text);
}

TEST(DocumentJson, HandWrittenTextKeepsEveryValue) {
  const Document d = parse_document(kHandWritten);
  EXPECT_TRUE(d == hand_written_expected());
  // Unused widget axes take the documented values.
  const auto& w = std::get<WidgetSet>(d.tfs[1].body).widgets[1];
  EXPECT_EQ(w.centre[2], 0);
  EXPECT_EQ(w.half[2], 1);
  // Writing it back gives the same JSON values, member by member (independent parse).
  EXPECT_EQ(json::parse(serialise_document(d)), json::parse(kHandWritten));
}

TEST(DocumentJson, WritesEveryMemberInTheDocumentedOrder) {
  const std::string text = serialise_document(parse_document(kHandWritten));
  const char* order[] = {"\"schema\"",    "\"version\"",  "\"name\"",      "\"spaces\"", "\"tfs\"",
                         "\"ensembles\"", "\"timeline\"", "\"range_map\"", "\"output\""};
  std::size_t last = 0;
  for (const char* key : order) {
    const std::size_t at = text.find(std::string("\n  ") + key);  // top level: 2-space indent
    ASSERT_NE(at, std::string::npos) << key;
    EXPECT_GT(at, last) << key;
    last = at;
  }
  EXPECT_EQ(text.rfind("{\n  \"schema\": \"volsig-tf\",\n  \"version\": 1,", 0), 0u)
      << text.substr(0, 80);
}

TEST(DocumentJson, FloatsAreWrittenAsShortFloats) {
  Document d = test::small_document();
  std::get<Curve1D>(d.tfs[0].body).opacity[1].a = 0.1f;
  const std::string text = serialise_document(d);
  EXPECT_NE(text.find("[0.5, 0.1]"), std::string::npos) << text;
  EXPECT_EQ(text.find("0.10000000149011612"), std::string::npos);
  // A double keeps all its digits: 1/3 is not a float.
  d.ensembles[0].members[1].weight = 1.0 / 3;
  EXPECT_NE(serialise_document(d).find("0.3333333333333333"), std::string::npos);
}

TEST(DocumentJson, ShortArraysStayOnOneLineAndSampledValuesGoFourToALine) {
  const std::string text = serialise_document(test::rich_document());
  EXPECT_NE(text.find("\"centre\": [0.4, 0.5, -0.25],"), std::string::npos);
  // Entry 0 of the sampled TF is (0/11, 1 − 0/11, 0.5, 0).
  EXPECT_NE(text.find("\"values\": [\n        0.0, 1.0, 0.5, 0.0,\n"), std::string::npos)
      << text.substr(text.find("\"values\""), 120);
}

TEST(DocumentJson, OptionalMembersTakeTheirDefaults) {
  const std::string text = small_json_with([](json& j) {
    j.erase("name");
    j["tfs"][0].erase("name");
    j["ensembles"][0].erase("name");
    j["ensembles"][0]["members"][0].erase("op");      // first member: no op
    j["ensembles"][0]["members"][1].erase("weight");  // weight 1
    j["ensembles"][0]["members"][2].erase("op");      // op add
    j["tfs"][1]["widgets"][0].erase("softness");      // 0.5
  });
  const Document d = parse_document(text);
  EXPECT_EQ(d.name, "");
  EXPECT_EQ(d.tfs[0].name, "");
  EXPECT_EQ(d.ensembles[0].members[0].op, Operator::add);
  EXPECT_EQ(d.ensembles[0].members[1].weight, 1);
  EXPECT_EQ(d.ensembles[0].members[1].op, Operator::and_);
  EXPECT_EQ(d.ensembles[0].members[2].op, Operator::add);
  EXPECT_EQ(std::get<WidgetSet>(d.tfs[1].body).widgets[0].softness, 0.5);
  EXPECT_FALSE(d.timeline.has_value());
  EXPECT_FALSE(d.range_map.has_value());
  // The writer puts the defaults in explicitly.
  const json back = json::parse(serialise_document(d));
  EXPECT_EQ(back["name"], "");
  EXPECT_EQ(back["ensembles"][0]["members"][0]["op"], "add");
  EXPECT_EQ(back["ensembles"][0]["members"][1]["weight"], 1);
  EXPECT_EQ(back["tfs"][1]["widgets"][0]["softness"], 0.5);
}

TEST(DocumentJson, FirstMemberOperatorIsKeptWhenPresent) {
  const std::string text =
      small_json_with([](json& j) { j["ensembles"][0]["members"][0]["op"] = "xor"; });
  EXPECT_EQ(parse_document(text).ensembles[0].members[0].op, Operator::xor_);
}

TEST(DocumentJson, HistoryIsIgnoredByParseDocument) {
  const std::string text = small_json_with([](json& j) {
    j["history"] = {{"edits", "not even an array"}};
  });
  EXPECT_TRUE(parse_document(text) == test::small_document());
}

TEST(DocumentJson, UnknownMembersAreErrors) {
  const std::string typo = small_json_with([](json& j) {
    j["tfs"][0]["colur"] = j["tfs"][0]["colour"];
    j["tfs"][0].erase("colour");
  });
  try {
    parse_document(typo, "tf.json");
    ADD_FAILURE() << "a typo passed";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "tf.json: tfs[0].colur: unknown member");
  }
  expect_parse_error(small_json_with([](json& j) { j["outptu"] = "e"; }), "outptu",
                     "unknown member");
  expect_parse_error(small_json_with([](json& j) {
                       j["tfs"][1]["widgets"][1]["color"] = {1, 1, 1};
                     }),
                     "tfs[1].widgets[1].color", "unknown member");
  expect_parse_error(
      small_json_with([](json& j) { j["ensembles"][0]["members"][2]["wieght"] = 1; }),
      "ensembles[0].members[2].wieght", "unknown member");
  expect_parse_error(small_json_with([](json& j) { j["spaces"][1]["axes"][1]["range"] = 1; }),
                     "spaces[1].axes[1].range", "unknown member");
  // Kind-dependent members: a curve has no widgets, a linear curve no points.
  expect_parse_error(small_json_with([](json& j) { j["tfs"][0]["widgets"] = json::array(); }),
                     "tfs[0].widgets", "unknown member");
  expect_parse_error(
      small_json_with([](json& j) {
        j["timeline"] = {{"space", "value"},
                         {"keys", {{{"time", 0}, {"ref", "ramp"}}, {{"time", 1}, {"ref", "ramp"}}}},
                         {"curves", {{{"kind", "linear"}, {"points", {{0, 0}, {1, 1}}}}}}};
      }),
      "timeline.curves[0].points", "unknown member");
  expect_parse_error(small_json_with([](json& j) {
                       j["range_map"] = {{"kind", "identity"}, {"points", json::array()}};
                     }),
                     "range_map.points", "unknown member");
}

TEST(DocumentJson, SchemaAndVersionAreChecked) {
  expect_parse_error(small_json_with([](json& j) { j["schema"] = "volsig-study"; }), "schema",
                     "expected \"volsig-tf\", got \"volsig-study\"");
  expect_parse_error(small_json_with([](json& j) { j.erase("schema"); }), "schema", "missing");
  try {
    parse_document(small_json_with([](json& j) { j["version"] = 2; }), "tf.json");
    ADD_FAILURE() << "version 2 accepted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "tf.json: version: 2 is newer than this volsig (1)");
  }
  expect_parse_error(small_json_with([](json& j) { j["version"] = 0; }), "version",
                     "expected 1, got 0");
  expect_parse_error(small_json_with([](json& j) { j["version"] = "1"; }), "version",
                     "expected an integer");
}

TEST(DocumentJson, MissingMembersAndWrongTypesNameTheirPath) {
  expect_parse_error(small_json_with([](json& j) { j["tfs"][0].erase("space"); }), "tfs[0].space",
                     "missing");
  expect_parse_error(small_json_with([](json& j) { j.erase("output"); }), "output", "missing");
  expect_parse_error(small_json_with([](json& j) { j["tfs"][1]["widgets"][0]["half"][1] = "2"; }),
                     "tfs[1].widgets[0].half[1]", "expected a number");
  expect_parse_error(small_json_with([](json& j) {
                       j["tfs"][1]["widgets"][0]["centre"] = {0.5, 0, 0};
                     }),
                     "tfs[1].widgets[0].centre", "expected 2 numbers (one per axis of the space)");
  expect_parse_error(small_json_with([](json& j) {
                       j["tfs"][0]["colour"][1] = {1, 1, 1};
                     }),
                     "tfs[0].colour[1]", "expected [x, r, g, b]");
  expect_parse_error(small_json_with([](json& j) { j["spaces"][0]["axes"][0]["bins"] = 2.5; }),
                     "spaces[0].axes[0].bins", "expected an integer");
  expect_parse_error(small_json_with([](json& j) { j["spaces"] = json::object(); }), "spaces",
                     "expected an array");
  expect_parse_error(small_json_with([](json& j) { j["ensembles"][0]["members"][0] = "ramp"; }),
                     "ensembles[0].members[0]", "expected an object");
  expect_parse_error(small_json_with([](json& j) { j["tfs"][0]["name"] = 3; }), "tfs[0].name",
                     "expected a string");
}

TEST(DocumentJson, NamesAreCheckedAgainstTheirChoices) {
  expect_parse_error(small_json_with([](json& j) { j["tfs"][1]["widgets"][0]["shape"] = "star"; }),
                     "tfs[1].widgets[0].shape",
                     "unknown widget shape 'star' (triangle, rectangle, ellipse, gaussian)");
  expect_parse_error(
      small_json_with([](json& j) { j["ensembles"][0]["members"][1]["op"] = "nand"; }),
      "ensembles[0].members[1].op",
      "unknown operator 'nand' (add, and, xor, subtract, max, multiply)");
  expect_parse_error(
      small_json_with([](json& j) { j["spaces"][1]["axes"][1]["quantity"] = "grad"; }),
      "spaces[1].axes[1].quantity", "unknown quantity 'grad' (value, gradmag, d2, cov)");
  // time is a histogram quantity (the time histogram's rows), never a TF space's.
  expect_parse_error(
      small_json_with([](json& j) { j["spaces"][1]["axes"][1]["quantity"] = "time"; }),
      "spaces[1].axes[1].quantity", "unknown quantity 'time' (value, gradmag, d2, cov)");
  expect_parse_error(small_json_with([](json& j) { j["tfs"][0]["kind"] = "spline"; }),
                     "tfs[0].kind", "unknown TF kind 'spline'");
  expect_parse_error(small_json_with([](json& j) { j["tfs"][1]["space"] = "vg2"; }), "tfs[1].space",
                     "unknown space 'vg2'");
}

// The issue's example, through the file format: the CLI prints e.what().
TEST(DocumentJson, ValidationErrorsCarryTheFileAndPath) {
  try {
    parse_document(small_json_with([](json& j) { j["ensembles"][0]["members"][2]["weight"] = -1; }),
                   "tf.json");
    ADD_FAILURE() << "a negative weight was accepted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "tf.json: ensembles[0].members[2].weight: must be ≥ 0");
  }
}

TEST(DocumentJson, BrokenJsonNamesTheFile) {
  const std::string text = serialise_document(test::small_document());
  try {
    parse_document(text.substr(0, text.size() / 2), "cut.json");
    ADD_FAILURE() << "truncated JSON accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), "cut.json");
    EXPECT_NE(e.detail().find("not valid JSON"), std::string::npos) << e.what();
    EXPECT_NE(e.detail().find("line"), std::string::npos) << e.what();  // nlohmann's position
  }
  expect_parse_error("[1, 2]", "document", "expected an object");
}

TEST(DocumentJson, DeepNestingIsRefusedBeforeParsing) {
  // A document nests 6 levels; 100,000 is an attack, refused before a parser builds it.
  const std::string deep = "{\"schema\": " + std::string(100000, '[') + std::string(100000, ']') + "}";
  for (const auto& parse : std::vector<std::function<void()>>{
           [&] { parse_document(deep, "deep.json"); }, [&] { Editor::load(deep, "deep.json"); },
           [&] { import_paraview_preset(deep, "deep.json", ""); }}) {
    try {
      parse();
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.file(), "deep.json");
      EXPECT_NE(e.detail().find("nests deeper than 64"), std::string::npos) << e.what();
    }
  }
}

// docs/TF_FORMAT.md's complete example is a valid document with a valid history.
TEST(DocumentJson, TheDocumentedExampleLoads) {
  const std::string md =
      volsig::test::read_text(volsig::test::source_dir() / "docs" / "TF_FORMAT.md");
  const std::size_t section = md.find("## Complete example");
  ASSERT_NE(section, std::string::npos);
  const std::size_t begin = md.find("```json\n", section);
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = md.find("```", begin + 8);
  const std::string text = md.substr(begin + 8, end - begin - 8);
  const Document d = parse_document(text, "TF_FORMAT.md");
  EXPECT_EQ(d.output, "mix");
  EXPECT_EQ(std::get<WidgetSet>(d.tfs[1].body).widgets[1].softness, 0.5);  // the default
  EXPECT_EQ(d.ensembles[0].members[1].weight, 0.5);
  Editor ed = Editor::load(text, "TF_FORMAT.md");
  EXPECT_EQ(ed.position(), 0u);
  ASSERT_TRUE(ed.redo());
  EXPECT_EQ(ed.document().ensembles[0].members[1].weight, 0.25);
  ASSERT_TRUE(ed.undo());
  EXPECT_TRUE(ed.document() == d);
}

}  // namespace
}  // namespace volsig::tf
