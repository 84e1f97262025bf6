// SPDX-License-Identifier: MIT
// The designer's arcs and simplification buttons over HTTP: "auto-arcs" adds the blurred
// sphere's one boundary (from 0 to 1, so its widget's apex at the middle value) as an
// undoable edit, and none in noise; POST /api/simplify writes a smaller valid mesh under the data root, refusing grids
// and paths it must not write.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "server/server_fixture.hpp"
#include "volsig/io.hpp"
#include "volsig/synth.hpp"
#include "volsig/tf.hpp"

namespace volsig::test {
namespace {

using ServerArcsSimplify = ServerTest;

TEST_F(ServerArcsSimplify, AutoArcsAddsTheSpheresBoundary) {
  // The sphere of the arcs' own test (128³, b = 0.2: docs/ARCS.md), one boundary.
  synth::BlurredSphere sphere;
  sphere.width = 0.2;
  io::write(synth::sphere_grid(sphere, 128), root() / "wide.nrrd");
  post_json("/api/open", {{"path", "wide.nrrd"}});
  const Json before = get_json("/api/document");
  const Json found = document_op({{"op", "auto-arcs"}});
  const tf::Document doc = tf::parse_document(found["document"].dump());
  EXPECT_EQ(doc.output, "arcs") << found["document"].dump().substr(0, 400);
  const tf::TransferFunction* arc = doc.find_tf("arc-1");
  ASSERT_NE(arc, nullptr);
  EXPECT_EQ(doc.find_tf("arc-2"), nullptr) << "the sphere has one boundary";
  const auto& widgets = std::get<tf::WidgetSet>(arc->body).widgets;
  ASSERT_EQ(widgets.size(), 1u);
  EXPECT_NEAR(widgets[0].centre[0], 0.5, 0.05);  // (v1 + v2) / 2 with v1 = 0, v2 = 1
  EXPECT_EQ(document_op({{"op", "undo"}})["document"], before["document"]) << "one undoable edit";
  // Where there are none (one material: the same value everywhere): an error.
  Dataset flat = synth::sphere_grid(sphere, 32);
  flat.steps[0].values = std::vector<float>(flat.sample_count(), 0.25f);
  update_stats(flat.steps[0]);
  io::write(flat, root() / "flat.nrrd");
  post_json("/api/open", {{"path", "flat.nrrd"}});
  HttpResponse none = http().post("/api/document", Json{{"op", "auto-arcs"}});
  EXPECT_EQ(none.status, 400) << none.body;
  EXPECT_EQ(none.json().value("field", ""), "arcs");
}

TEST_F(ServerArcsSimplify, SimplifyWritesASmallerMeshUnderTheRoot) {
  // The grid first: not a mesh.
  HttpResponse grid = http().post("/api/simplify", Json{{"target", 0.3}, {"path", "small.vtu"}});
  EXPECT_EQ(grid.status, 400) << grid.body;
  EXPECT_EQ(grid.json().value("field", ""), "dataset");
  post_json("/api/open", {{"path", kMeshFile}});
  const Json r = post_json("/api/simplify", {{"target", 0.3}, {"path", "small.vtu"}});
  const auto before = r.value("tets_before", std::size_t{0}), after = r.value("tets_after", std::size_t{0});
  EXPECT_GT(after, 0u);
  EXPECT_LE(after, static_cast<std::size_t>(0.3 * static_cast<double>(before)) + 1) << r.dump();
  const Dataset small = io::read(root() / "small.vtu");
  EXPECT_EQ(small.mesh().tets.size(), after);
  for (const Tet& t : small.mesh().tets) EXPECT_NE(signed_volume(small.mesh(), t), 0.0);
  bool listed = false;
  for (const Json& d : get_json("/api/datasets")) listed = listed || d.value("path", "") == "small.vtu";
  EXPECT_TRUE(listed);
  for (const auto& [body, field] : {std::pair{Json{{"target", 0.3}, {"path", "../out.vtu"}}, "path"},
                                    {Json{{"target", 0.3}, {"path", "out.nrrd"}}, "path"},
                                    {Json{{"target", 1.5}, {"path", "out.vtu"}}, "target"},
                                    {Json{{"target", 0.3}}, "path"}}) {
    HttpResponse bad = http().post("/api/simplify", body);
    EXPECT_EQ(bad.status, 400) << body.dump() << ": " << bad.body;
    EXPECT_EQ(bad.json().value("field", ""), field) << body.dump();
  }
  EXPECT_FALSE(std::filesystem::exists(root() / "out.vtu"));
}

}  // namespace
}  // namespace volsig::test
