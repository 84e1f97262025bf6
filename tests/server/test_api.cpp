// SPDX-License-Identifier: MIT
// docs/SERVER.md "HTTP API": the registry, the state and its default document,
// histograms against the library's, renders, document operations with undo and redo,
// the estimator, presets, the ParaView export, and opening the mesh.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "server/histogram_wire.hpp"
#include "server/png_decode.hpp"
#include "server/server_fixture.hpp"
#include "volsig/registry.hpp"
#include "volsig/statistics.hpp"
#include "volsig/tf.hpp"

namespace volsig::test {
namespace {

Json render_request(int width, int height, const std::string& quality = "full",
                    const std::string& format = "png") {
  return {{"camera", {{"azimuth", 30}, {"elevation", 20}, {"zoom", 1}, {"pan", {0, 0}},
                      {"width", width}, {"height", height}, {"orthographic", false}}},
          {"quality", quality}, {"format", format}, {"shading", true}, {"step_length", 0.5},
          {"node", ""}, {"step", 0}};
}

class ServerApi : public ServerTest {
 protected:
  // A full PNG frame of the current document; checks the answer's type and frame header
  // (all but "type", which RenderIsAPngOfTheRequestedSize checks on its own).
  std::string render_png(int width = 96, int height = 64) const {
    HttpResponse r = http().post("/api/render", render_request(width, height));
    EXPECT_EQ(r.status, 200) << r.body.substr(0, 300) << r.transport_error;
    EXPECT_EQ(r.header("content-type"), "image/png");
    const Json frame = Json::parse(r.header("x-volsig-frame"), nullptr, false);
    EXPECT_TRUE(frame.is_object()) << "X-Volsig-Frame: " << r.header("x-volsig-frame");
    if (frame.is_object()) {
      EXPECT_EQ(frame.value("quality", ""), "full");
      EXPECT_EQ(frame.value("format", ""), "png");
      EXPECT_EQ(frame.value("width", 0), width);
      EXPECT_EQ(frame.value("height", 0), height);
      EXPECT_EQ(frame.value("revision", -1), get_json("/api/document").value("revision", -2));
    }
    return r.body;
  }
  Json add_widget(double opacity = 0.9) const {
    const Json doc = get_json("/api/document")["document"];
    const std::size_t w = tf_index(doc, "widgets");
    return document_op({{"op", "patch"},
                        {"patch", {{{"op", "add"}, {"path", "/tfs/" + std::to_string(w) + "/widgets/-"},
                                    {"value", middle_widget(doc, opacity)}}}},
                        {"label", "add widget"}});
  }
  Dataset grid() const { return io::read(root() / kGridFile); }
};

TEST_F(ServerApi, MethodsAreTheRegistry) {
  EXPECT_EQ(get_json("/api/methods"), Json::parse(registry::to_json()));
}

TEST_F(ServerApi, StateHasTheDefaultDocument) {
  const Json state = get_json("/api/state");
  for (const char* key : {"dataset", "datasets", "document", "revision", "can_undo", "can_redo",
                          "estimator", "info"})
    EXPECT_TRUE(state.contains(key)) << key << " missing in " << state.dump().substr(0, 400);
  EXPECT_FALSE(state.value("can_undo", true));
  EXPECT_FALSE(state.value("can_redo", true));
  const Json& j = state.at("document");
  const tf::Document doc = tf::parse_document(j.dump());

  const Dataset data = grid();
  const double lo = data.steps[0].stats.min, hi = data.steps[0].stats.max;
  // |∇f| to its 99.5th percentile, f'' from the 0.5th to the 99.5th, default estimator.
  auto second_axis = [&](Quantity q, double p_lo) {
    stats::HistogramRequest r;
    r.x = Quantity::value;
    r.y = q;
    r.bins_x = 16;
    r.bins_y = 16;
    r.range_y = {.kind = hist::RangeSpec::Kind::percentile, .a = p_lo, .b = 99.5};
    return stats::compute_histogram(data, r).histogram.axes[1];
  };

  const tf::Space* value = doc.find_space("value");
  const tf::Space* vg = doc.find_space("value-gradmag");
  const tf::Space* vd = doc.find_space("value-d2");
  ASSERT_TRUE(value && vg && vd) << j.dump().substr(0, 600);
  ASSERT_EQ(value->kind(), "value");
  EXPECT_EQ(value->axes[0].bins, 256);
  EXPECT_EQ(value->axes[0].min, lo);
  EXPECT_EQ(value->axes[0].max, hi);
  ASSERT_EQ(vg->kind(), "value-gradmag");
  EXPECT_EQ(vg->axes[0], value->axes[0]);
  EXPECT_EQ(vg->axes[1].bins, 128);
  const hist::Axis g = second_axis(Quantity::gradmag, 0);
  EXPECT_DOUBLE_EQ(vg->axes[1].min, g.min);
  EXPECT_DOUBLE_EQ(vg->axes[1].max, g.max);
  ASSERT_EQ(vd->kind(), "value-d2");
  EXPECT_EQ(vd->axes[0], value->axes[0]);
  EXPECT_EQ(vd->axes[1].bins, 128);
  const hist::Axis d = second_axis(Quantity::d2, 0.5);
  EXPECT_DOUBLE_EQ(vd->axes[1].min, d.min);
  EXPECT_DOUBLE_EQ(vd->axes[1].max, d.max);

  // curve: viridis, opacity 0 throughout.
  const tf::TransferFunction* curve = doc.find_tf("curve");
  ASSERT_TRUE(curve);
  EXPECT_EQ(curve->space, "value");
  const auto* c = std::get_if<tf::Curve1D>(&curve->body);
  ASSERT_TRUE(c) << "curve is not a curve";
  tf::Curve1D viridis;
  tf::apply_preset(viridis, "viridis", lo, hi);
  EXPECT_EQ(c->colour, viridis.colour);
  for (int i = 0; i <= 20; ++i) EXPECT_EQ(c->at(lo + (hi - lo) * i / 20).a, 0.0f) << i;

  // widgets: a Kniss triangle; widgets-d2 empty.
  const tf::TransferFunction* widgets = doc.find_tf("widgets");
  ASSERT_TRUE(widgets);
  EXPECT_EQ(widgets->space, "value-gradmag");
  const auto* set = std::get_if<tf::WidgetSet>(&widgets->body);
  ASSERT_TRUE(set) << "widgets is not a widget set";
  ASSERT_EQ(set->widgets.size(), 1u);
  EXPECT_EQ(set->widgets[0].shape, tf::WidgetShape::triangle);
  // As `tf new` places it: up to the top of the |∇f| axis, so that it meets the
  // boundary's arc where it peaks (mid-value): the default document shows the boundary.
  const tf::WidgetSet expected = std::get<tf::WidgetSet>(tf::new_document(*vg).tfs.front().body);
  EXPECT_EQ(*set, expected);
  const double apex[2] = {0.5 * (vg->axes[0].min + vg->axes[0].max), 0.9 * vg->axes[1].max};
  EXPECT_GT(set->widgets[0].at(apex, 2).a, 0.0f) << "the triangle misses the arc's top";
  const tf::TransferFunction* d2 = doc.find_tf("widgets-d2");
  ASSERT_TRUE(d2);
  EXPECT_EQ(d2->space, "value-d2");
  const auto* d2set = std::get_if<tf::WidgetSet>(&d2->body);
  ASSERT_TRUE(d2set) << "widgets-d2 is not a widget set";
  EXPECT_TRUE(d2set->widgets.empty());
  const tf::Ensemble* design = doc.find_ensemble("design");
  ASSERT_TRUE(design);
  EXPECT_EQ(design->space, "value-gradmag");
  ASSERT_EQ(design->members.size(), 2u);
  EXPECT_EQ(design->members[0].ref, "curve");
  EXPECT_EQ(design->members[1].ref, "widgets");
  EXPECT_EQ(design->members[1].op, tf::Operator::add);
  EXPECT_EQ(doc.output, "design");

  EXPECT_EQ(get_json("/api/document")["document"], j) << "/api/document and /api/state agree";
}

TEST_F(ServerApi, InfoIsVolsigInfo) {
  RunResult cli = run_cli({"info", "--json", (root() / kGridFile).string()});
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  Json expected = Json::parse(cli.out);
  Json info = get_json("/api/info");
  expected.erase("file");
  info.erase("file");
  EXPECT_EQ(info, expected);
  EXPECT_EQ(get_json("/api/state")["info"].is_object(), true);
}

TEST_F(ServerApi, DatasetsListsTheReadableFiles) {
  write_text(root() / "notes.txt", "not data\n");
  const Json list = get_json("/api/datasets");
  ASSERT_TRUE(list.is_array());
  std::map<std::string, std::string> kinds;
  for (const Json& d : list) kinds[d.at("path").get<std::string>()] = d.at("kind").get<std::string>();
  EXPECT_EQ(kinds[kGridFile], "grid") << list.dump();
  EXPECT_EQ(kinds[kMeshFile], "mesh") << list.dump();
  EXPECT_EQ(kinds.count("notes.txt"), 0u) << list.dump();
}

TEST_F(ServerApi, HistogramsEqualTheLibrarys) {
  const Dataset data = grid();
  struct Case {
    Json request;
    stats::HistogramRequest library;
  };
  using RS = hist::RangeSpec;
  std::vector<Case> cases;
  {
    stats::HistogramRequest r;
    r.x = Quantity::value;
    r.y = Quantity::gradmag;
    r.bins_x = 64;
    r.bins_y = 32;
    cases.push_back({{{"quantities", {"value", "gradmag"}}, {"bins", {64, 32}}}, r});
    r.range_y = {.kind = RS::Kind::given, .a = 0, .b = 2.5};
    cases.push_back({{{"quantities", {"value", "gradmag"}}, {"bins", {64, 32}},
                      {"ranges", {nullptr, {0, 2.5}}}}, r});
    r.range_y = {.kind = RS::Kind::percentile, .a = 0, .b = 99.5};
    cases.push_back({{{"quantities", {"value", "gradmag"}}, {"bins", {64, 32}},
                      {"ranges", {nullptr, {0, 2.5}}}, {"percentile", {nullptr, {0, 99.5}}}}, r});
  }
  {
    stats::HistogramRequest r;
    r.x = Quantity::value;
    r.y.reset();
    r.bins_x = 100;
    cases.push_back({{{"quantities", {"value"}}, {"bins", {100}}}, r});
    r.range_x = {.kind = RS::Kind::given, .a = 0.25, .b = 0.75};
    cases.push_back({{{"quantities", {"value"}}, {"bins", {100}}, {"ranges", {{0.25, 0.75}}}}, r});
  }
  {
    stats::HistogramRequest r;
    r.x = Quantity::value;
    r.y = Quantity::d2;
    r.bins_x = 40;
    r.bins_y = 24;
    cases.push_back({{{"quantities", {"value", "d2"}}, {"bins", {40, 24}}}, r});
    r.y = Quantity::gradmag;
    r.z = Quantity::d2;
    r.bins_z = 8;
    cases.push_back({{{"quantities", {"value", "gradmag", "d2"}}, {"bins", {40, 24, 8}}}, r});
  }
  for (const Case& c : cases) {
    SCOPED_TRACE(c.request.dump());
    HttpResponse r = http().post("/api/histogram", c.request);
    ASSERT_EQ(r.status, 200) << r.body.substr(0, 300) << r.transport_error;
    const WireHistogram w = decode_histogram(r.body);
    const stats::HistogramResult expected = stats::compute_histogram(data, c.library);
    expect_same_histogram(w, expected.histogram);
    // The estimator used: prewitt on a grid when an axis needs ∇f, none otherwise.
    EXPECT_EQ(w.header.value("gradient", "?"), expected.gradient) << w.header.dump();
    EXPECT_EQ(expected.gradient, c.library.y ? "prewitt" : "");
  }
}

TEST_F(ServerApi, DefaultDocumentShowsTheBoundary) {
  // A new user's first picture: the default triangle meets the sphere's boundary arc.
  EXPECT_FALSE(uniform(decode_png(render_png(96, 64)))) << "the default document renders nothing";
}

TEST_F(ServerApi, RenderIsAPngOfTheRequestedSize) {
  // A widget over the boundary arc, so that the picture must show the sphere.
  add_widget();
  const DecodedImage image = decode_png(render_png(96, 64));
  EXPECT_EQ(image.width, 96);
  EXPECT_EQ(image.height, 64);
  EXPECT_FALSE(uniform(image)) << "a widget over the boundary arc shows the sphere";
  HttpResponse r = http().post("/api/render", render_request(96, 64));
  EXPECT_EQ(Json::parse(r.header("x-volsig-frame"), nullptr, false).value("type", ""), "frame")
      << "X-Volsig-Frame: " << r.header("x-volsig-frame") << " (docs/SERVER.md: the frame header)";
  // The same request again: the same bytes (the renderer is deterministic).
  EXPECT_EQ(render_png(96, 64), render_png(96, 64));

  HttpResponse jpeg = http().post("/api/render", render_request(80, 48, "preview", "jpeg"));
  ASSERT_EQ(jpeg.status, 200) << jpeg.body.substr(0, 300);
  EXPECT_EQ(jpeg.header("content-type"), "image/jpeg");
  ASSERT_GE(jpeg.body.size(), 3u);
  EXPECT_EQ(jpeg.body.substr(0, 3), std::string("\xFF\xD8\xFF", 3));
  const Json frame = Json::parse(jpeg.header("x-volsig-frame"), nullptr, false);
  EXPECT_EQ(frame.value("quality", ""), "preview") << jpeg.header("x-volsig-frame");
  // A preview without a format is JPEG (docs/SERVER.md).
  Json preview = render_request(80, 48, "preview");
  preview.erase("format");
  EXPECT_EQ(http().post("/api/render", preview).header("content-type"), "image/jpeg");
}

TEST_F(ServerApi, PatchUndoRedo) {
  const Json d0 = get_json("/api/document");
  const std::int64_t r0 = d0.at("revision").get<std::int64_t>();
  const std::size_t w = tf_index(d0["document"], "widgets");
  const std::size_t widgets0 = d0["document"]["tfs"][w]["widgets"].size();
  const Json d1 = add_widget();
  EXPECT_EQ(d1.value("revision", -1), r0 + 1);
  EXPECT_TRUE(d1.value("can_undo", false));
  EXPECT_FALSE(d1.value("can_redo", true));
  EXPECT_EQ(d1.value("undo_label", ""), "add widget");
  ASSERT_EQ(d1["document"]["tfs"][w]["widgets"].size(), widgets0 + 1);
  EXPECT_NE(d1["document"], d0["document"]);

  const Json undone = document_op({{"op", "undo"}});
  EXPECT_EQ(undone.value("revision", -1), r0 + 2);
  EXPECT_EQ(undone["document"], d0["document"]) << "undo gives back the earlier document exactly";
  EXPECT_TRUE(undone.value("can_redo", false));
  EXPECT_EQ(undone.value("redo_label", ""), "add widget");
  EXPECT_EQ(get_json("/api/document")["document"], d0["document"]);

  const Json redone = document_op({{"op", "redo"}});
  EXPECT_EQ(redone.value("revision", -1), r0 + 3);
  EXPECT_EQ(redone["document"], d1["document"]);
  EXPECT_FALSE(redone.value("can_redo", true));
}

TEST_F(ServerApi, EditChangesTheImageAndUndoGivesItBackExactly) {
  const std::string before = render_png();
  add_widget();
  const std::string edited = render_png();
  EXPECT_GT(differing_pixels(decode_png(before), decode_png(edited)), 0u)
      << "a widget over the boundary arc changes the picture";
  document_op({{"op", "undo"}});
  EXPECT_EQ(render_png(), before) << "undo gives back the earlier frame byte for byte";
  document_op({{"op", "redo"}});
  EXPECT_EQ(render_png(), edited);
}

TEST_F(ServerApi, ReplacePresetOutputAndAutoBoundary) {
  const Json d0 = get_json("/api/document");
  Json renamed = d0["document"];
  renamed["name"] = "replaced";
  const Json replaced = document_op({{"op", "replace"}, {"document", renamed}, {"label", "load"}});
  EXPECT_EQ(replaced["document"]["name"], "replaced");
  EXPECT_TRUE(replaced.value("can_undo", false)) << "replace keeps the history";
  EXPECT_EQ(document_op({{"op", "undo"}})["document"], d0["document"]);

  // A colour map replaces the curve's colour points only.
  const Json inferno = document_op({{"op", "preset"}, {"name", "inferno"}, {"tf", "curve"}});
  const tf::Document doc = tf::parse_document(inferno["document"].dump());
  const tf::Space& space = doc.space_of("curve");
  tf::Curve1D expected = std::get<tf::Curve1D>(tf::parse_document(d0["document"].dump()).find_tf("curve")->body);
  const auto opacity = expected.opacity;
  tf::apply_preset(expected, "inferno", space.axes[0].min, space.axes[0].max);
  const auto& got = std::get<tf::Curve1D>(doc.find_tf("curve")->body);
  EXPECT_EQ(got.colour, expected.colour);
  EXPECT_EQ(got.opacity, opacity);

  EXPECT_EQ(document_op({{"op", "output"}, {"node", "curve"}})["document"]["output"], "curve");
  HttpResponse bad = http().post("/api/document", Json{{"op", "output"}, {"node", "nothing"}});
  EXPECT_EQ(bad.status, 400) << bad.body;

  const Json boundary = document_op({{"op", "auto-boundary"}, {"emphasis", "tent:1"}, {"dims", 1},
                                     {"colour", "cool-warm"}, {"min_gradient", 0.2}});
  const tf::Document bdoc = tf::parse_document(boundary["document"].dump());
  EXPECT_TRUE(bdoc.find_tf("boundary")) << boundary["document"].dump().substr(0, 400);
  EXPECT_EQ(bdoc.output, "boundary");
  const std::int64_t before_undo = boundary.value("revision", -1);
  const Json back = document_op({{"op", "undo"}});
  EXPECT_EQ(back.value("revision", -1), before_undo + 1);
  EXPECT_FALSE(tf::parse_document(back["document"].dump()).find_tf("boundary"))
      << "auto-boundary is one undoable edit";
}

TEST_F(ServerApi, DocumentFileIsTheEditorsSave) {
  add_widget();
  HttpResponse file = http().get("/api/document/file");
  ASSERT_EQ(file.status, 200) << file.body.substr(0, 300);
  const fs::path saved = root() / "download.tf.json";
  write_text(saved, file.body);
  const tf::Editor editor = tf::load_document_file(saved);
  EXPECT_EQ(Json::parse(tf::serialise_document(editor.document())),
            get_json("/api/document")["document"]);
  EXPECT_TRUE(editor.can_undo());
}

TEST_F(ServerApi, EstimatorChangesTheHistogram) {
  const Json answer = post_json("/api/estimator", {{"gradient", "central"}});
  ASSERT_TRUE(answer.contains("estimator")) << answer.dump();
  EXPECT_EQ(answer["estimator"].value("gradient", ""), "central") << answer.dump();
  // Absent members keep their value.
  EXPECT_EQ(post_json("/api/estimator", {{"smooth", 0}})["estimator"].value("gradient", ""), "central");
  HttpResponse r = http().post("/api/histogram", Json{{"quantities", {"value", "gradmag"}}, {"bins", {64, 32}}});
  ASSERT_EQ(r.status, 200);
  stats::HistogramRequest lib;
  lib.bins_x = 64;
  lib.bins_y = 32;
  lib.estimator.gradient = deriv::Gradient::central;
  const WireHistogram w = decode_histogram(r.body);
  expect_same_histogram(w, stats::compute_histogram(grid(), lib).histogram);
  EXPECT_EQ(w.header.value("gradient", ""), "central");

  HttpResponse bad = http().post("/api/estimator", Json{{"gradient", "nonsense"}});
  EXPECT_EQ(bad.status, 400) << bad.body;
  EXPECT_EQ(bad.error_field(), "gradient") << bad.body;
}

TEST_F(ServerApi, PresetsListThumbnailAndSave) {
  const Json list = get_json("/api/presets");
  ASSERT_TRUE(list.is_array());
  bool viridis = false;
  for (const Json& p : list)
    if (p.value("name", "") == "viridis") viridis = p.value("kind", "") == "colour";
  EXPECT_TRUE(viridis) << list.dump();
  HttpResponse thumb = http().get("/api/presets/thumbnail?name=viridis");
  ASSERT_EQ(thumb.status, 200);
  const DecodedImage strip = decode_png(thumb.body);
  EXPECT_EQ(strip.width, 128);
  EXPECT_EQ(strip.height, 24);
  EXPECT_FALSE(uniform(strip));
  EXPECT_EQ(http().get("/api/presets/thumbnail?name=no-such-preset").status / 100, 4);

  post_json("/api/presets", {{"name", "my preset"}});
  bool saved = false;
  for (const Json& p : get_json("/api/presets"))
    if (p.value("name", "") == "my preset") saved = p.value("kind", "") == "saved";
  EXPECT_TRUE(saved);
}

TEST_F(ServerApi, ParaViewExportImports) {
  HttpResponse r = http().get("/api/export/paraview?node=curve");
  ASSERT_EQ(r.status, 200) << r.body.substr(0, 300);
  const tf::Document imported = tf::import_paraview_preset(r.body, "export.json");
  ASSERT_EQ(imported.tfs.size(), 1u);
  const auto& got = std::get<tf::Curve1D>(imported.tfs[0].body);
  const tf::Document doc = tf::parse_document(get_json("/api/document")["document"].dump());
  const auto& curve = std::get<tf::Curve1D>(doc.find_tf("curve")->body);
  const tf::Space& space = doc.space_of("curve");
  for (int i = 0; i <= 10; ++i) {
    const double x = space.axes[0].min + (space.axes[0].max - space.axes[0].min) * i / 10;
    const tf::Rgba a = curve.at(x), b = got.at(x);
    EXPECT_NEAR(a.r, b.r, 1e-5) << x;
    EXPECT_NEAR(a.g, b.g, 1e-5) << x;
    EXPECT_NEAR(a.b, b.b, 1e-5) << x;
    EXPECT_NEAR(a.a, b.a, 1e-5) << x;
  }
  // ParaView holds 1D maps only.
  HttpResponse two_d = http().get("/api/export/paraview?node=widgets");
  EXPECT_EQ(two_d.status, 400) << two_d.body.substr(0, 300);
  EXPECT_EQ(http().get("/api/export/paraview?node=nothing").status / 100, 4);
  expect_alive();
}

TEST_F(ServerApi, OpensTheMesh) {
  const Json state = post_json("/api/open", {{"path", kMeshFile}});
  ASSERT_TRUE(state.contains("document")) << state.dump().substr(0, 300);
  EXPECT_NE(state["dataset"].dump().find(kMeshFile), std::string::npos) << state["dataset"].dump();
  EXPECT_FALSE(state.value("can_undo", true)) << "a new default document";
  const tf::Document doc = tf::parse_document(state["document"].dump());
  EXPECT_EQ(doc.output, "design");

  HttpResponse r = http().post("/api/histogram", Json{{"quantities", {"value", "gradmag"}}, {"bins", {48, 24}}});
  ASSERT_EQ(r.status, 200);
  stats::HistogramRequest lib;
  lib.bins_x = 48;
  lib.bins_y = 24;
  const WireHistogram w = decode_histogram(r.body);
  expect_same_histogram(w, stats::compute_histogram(io::read(root() / kMeshFile), lib).histogram);
  EXPECT_EQ(w.header.value("gradient", ""), "knn-wls");

  const std::string before = render_png();
  add_widget();
  const std::string edited = render_png();
  EXPECT_FALSE(uniform(decode_png(edited))) << "a widget over the boundary arc shows the sphere";
  EXPECT_NE(edited, before);
  document_op({{"op", "undo"}});
  EXPECT_EQ(render_png(), before);

  // Back to the grid: its document is as it was.
  const Json grid_state = post_json("/api/open", {{"path", kGridFile}});
  EXPECT_NE(grid_state["dataset"].dump().find(kGridFile), std::string::npos);
}

// The page offers a DICOM folder and an OpenFOAM case as one dataset each (not their
// slices, not their time folders) and opens them as volsig reads them.
TEST_F(ServerApi, OffersAndOpensDicomFoldersAndOpenFoamCases) {
  VOLSIG_REQUIRE_SHARED_DATA();
  VOLSIG_REQUIRE_PYTHON_VTK();
  if (run({"/usr/bin/python3", "-c", "import pydicom"}).exit_code != 0)
    GTEST_SKIP() << "python3-pydicom is absent";
  io::write(synth::sphere_grid({}, 12), root() / "small.vti");
  const RunResult w = run({"/usr/bin/python3", (volsig::test::source_dir() / "scripts" / "volume-to-dicom").string(),
                           (root() / "small.vti").string(), (root() / "ct").string(), "--shuffle", "5"});
  ASSERT_EQ(w.exit_code, 0) << w.err;
  fs::create_directories(root() / "flange");
  fs::copy(shared_data() / "openfoam_flange", root() / "flange", fs::copy_options::recursive);
  // The shared files are read-only: the copies must be removable with the data root.
  for (const auto& e : fs::recursive_directory_iterator(root() / "flange"))
    fs::permissions(e.path(), fs::perms::owner_write, fs::perm_options::add);
  fs::permissions(root() / "flange", fs::perms::owner_write, fs::perm_options::add);
  fs::remove(root() / "flange" / "flange.foam");  // the folder stands for the case itself

  std::map<std::string, std::string> kinds;
  for (const Json& d : get_json("/api/datasets")) kinds[d.at("path").get<std::string>()] = d.at("kind").get<std::string>();
  EXPECT_EQ(kinds["ct"], "grid") << "a DICOM series is a volume";
  EXPECT_EQ(kinds["flange"], "series") << "an OpenFOAM case is a mesh over time";
  EXPECT_EQ(kinds.count("flange/EnSight/flange.case"), 1u) << "the EnSight export inside the case";
  for (const auto& [path, kind] : kinds)
    EXPECT_EQ(path.find(".dcm"), std::string::npos) << "a DICOM slice offered alone: " << path;

  for (const char* path : {"ct", "flange"}) {
    SCOPED_TRACE(path);
    const Json state = post_json("/api/open", {{"path", path}});
    const RunResult cli = run_cli({"info", "--json", (root() / path).string()});
    ASSERT_EQ(cli.exit_code, 0) << cli.err;
    Json expected = Json::parse(cli.out);
    Json info = state.at("info");
    expected.erase("file");
    info.erase("file");
    EXPECT_EQ(info, expected);
  }
  expect_alive();
}

}  // namespace
}  // namespace volsig::test
