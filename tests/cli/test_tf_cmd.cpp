// SPDX-License-Identifier: MIT
// `volsig tf …` end to end: every command on the blurred sphere, with the baked
// tables checked against values derived by hand from METHODS.md §7, and on real data.
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "support/test_support.hpp"
#include "volsig/tf/picture.hpp"

namespace volsig {
namespace {

using nlohmann::json;
using test::run_cli;
using test::TempDir;

class TfCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const auto r = run_cli({"synth", "sphere", "--grid", "40", "-o", sphere(), "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string sphere() { return (*dir_ / "sphere.nrrd").string(); }
  static std::string path(const std::string& name) { return (*dir_ / name).string(); }

  static void ok(const std::vector<std::string>& args) {
    std::vector<std::string> a = args;
    a.push_back("-q");
    const auto r = run_cli(a);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static tf::Table bake(const std::string& doc, std::vector<std::string> extra = {}) {
    const std::string out = path("bake-" + std::to_string(counter_++) + ".nrrd");
    std::vector<std::string> a{"tf", "bake", doc, "-o", out};
    a.insert(a.end(), extra.begin(), extra.end());
    ok(a);
    return tf::read_table_nrrd(out);
  }
  // A grey ramp over [0, 1] (tf new's default) and a constant opaque red.
  static std::string ramp() {
    const std::string p = path("ramp.json");
    if (!std::filesystem::exists(p)) ok({"tf", "new", "--space", "value", "-o", p});
    return p;
  }
  static std::string red() {
    const std::string p = path("red.json");
    if (!std::filesystem::exists(p)) {
      ok({"tf", "new", "--space", "value", "-o", p});
      ok({"tf", "edit", p, "--label", "constant red", "--patch",
          R"([{"op":"replace","path":"/tfs/0/colour","value":[[0,1,0,0],[1,1,0,0]]},
              {"op":"replace","path":"/tfs/0/opacity","value":[[0,1],[1,1]]}])"});
    }
    return p;
  }

  static TempDir* dir_;
  static int counter_;
};
TempDir* TfCommand::dir_ = nullptr;
int TfCommand::counter_ = 0;

constexpr double kEps = 1e-5;

TEST_F(TfCommand, NewRampBakesToTheRampAtEntryCentres) {
  const std::string doc = path("ramp2.json");
  ok({"tf", "new", "--space", "value", "--range-x", "0:2", "-o", doc});
  const tf::Table t = bake(doc, {"--size", "8"});
  ASSERT_EQ(t.size(0), 8);
  for (int i = 0; i < 8; ++i) {
    const double x = (i + 0.5) / 8.0;  // the entry centre over [0, 2], normalised
    EXPECT_NEAR(t.at(i).r, x, kEps);
    EXPECT_NEAR(t.at(i).a, x, kEps);
  }
}

TEST_F(TfCommand, CombineAndWithWeightsIsMethodsFormula) {
  const std::string doc = path("and.json");
  ok({"tf", "combine", ramp(), red(), "--op", "and", "--weights", "1,0.5", "-o", doc});
  const tf::Table t = bake(doc, {"--size", "10"});
  for (int i = 0; i < 10; ++i) {
    const double x = (i + 0.5) / 10.0;
    // ramp: c = (x, x, x), α = x; red × 0.5: c = (0.5, 0, 0), α = 0.5. AND: max colour, min α.
    EXPECT_NEAR(t.at(i).r, std::max(x, 0.5), kEps) << i;
    EXPECT_NEAR(t.at(i).g, x, kEps) << i;
    EXPECT_NEAR(t.at(i).a, std::min(x, 0.5), kEps) << i;
  }
}

TEST_F(TfCommand, KeyframeEaseInOutBlendsTables) {
  const std::string doc = path("timeline.json");
  ok({"tf", "keyframe", "--key", "0:" + ramp(), "--key", "10:" + red(), "--curve", "ease-in-out", "-o", doc});
  const auto at = [&](double time) { return bake(doc, {"--size", "4", "--time", std::to_string(time)}); };
  const tf::Table t0 = at(0), t25 = at(2.5), t5 = at(5), t20 = at(20);
  const double w25 = 3 * 0.25 * 0.25 - 2 * 0.25 * 0.25 * 0.25;  // 3s² − 2s³
  for (int i = 0; i < 4; ++i) {
    const double x = (i + 0.5) / 4.0;
    EXPECT_NEAR(t0.at(i).r, x, kEps);
    EXPECT_NEAR(t5.at(i).r, 0.5 * x + 0.5, kEps);
    EXPECT_NEAR(t5.at(i).g, 0.5 * x, kEps);
    EXPECT_NEAR(t25.at(i).a, (1 - w25) * x + w25, kEps);
    EXPECT_NEAR(t20.at(i).r, 1.0, kEps);  // after the last key: the last key's table
    EXPECT_NEAR(t20.at(i).g, 0.0, kEps);
  }
}

TEST_F(TfCommand, AutomaticTfPeaksAtTheSphereBoundaryValue) {
  const std::string doc = path("auto.json");
  const auto r = run_cli({"tf", "auto", sphere(), "--emphasis", "tent:1", "-o", doc, "--json", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(json::parse(r.out).at("sigma").get<double>(), 0.0);
  const tf::Table t = bake(doc, {"--size", "100"});
  const double lo = t.axes[0].min, hi = t.axes[0].max;
  int best = 0;
  for (int i = 0; i < 100; ++i)
    if (t.at(i).a > t.at(best).a) best = i;
  const double v = lo + (best + 0.5) * (hi - lo) / 100;
  EXPECT_NEAR(v, 0.5, 0.05) << "opacity peak at value " << v;
  // Away from the boundary value the emphasis falls off on both sides.
  EXPECT_LT(t.at(15).a, 0.8 * t.at(best).a);
  EXPECT_LT(t.at(85).a, 0.8 * t.at(best).a);
}

TEST_F(TfCommand, ReductionAsksForTheHistogramThenUsesIt) {
  const std::string widget = path("widget.json"), doc = path("reduced.json");
  ok({"tf", "new", "--space", "value-gradmag", "--from", sphere(), "--bins", "64x64", "-o", widget});
  ok({"tf", "combine", ramp(), widget, "--op", "max", "--space", "value", "-o", doc});
  const auto fail = run_cli({"tf", "bake", doc, "-o", path("r.nrrd"), "-q"});
  EXPECT_EQ(fail.exit_code, 2);
  EXPECT_NE(fail.err.find("--histogram-of"), std::string::npos) << fail.err;
  EXPECT_FALSE(std::filesystem::exists(path("r.nrrd")));
  const tf::Table t = bake(doc, {"--histogram-of", sphere(), "--size", "64"});
  // max(ramp, reduced widget) ≥ the ramp everywhere.
  for (int i = 0; i < 64; ++i) EXPECT_GE(t.at(i).a + kEps, (i + 0.5) / 64.0);
}

TEST_F(TfCommand, PlotsOverTheHistogram) {
  const std::string widget = path("widget-plot.json");
  ok({"tf", "new", "--space", "value-gradmag", "--from", sphere(), "--bins", "64x64", "-o", widget});
  for (const auto& [doc, name] : std::vector<std::pair<std::string, std::string>>{
           {ramp(), "p1.png"}, {widget, "p2.png"}}) {
    ok({"tf", "plot", doc, "--over", sphere(), "-o", path(name)});
    const std::string png = test::read_text(path(name));
    ASSERT_GT(png.size(), 8u);
    EXPECT_EQ(png.substr(1, 3), "PNG");
  }
  const std::string timeline = path("timeline-plot.json");
  ok({"tf", "keyframe", "--key", "0:" + ramp(), "--key", "1:" + red(), "-o", timeline});
  ok({"tf", "plot", timeline, "-o", path("p3.png")});
  EXPECT_TRUE(std::filesystem::exists(path("p3.png")));
}

TEST_F(TfCommand, ParaviewExportImportRoundTrip) {
  const std::string preset = path("preset.json"), back = path("back.json");
  ok({"tf", "export", ramp(), "--paraview", "--name", "volsig ramp", "-o", preset});
  const json j = json::parse(test::read_text(preset));
  ASSERT_TRUE(j.is_array());
  EXPECT_EQ(j[0].at("Name"), "volsig ramp");
  EXPECT_EQ(j[0].at("RGBPoints").size() % 4, 0u);
  EXPECT_EQ(j[0].at("Points").size() % 4, 0u);
  ok({"tf", "import", preset, "-o", back});
  const tf::Table a = bake(ramp(), {"--size", "16"}), b = bake(back, {"--size", "16"});
  for (int i = 0; i < 16; ++i) {
    EXPECT_NEAR(a.at(i).r, b.at(i).r, kEps);
    EXPECT_NEAR(a.at(i).a, b.at(i).a, kEps);
  }
}

TEST_F(TfCommand, PresetsAreListed) {
  const auto r = run_cli({"tf", "presets", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::set<std::string> names;
  for (const auto& p : json::parse(r.out)) names.insert(p.at("name").get<std::string>());
  for (const char* n : {"viridis", "inferno", "cool-warm", "grey", "ct-bone", "ct-soft-tissue"})
    EXPECT_TRUE(names.count(n)) << n;
}

TEST_F(TfCommand, BadDocumentNamesFileAndJsonPath) {
  const std::string doc = path("bad.json");
  ok({"tf", "combine", ramp(), red(), "-o", doc});
  json j = json::parse(test::read_text(doc));
  j["ensembles"][0]["members"][1]["weight"] = -1;
  test::write_text(doc, j.dump());
  const auto r = run_cli({"tf", "bake", doc, "-o", path("bad.nrrd"), "-q"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ensembles[0].members[1].weight"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("bad.nrrd")));
}

TEST_F(TfCommand, EditUndoRedoThroughTheFile) {
  const std::string doc = path("edit.json");
  ok({"tf", "combine", ramp(), red(), "--op", "add", "--weights", "1,0", "-o", doc});
  const tf::Table before = bake(doc, {"--size", "4"});
  ok({"tf", "edit", doc, "--label", "weight", "--patch",
      R"([{"op":"replace","path":"/ensembles/0/members/1/weight","value":0.25}])"});
  const tf::Table edited = bake(doc, {"--size", "4"});
  ok({"tf", "edit", doc, "--undo", "1"});
  const tf::Table undone = bake(doc, {"--size", "4"});
  ok({"tf", "edit", doc, "--redo", "1"});
  const tf::Table redone = bake(doc, {"--size", "4"});
  for (int i = 0; i < 4; ++i) {
    const double x = (i + 0.5) / 4.0;
    EXPECT_NEAR(before.at(i).a, x, kEps);
    EXPECT_NEAR(edited.at(i).a, std::min(1.0, x + 0.25), kEps);  // ADD, clamped
    EXPECT_NEAR(edited.at(i).r, std::min(1.0, x + 0.25), kEps);
    EXPECT_NEAR(undone.at(i).a, before.at(i).a, kEps);
    EXPECT_NEAR(redone.at(i).a, edited.at(i).a, kEps);
  }
  // An edit that breaks the document is refused and changes nothing.
  const auto r = run_cli({"tf", "edit", doc, "--patch",
                          R"([{"op":"replace","path":"/ensembles/0/members/1/weight","value":-3}])", "-q"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("weight"), std::string::npos) << r.err;
  EXPECT_NEAR(bake(doc, {"--size", "4"}).at(0).a, edited.at(0).a, kEps);
}

TEST_F(TfCommand, RangeMapPointsAreValidatedAndApplied) {
  const std::string doc = path("mapped.json");
  const auto bad = run_cli({"tf", "range-map", ramp(), "--points", "0:0,0.5:0.9,0.4:1,1:1", "-o", doc, "-q"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(doc));
  ok({"tf", "range-map", ramp(), "--points", "0:0,0.5:0.8,1:1", "-o", doc});
  const tf::Table t = bake(doc, {"--size", "10"});
  for (int i = 0; i < 10; ++i) {
    const double x = (i + 0.5) / 10.0;
    const double y = x <= 0.5 ? 1.6 * x : 0.8 + (x - 0.5) * 0.4;  // through (0,0), (0.5,0.8), (1,1)
    EXPECT_NEAR(t.at(i).a, y, kEps) << i;  // the ramp evaluated at the mapped value
  }
}

TEST_F(TfCommand, BakesPngTables) {
  const std::string widget = path("widget-png.json");
  ok({"tf", "new", "--space", "value-gradmag", "--from", sphere(), "--bins", "32x32", "-o", widget});
  ok({"tf", "bake", widget, "--size", "64x32", "-o", path("lut.png")});
  const std::string png = test::read_text(path("lut.png"));
  ASSERT_GT(png.size(), 24u);
  // IHDR: width and height big-endian at bytes 16–23.
  const auto be32 = [&](int o) {
    return (static_cast<unsigned char>(png[o]) << 24) | (static_cast<unsigned char>(png[o + 1]) << 16) |
           (static_cast<unsigned char>(png[o + 2]) << 8) | static_cast<unsigned char>(png[o + 3]);
  };
  EXPECT_EQ(be32(16), 64);
  EXPECT_EQ(be32(20), 32);
}

// Real data: a CT head (grid) and the LOX-post tetrahedral mesh.
TEST_F(TfCommand, RealDataGridAndMesh) {
  VOLSIG_REQUIRE_SHARED_DATA();
  const std::string head = (test::shared_data() / "headsq" / "quarter.nhdr").string();
  const std::string post = (test::shared_data() / "loxpost_tets" / "post.vtk").string();
  for (const auto& [file, name] : std::vector<std::pair<std::string, std::string>>{{head, "head"}, {post, "post"}}) {
    const std::string a = path(name + "-auto.json"), n = path(name + "-new.json"), c = path(name + "-c.json");
    ok({"tf", "auto", file, "--bins", "128x128x32", "-o", a});
    ok({"tf", "new", "--space", "value-gradmag", "--from", file, "--bins", "128x128", "-o", n});
    ok({"tf", "plot", a, "--over", file, "-o", path(name + "-auto.png")});
    ok({"tf", "plot", n, "--over", file, "-o", path(name + "-new.png")});
    ok({"tf", "combine", a, n, "--op", "and", "--space", "value-gradmag", "-o", c});
    const tf::Table t = bake(c, {"--size", "64x64"});
    EXPECT_EQ(t.size(0), 64);
    EXPECT_EQ(t.size(1), 64);
    ok({"tf", "export", a, "--paraview", "-o", path(name + "-preset.json")});
  }
}

}  // namespace
}  // namespace volsig
