// SPDX-License-Identifier: MIT
// docs/SERVER.md "Autosave": every change is written with its undo history to
// DATA_ROOT/.volsig/documents/<dataset path>.tf.json before it is acknowledged, and a new
// server on the same data root restores the document and its history.
#include <gtest/gtest.h>

#include <string>

#include "server/server_fixture.hpp"
#include "volsig/tf.hpp"

namespace volsig::test {
namespace {

class ServerAutosave : public ServerTest {
 protected:
  Json patch(const Json& ops, const std::string& label) const {
    return document_op({{"op", "patch"}, {"patch", ops}, {"label", label}});
  }
  Json add_widget_and_set_opacity() const {
    const Json doc = get_json("/api/document")["document"];
    const std::string w = "/tfs/" + std::to_string(tf_index(doc, "widgets"));
    patch({{{"op", "add"}, {"path", w + "/widgets/-"}, {"value", middle_widget(doc)}}}, "add widget");
    return patch({{{"op", "replace"}, {"path", w + "/widgets/0/opacity"}, {"value", 0.25}}}, "opacity");
  }
  fs::path autosave(const std::string& dataset) const {
    return root() / ".volsig" / "documents" / (dataset + ".tf.json");
  }
};

TEST_F(ServerAutosave, RestartRestoresTheDocumentAndItsHistory) {
  const Json d0 = get_json("/api/document");
  const Json d1 = document_op({{"op", "patch"},
                               {"patch", {{{"op", "replace"}, {"path", "/name"}, {"value", "first"}}}},
                               {"label", "rename"}});
  const Json d2 = add_widget_and_set_opacity();
  ASSERT_TRUE(d2.value("can_undo", false));

  // Written before the answer came: the file holds the document and all three edits.
  ASSERT_TRUE(fs::exists(autosave(kGridFile))) << autosave(kGridFile);
  const tf::Editor saved = tf::load_document_file(autosave(kGridFile));
  EXPECT_EQ(Json::parse(tf::serialise_document(saved.document())), d2["document"]);
  EXPECT_EQ(saved.position(), 3u);
  // No temporary file is left beside it.
  for (const auto& e : fs::directory_iterator(autosave(kGridFile).parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();

  restart();
  const Json restored = get_json("/api/document");
  EXPECT_EQ(restored["document"], d2["document"]);
  EXPECT_TRUE(restored.value("can_undo", false));
  EXPECT_FALSE(restored.value("can_redo", true));
  EXPECT_EQ(restored.value("undo_label", ""), "opacity");
  EXPECT_EQ(get_json("/api/state")["document"], d2["document"]);

  document_op({{"op", "undo"}});
  const Json back = document_op({{"op", "undo"}});
  EXPECT_EQ(back["document"], d1["document"]);
  const Json first = document_op({{"op", "undo"}});
  EXPECT_EQ(first["document"], d0["document"]);
  EXPECT_FALSE(first.value("can_undo", true));

  // An undone state is what the next server finds, with its redo tail.
  restart();
  const Json again = get_json("/api/document");
  EXPECT_EQ(again["document"], d0["document"]);
  EXPECT_TRUE(again.value("can_redo", false));
  EXPECT_EQ(document_op({{"op", "redo"}})["document"], d1["document"]);
}

TEST_F(ServerAutosave, EachDatasetKeepsItsOwnDocument) {
  const Json grid_doc = add_widget_and_set_opacity();
  post_json("/api/open", {{"path", kMeshFile}});
  const Json mesh_default = get_json("/api/document");
  EXPECT_FALSE(mesh_default.value("can_undo", true)) << "the mesh starts with a default document";
  const Json mesh_doc = document_op(
      {{"op", "patch"}, {"patch", {{{"op", "replace"}, {"path", "/name"}, {"value", "mesh"}}}}, {"label", "rename"}});
  EXPECT_TRUE(fs::exists(autosave(kMeshFile))) << autosave(kMeshFile);

  // Opening the grid again restores its document; opening the mesh restores the mesh's.
  EXPECT_EQ(post_json("/api/open", {{"path", kGridFile}})["document"], grid_doc["document"]);
  EXPECT_EQ(post_json("/api/open", {{"path", kMeshFile}})["document"], mesh_doc["document"]);

  restart();
  EXPECT_EQ(get_json("/api/document")["document"], grid_doc["document"]) << "the first input opens";
  const Json mesh = post_json("/api/open", {{"path", kMeshFile}});
  EXPECT_EQ(mesh["document"], mesh_doc["document"]);
  EXPECT_TRUE(mesh.value("can_undo", false));
}

}  // namespace
}  // namespace volsig::test
