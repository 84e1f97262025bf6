// SPDX-License-Identifier: MIT
// The session's TF document: one operation per change, undo/redo, subscribers told of
// every change with its revision, invalid operations change nothing.
#include <gtest/gtest.h>

#include "session_fixtures.hpp"
#include "volsig/error.hpp"

namespace volsig {
namespace {

TEST(SessionDocument, OpensWithARampOverTheValueRange) {
  const Dataset data = test::small_sphere_grid(12);
  auto session = Session::open(data);
  const auto doc = session->document();
  ASSERT_EQ(doc->spaces.size(), 1u);
  const tf::SpaceAxis& x = doc->spaces[0].axes[0];
  EXPECT_EQ(x.quantity, Quantity::value);
  EXPECT_DOUBLE_EQ(x.min, data.steps[0].stats.min);
  EXPECT_DOUBLE_EQ(x.max, data.steps[0].stats.max);
  EXPECT_EQ(doc->output, "tf");
  EXPECT_FALSE(session->can_undo());
}

TEST(SessionDocument, EditsUndoRedoAndTellSubscribers) {
  auto session = Session::open(test::small_sphere_grid(8));
  session->set_document(test::step_document(0.5));
  std::vector<Change> heard;
  const std::size_t id = session->subscribe([&](const Change& c) { heard.push_back(c); });
  const std::uint64_t r0 = session->revision();

  const auto before = session->document();
  const std::string patch = tf::patch::move_opacity_point(*before, "tf", 1, {0.3, 0.0f});
  session->apply(patch, "move threshold");
  EXPECT_EQ(session->revision(), r0 + 1);
  EXPECT_DOUBLE_EQ(std::get<tf::Curve1D>(session->document()->tfs[0].body).opacity[1].x, 0.3);
  // The snapshot taken before is untouched: readers never see an edit half done.
  EXPECT_DOUBLE_EQ(std::get<tf::Curve1D>(before->tfs[0].body).opacity[1].x, 0.5);

  ASSERT_TRUE(session->undo());
  EXPECT_EQ(*session->document(), *before);
  ASSERT_TRUE(session->redo());
  EXPECT_DOUBLE_EQ(std::get<tf::Curve1D>(session->document()->tfs[0].body).opacity[1].x, 0.3);
  EXPECT_FALSE(session->redo());

  ASSERT_EQ(heard.size(), 3u);
  EXPECT_EQ(heard[0].kind, Change::Kind::edit);
  EXPECT_EQ(heard[0].patch, patch);
  EXPECT_EQ(heard[0].label, "move threshold");
  EXPECT_EQ(heard[1].kind, Change::Kind::undo);
  EXPECT_EQ(heard[2].kind, Change::Kind::redo);
  EXPECT_EQ(heard[2].revision, r0 + 3);

  session->unsubscribe(id);
  session->undo();
  EXPECT_EQ(heard.size(), 3u);
}

TEST(SessionDocument, AnInvalidOperationChangesNothing) {
  auto session = Session::open(test::small_sphere_grid(8));
  session->set_document(test::step_document(0.5));
  int heard = 0;
  session->subscribe([&](const Change&) { ++heard; });
  const auto before = session->document();
  const std::uint64_t r = session->revision();
  // Opacity 2 is outside [0, 1]: validation refuses it and names the JSON path.
  const std::string bad = R"([{"op": "replace", "path": "/tfs/0/opacity/2/1", "value": 2}])";
  try {
    session->apply(bad);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(e.field().find("tfs[0]"), std::string::npos) << e.what();
  }
  EXPECT_EQ(session->revision(), r);
  EXPECT_EQ(*session->document(), *before);
  EXPECT_EQ(heard, 0);
}

TEST(SessionDocument, SavesItsHistory) {
  auto session = Session::open(test::small_sphere_grid(8));
  session->set_document(test::step_document(0.5));
  session->apply(tf::patch::move_opacity_point(*session->document(), "tf", 1, {0.4, 0.0f}));
  const tf::Editor loaded = tf::Editor::load(session->save_document());
  EXPECT_EQ(loaded.document(), *session->document());
  EXPECT_EQ(loaded.position(), 1u);
}

}  // namespace
}  // namespace volsig
