// SPDX-License-Identifier: MIT
// Editing through JSON Patches with undo/redo, and document files. The random edit
// sequence keeps an oracle: the same edit made directly on the C++ structs, so every
// accepted patch is checked to do what its builder says, every rejected one to change
// nothing, and undo/redo to walk back and forth through exactly those documents.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "document_fixtures.hpp"
#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/tf.hpp"
#include "volsig/tf/document.hpp"

namespace volsig::tf {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Rejected: an Error at `field` and the editor unchanged.
void expect_rejected(Editor& ed, const std::string& patch, const std::string& field) {
  const Document before = ed.document();
  const std::size_t position = ed.position(), edits = ed.edits().size();
  try {
    ed.apply(patch, "bad");
    ADD_FAILURE() << "accepted: " << patch;
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), field) << e.what() << "\npatch: " << patch;
  }
  EXPECT_TRUE(ed.document() == before) << patch;
  EXPECT_EQ(ed.position(), position);
  EXPECT_EQ(ed.edits().size(), edits);
}

Curve1D& ramp(Document& d) { return std::get<Curve1D>(d.tfs[0].body); }
WidgetSet& widgets(Document& d) { return std::get<WidgetSet>(d.tfs[1].body); }

// One random step: either an accepted edit (applied to the editor and to the oracle
// `model`) or an invalid one (which must be rejected at a known path).
class RandomEdits {
 public:
  explicit RandomEdits(unsigned seed) : rng_(seed) {}

  void step(Editor& ed, Document& model) {
    const Document& d = ed.document();
    const std::size_t members = model.ensembles[0].members.size();
    const std::size_t nw = widgets(model).widgets.size();
    const std::size_t no = ramp(model).opacity.size();
    switch (std::uniform_int_distribution<int>(0, 15)(rng_)) {
      case 0: {
        const std::size_t m = pick(members);
        const double w = uniform(0, 2);
        ed.apply(patch::set_weight(d, "e", m, w), "set weight");
        model.ensembles[0].members[m].weight = w;
        break;
      }
      case 1: {
        const std::size_t m = pick(members);
        expect_rejected(ed, patch::set_weight(d, "e", m, -uniform(0.01, 1)),
                        "ensembles[0].members[" + std::to_string(m) + "].weight");
        break;
      }
      case 2: {
        const std::size_t m = pick(members);
        const auto op = static_cast<Operator>(pick(6));
        ed.apply(patch::set_operator(d, "e", m, op), "set operator");
        model.ensembles[0].members[m].op = op;
        break;
      }
      case 3: {
        if (nw >= 6) break;  // keep the document small
        const Widget w = random_widget();
        ed.apply(patch::add_widget(d, "w", w), "add widget");
        widgets(model).widgets.push_back(w);
        break;
      }
      case 4: {
        Widget w = random_widget();
        w.half[1] = -uniform(0, 1);
        expect_rejected(ed, patch::add_widget(d, "w", w),
                        "tfs[1].widgets[" + std::to_string(nw) + "].half[1]");
        break;
      }
      case 5: {
        if (nw == 0) break;
        const std::size_t i = pick(nw);
        ed.apply(patch::remove_widget(d, "w", i), "remove widget");
        widgets(model).widgets.erase(widgets(model).widgets.begin() +
                                     static_cast<std::ptrdiff_t>(i));
        break;
      }
      case 6: {
        if (nw == 0) break;
        const std::size_t i = pick(nw);
        // A 2D space: the third entry is not part of the document and must not leak in.
        const std::array<double, 3> c{uniform(0, 1), uniform(0, 2), uniform(5, 6)};
        ed.apply(patch::move_widget(d, "w", i, c), "move widget");
        widgets(model).widgets[i].centre = {c[0], c[1], 0};
        break;
      }
      case 7: {
        if (no >= 12) break;
        const OpacityPoint p{.x = uniform(-0.5, 1.5), .a = static_cast<float>(uniform(0, 1))};
        ed.apply(patch::add_opacity_point(d, "ramp", p), "add opacity point");
        auto& pts = ramp(model).opacity;
        pts.insert(std::upper_bound(pts.begin(), pts.end(), p.x,
                                    [](double x, const OpacityPoint& q) { return x < q.x; }),
                   p);
        break;
      }
      case 8: {
        // Between its neighbours: stays sorted.
        const std::size_t i = pick(no);
        auto& pts = ramp(model).opacity;
        const double lo = i > 0 ? pts[i - 1].x : -1, hi = i + 1 < no ? pts[i + 1].x : 2;
        const OpacityPoint p{.x = uniform(lo, hi), .a = static_cast<float>(uniform(0, 1))};
        ed.apply(patch::move_opacity_point(d, "ramp", i, p), "move opacity point");
        pts[i] = p;
        break;
      }
      case 9: {
        // Past the next point: unsorted, reported at the next point's x.
        if (no < 2) break;
        const std::size_t i = pick(no - 1);
        const auto& pts = ramp(model).opacity;
        if (pts[i + 1].x == pts[i].x) break;
        const OpacityPoint p{.x = pts[i + 1].x + uniform(0.01, 1), .a = 0.5f};
        expect_rejected(ed, patch::move_opacity_point(d, "ramp", i, p),
                        "tfs[0].opacity[" + std::to_string(i + 1) + "][0]");
        break;
      }
      case 10: {
        if (ramp(model).colour.size() >= 10) break;
        const ColourPoint p{.x = uniform(0, 1), .r = unit(), .g = unit(), .b = unit()};
        ed.apply(patch::add_colour_point(d, "ramp", p), "add colour point");
        auto& pts = ramp(model).colour;
        pts.insert(std::upper_bound(pts.begin(), pts.end(), p.x,
                                    [](double x, const ColourPoint& q) { return x < q.x; }),
                   p);
        break;
      }
      case 11: {
        const std::string name = "name " + std::to_string(rng_() % 1000);
        ed.apply(json::array({{{"op", "replace"}, {"path", "/name"}, {"value", name}}}).dump(),
                 "rename");
        model.name = name;
        break;
      }
      case 12: {
        // Removing an optional member: the document's name becomes "" (undo restores it).
        ed.apply(R"([{"op": "remove", "path": "/tfs/1/name"}])", "unname");
        model.tfs[1].name = "";
        break;
      }
      case 13: {
        const char* nodes[] = {"ramp", "w", "e"};
        const std::string node = nodes[pick(3)];
        ed.apply(patch::set_output(d, node), "set output");
        model.output = node;
        break;
      }
      case 14:
        malformed(ed);
        break;
      default: {
        // Two operations, the second invalid: all or nothing.
        const std::string p =
            json::array({{{"op", "replace"}, {"path", "/name"}, {"value", "half done"}},
                         {{"op", "replace"}, {"path", "/tfs/0/opacity/0/1"}, {"value", 1.5}}})
                .dump();
        expect_rejected(ed, p, "tfs[0].opacity[0][1]");
        break;
      }
    }
  }

 private:
  void malformed(Editor& ed) {
    switch (pick(5)) {
      case 0:
        expect_rejected(ed, R"([{"op": "replace", "path": "/tfs/99/name", "value": "x"}])",
                        "patch[0]");
        break;
      case 1:
        expect_rejected(ed, R"([{"op": "test", "path": "/output", "value": "nope"},
                                {"op": "replace", "path": "/output", "value": "w"}])",
                        "patch[0]");
        break;
      case 2:
        expect_rejected(
            ed,
            R"([{"op": "replace", "path": "/name", "value": "x"}, {"op": "remove", "path": "/nothing"}])",
            "patch[1]");
        break;
      case 3:
        expect_rejected(ed, R"([{"op": "add", "path": "/tfs/0/colur", "value": []}])",
                        "tfs[0].colur");
        break;
      default:
        expect_rejected(ed, R"([{"op": "replace", "path": "/name", )", "patch");
        break;
    }
  }

  std::size_t pick(std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_);
  }
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  float unit() { return static_cast<float>(uniform(0, 1)); }
  Widget random_widget() {
    const auto shape = static_cast<WidgetShape>(pick(4));
    return test::widget(shape, uniform(0, 1), uniform(0, 2), uniform(0.01, 0.5), uniform(0.01, 2),
                        {unit(), unit(), unit(), unit()}, uniform(0, 1));
  }

  std::mt19937 rng_;
};

// A history of `n` random steps; states[k] is the document after k accepted edits.
std::vector<Document> random_history(Editor& ed, int n, unsigned seed) {
  RandomEdits edits(seed);
  Document model = ed.document();
  std::vector<Document> states{model};
  for (int i = 0; i < n; ++i) {
    edits.step(ed, model);
    EXPECT_TRUE(ed.document() == model)
        << "step " << i << ": " << (ed.edits().empty() ? "" : ed.edits().back().forward);
    if (ed.position() == states.size()) states.push_back(model);
    EXPECT_EQ(ed.position() + 1, states.size());
  }
  return states;
}

TEST(Editor, RandomEditsUndoToTheOriginalAndRedoToTheEnd) {
  Editor ed(test::small_document());
  const std::vector<Document> states = random_history(ed, 400, 2024);
  ASSERT_GT(states.size(), 150u);  // most steps are accepted edits
  for (std::size_t k = states.size() - 1; k > 0; --k) {
    ASSERT_TRUE(ed.undo());
    ASSERT_TRUE(ed.document() == states[k - 1]) << "undo to " << k - 1;
  }
  EXPECT_FALSE(ed.undo());
  EXPECT_TRUE(ed.document() == test::small_document());
  for (std::size_t k = 1; k < states.size(); ++k) {
    ASSERT_TRUE(ed.redo());
    ASSERT_TRUE(ed.document() == states[k]) << "redo to " << k;
  }
  EXPECT_FALSE(ed.redo());
}

TEST(Editor, ConstructorValidates) {
  Document d = test::small_document();
  d.ensembles[0].members[2].weight = -1;
  try {
    Editor ed(d);
    ADD_FAILURE() << "an invalid document was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "ensembles[0].members[2].weight");
  }
}

TEST(Editor, ApplyAfterUndoDropsTheRedoTail) {
  Editor ed(test::small_document());
  for (double w : {0.1, 0.2, 0.3, 0.4}) ed.apply(patch::set_weight(ed.document(), "e", 1, w), "w");
  ASSERT_TRUE(ed.undo());
  ASSERT_TRUE(ed.undo());
  EXPECT_TRUE(ed.can_redo());
  ed.apply(patch::set_weight(ed.document(), "e", 0, 0.9), "other");
  EXPECT_EQ(ed.position(), 3u);
  EXPECT_EQ(ed.edits().size(), 3u);
  EXPECT_FALSE(ed.can_redo());
  EXPECT_FALSE(ed.redo());
  EXPECT_EQ(ed.edits().back().label, "other");
  EXPECT_EQ(ed.document().ensembles[0].members[1].weight, 0.2);
  EXPECT_EQ(ed.document().ensembles[0].members[0].weight, 0.9);
}

TEST(Editor, MergedEditsAreOneUndoStep) {
  // A drag: the first edit plain, the rest merged with the same label.
  Editor ed(test::small_document());
  ed.apply(patch::set_weight(ed.document(), "e", 0, 0.7), "before");
  const Document start = ed.document();
  ed.apply(patch::set_weight(ed.document(), "e", 1, 0.1), "drag");
  for (double w : {0.2, 0.3, 0.45}) ed.apply(patch::set_weight(ed.document(), "e", 1, w), "drag", true);
  const Document end = ed.document();
  EXPECT_EQ(end.ensembles[0].members[1].weight, 0.45);
  EXPECT_EQ(ed.edits().size(), 2u);
  ASSERT_TRUE(ed.undo());
  EXPECT_EQ(ed.document(), start);  // the whole drag, in one step
  ASSERT_TRUE(ed.redo());
  EXPECT_EQ(ed.document(), end);
  // Another label, or an edit after an undo, starts a step of its own.
  ed.apply(patch::set_weight(ed.document(), "e", 0, 0.5), "other", true);
  EXPECT_EQ(ed.edits().size(), 3u);
  ASSERT_TRUE(ed.undo());
  ed.apply(patch::set_weight(ed.document(), "e", 0, 0.6), "drag", true);
  EXPECT_EQ(ed.edits().size(), 3u);
  EXPECT_EQ(ed.edits().back().label, "drag");
  ASSERT_TRUE(ed.undo());
  EXPECT_EQ(ed.document(), end);
  // Saved and loaded, the merged history still walks both ways.
  Editor loaded = Editor::load(ed.save());
  ASSERT_TRUE(loaded.undo());
  EXPECT_EQ(loaded.document(), start);
}

TEST(Editor, BuildersRejectUnknownIds) {
  const Document d = test::small_document();
  EXPECT_THROW(patch::set_weight(d, "nope", 0, 1), Error);
  EXPECT_THROW(patch::set_weight(d, "e", 3, 1), Error);         // no member 3
  EXPECT_THROW(patch::add_widget(d, "ramp", Widget{}), Error);  // a curve, not widgets
  EXPECT_THROW(patch::remove_widget(d, "w", 2), Error);
  EXPECT_THROW(patch::move_opacity_point(d, "w", 0, {}), Error);
  EXPECT_THROW(patch::add_colour_point(d, "missing", {}), Error);
  EXPECT_THROW(patch::set_output(d, "timeline"), Error);  // no timeline here
  EXPECT_THROW(patch::set_output(d, "x"), Error);
}

TEST(Editor, SaveAndLoadMidHistoryKeepBothDirections) {
  Editor ed(test::small_document());
  const std::vector<Document> states = random_history(ed, 120, 7);
  const std::size_t n = states.size() - 1, mid = n / 2;
  while (ed.position() > mid) ed.undo();
  Editor back = Editor::load(ed.save(), "tf.json");
  EXPECT_EQ(back.position(), mid);
  EXPECT_EQ(back.edits().size(), n);
  EXPECT_TRUE(back.document() == states[mid]);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(back.edits()[i].label, ed.edits()[i].label);
    EXPECT_EQ(json::parse(back.edits()[i].forward), json::parse(ed.edits()[i].forward));
  }
  while (back.undo()) {
  }
  EXPECT_TRUE(back.document() == states[0]);
  while (back.redo()) {
  }
  EXPECT_TRUE(back.document() == states[n]);
  // A document without history loads with an empty one.
  const Editor plain = Editor::load(serialise_document(test::small_document()));
  EXPECT_EQ(plain.position(), 0u);
  EXPECT_TRUE(plain.edits().empty());
}

json saved_with_two_edits() {
  Editor ed(test::small_document());
  ed.apply(patch::set_weight(ed.document(), "e", 1, 0.7), "a");
  ed.apply(patch::set_weight(ed.document(), "e", 2, 0.1), "b");
  ed.undo();  // position 1 of 2
  return json::parse(ed.save());
}

void expect_load_error(const json& j, const std::string& field) {
  try {
    Editor::load(j.dump(), "tf.json");
    ADD_FAILURE() << "a bad history was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), "tf.json");
    EXPECT_EQ(e.field().rfind(field, 0), 0u) << e.what();
  }
}

TEST(Editor, LoadChecksTheHistory) {
  json j = saved_with_two_edits();
  EXPECT_NO_THROW(Editor::load(j.dump()));
  j["history"]["position"] = 3;
  expect_load_error(j, "history.position");
  j = saved_with_two_edits();
  // An inverse that makes the undone document invalid.
  j["history"]["edits"][0]["inverse"] =
      json::parse(R"([{"op": "replace", "path": "/ensembles/0/members/1/weight", "value": -1}])");
  expect_load_error(j, "history.edits[0].inverse");
  j = saved_with_two_edits();
  j["history"]["edits"][0]["inverse"] = json::parse(R"([{"op": "remove", "path": "/nowhere"}])");
  expect_load_error(j, "history.edits[0].inverse");
  j = saved_with_two_edits();
  // A forward that does not redo what its inverse undid.
  j["history"]["edits"][0]["forward"] =
      json::parse(R"([{"op": "replace", "path": "/ensembles/0/members/1/weight", "value": 0.3}])");
  expect_load_error(j, "history.edits[0].forward");
  j = saved_with_two_edits();
  // The redo tail must apply too.
  j["history"]["edits"][1]["forward"] =
      json::parse(R"([{"op": "replace", "path": "/output", "value": "zz"}])");
  expect_load_error(j, "history.edits[1].forward");
  j = saved_with_two_edits();
  j["history"]["edits"][1]["lable"] = "typo";
  expect_load_error(j, "history.edits[1].lable");
}

// --- files -----------------------------------------------------------------------------

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(DocumentFile, SaveAndLoadRoundTripWithoutTemporaries) {
  volsig::test::TempDir dir;
  Editor ed(test::small_document());
  ed.apply(patch::set_output(ed.document(), "ramp"), "output");
  save_document_file(ed, dir / "tf.json");
  EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"tf.json"});
  const Editor back = load_document_file(dir / "tf.json");
  EXPECT_TRUE(back.document() == ed.document());
  EXPECT_EQ(back.position(), 1u);
  save_document_file(test::rich_document(), dir / "rich.json");
  EXPECT_TRUE(load_document_file(dir / "rich.json").document() == test::rich_document());
  EXPECT_EQ(names_in(dir.path()), (std::vector<std::string>{"rich.json", "tf.json"}));
}

TEST(DocumentFile, FailedSavesLeaveTheOldFile) {
  volsig::test::TempDir dir;
  const fs::path target = dir / "tf.json";
  save_document_file(test::small_document(), target);
  const std::string before = volsig::test::read_text(target);
  Document bad = test::small_document();
  bad.output = "nowhere";
  try {
    save_document_file(bad, target);
    ADD_FAILURE() << "an invalid document was saved";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), target.string());
    EXPECT_EQ(e.field(), "output");
  }
  EXPECT_EQ(volsig::test::read_text(target), before);
  // A rename that fails (the target is a non-empty folder): the temporary is removed.
  fs::create_directory(dir / "busy.json");
  volsig::test::write_text(dir / "busy.json" / "keep", "x");
  EXPECT_THROW(save_document_file(test::small_document(), dir / "busy.json"), Error);
  EXPECT_EQ(names_in(dir.path()), (std::vector<std::string>{"busy.json", "tf.json"}));
  EXPECT_EQ(volsig::test::read_text(dir / "busy.json" / "keep"), "x");
}

TEST(DocumentFile, MissingTooLargeAndTruncatedFilesGiveClearErrors) {
  volsig::test::TempDir dir;
  try {
    load_document_file(dir / "absent.json");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), (dir / "absent.json").string());
    EXPECT_EQ(e.detail(), "no such file");
  }
  // 256 MiB + 1 byte, sparse: refused from its size alone.
  const fs::path big = dir / "big.json";
  volsig::test::write_text(big, "{");
  fs::resize_file(big, (std::uintmax_t{256} << 20) + 1);
  try {
    load_document_file(big);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), big.string());
    EXPECT_NE(e.detail().find("268435457 bytes"), std::string::npos) << e.what();
    EXPECT_NE(e.detail().find("256 MiB"), std::string::npos) << e.what();
  }
  const std::string text = serialise_document(test::small_document());
  volsig::test::write_text(dir / "cut.json", text.substr(0, text.size() - 20));
  try {
    load_document_file(dir / "cut.json");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), (dir / "cut.json").string());
    EXPECT_NE(e.detail().find("not valid JSON"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace volsig::tf
