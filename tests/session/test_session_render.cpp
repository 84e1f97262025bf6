// SPDX-License-Identifier: MIT
// Session renders: undo/redo give back bit-identical images, a newer render cancels an
// older one mid-way, progressive renders deliver the preview first, edits re-bake only
// the nodes they change, and edits made while rendering never mix into a frame.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "session_fixtures.hpp"
#include "volsig/error.hpp"

namespace volsig {
namespace {

RenderRequest small_view(int size = 48) {
  RenderRequest r;
  r.camera.width = size;
  r.camera.height = size;
  return r;
}

TEST(SessionRender, UndoAndRedoRestoreBitIdenticalImages) {
  for (const Dataset& data : {test::small_sphere_grid(24), test::small_sphere_mesh(2000)}) {
    auto session = Session::open(data);
    session->set_document(test::step_document(0.5, 0.3f));
    const Frame a = session->render(small_view());
    session->apply(tf::patch::move_opacity_point(*session->document(), "tf", 1, {0.2, 0.0f}));
    session->apply(tf::patch::add_colour_point(*session->document(), "tf", {0.6, 1.0f, 0.2f, 0.1f}));
    const Frame b = session->render(small_view());
    EXPECT_NE(a.image.pixels, b.image.pixels);  // the edits are visible
    ASSERT_TRUE(session->undo());
    ASSERT_TRUE(session->undo());
    EXPECT_EQ(session->render(small_view()).image.pixels, a.image.pixels);
    ASSERT_TRUE(session->redo());
    ASSERT_TRUE(session->redo());
    EXPECT_EQ(session->render(small_view()).image.pixels, b.image.pixels);
    EXPECT_EQ(b.revision + 4, session->revision());
  }
}

TEST(SessionRender, ANewerRenderCancelsAnOlderOneMidWay) {
  const Dataset data = test::small_sphere_grid(48);
  auto session = Session::open(data);
  session->set_document(test::step_document(0.3, 0.02f));
  session->render(small_view(8));  // channels and renderer ready: the job below only renders
  RenderRequest big = small_view(1024);
  big.step_length = 0.02;  // long rays: the whole image would take many seconds
  auto job = session->render_job(big);
  for (int i = 0; i < 2000 && job->progress().stage != "rendering"; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_EQ(job->progress().stage, "rendering");
  const Frame small = session->render(small_view());  // supersedes the job
  EXPECT_THROW(job->get(), Cancelled);
  // The session is unharmed: the same render in a fresh session is bit-identical.
  auto fresh = Session::open(data);
  fresh->set_document(test::step_document(0.3, 0.02f));
  EXPECT_EQ(fresh->render(small_view()).image.pixels, small.image.pixels);
}

TEST(SessionRender, RendersOfOtherLanesAreNotCancelled) {
  // Two designer tabs: one's new render must not cancel the other's.
  const Dataset data = test::small_sphere_grid(48);
  auto session = Session::open(data);
  session->set_document(test::step_document(0.3, 0.02f));
  session->render(small_view(8));
  RenderRequest big = small_view(320);
  big.step_length = 0.03;  // long enough to be still running when the others come
  big.lane = 1;
  auto job = session->render_job(big);
  for (int i = 0; i < 2000 && job->progress().stage != "rendering"; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  RenderRequest other = small_view(16);
  other.lane = 2;
  session->render(other);
  other.lane = RenderRequest::kOwnLane;
  session->render(other);
  EXPECT_NO_THROW(job->get());  // lanes 2 and kOwnLane leave lane 1 alone
  auto second = session->render_job(big);
  session->render(small_view(8));  // lane 0 (the default) leaves lane 1 alone too
  EXPECT_NO_THROW(second->get());
}

TEST(SessionRender, TheOrderOfClaimsNotOfRendersDecidesWhichIsNewest) {
  // A server claims the lane when a request arrives and renders it later on a worker;
  // the older request's render may start after the newer one's and must not cancel it.
  auto session = Session::open(test::small_sphere_grid(24));
  session->set_document(test::step_document(0.5, 0.3f));
  const RenderClaim older = session->claim_lane(3);
  const RenderClaim newer = session->claim_lane(3);
  const Frame frame = session->render(small_view(16), Quality::full, newer);
  EXPECT_THROW(session->render(small_view(16), Quality::full, older), Cancelled);
  // The older one's render took no place in the lane: the newer claim still holds it,
  // for its full frame after its preview too.
  EXPECT_EQ(session->render(small_view(16), Quality::full, newer).image.pixels, frame.image.pixels);
  session->claim_lane(4);  // another lane's claim leaves lane 3 alone
  EXPECT_NO_THROW(session->render(small_view(16), Quality::preview, newer));
  session->render(small_view(8));  // so does a plain render of lane 0
  EXPECT_NO_THROW(session->render(small_view(16), Quality::full, newer));
  session->claim_lane(3);
  EXPECT_THROW(session->render(small_view(16), Quality::full, newer), Cancelled);
  EXPECT_THROW(session->render(small_view(16), Quality::full, RenderClaim{}), Error);
}

TEST(SessionRender, ACancelledJobStopsAndAnEarlierOneIsNotWaitedFor) {
  auto session = Session::open(test::small_sphere_grid(32));
  session->set_document(test::step_document(0.3, 0.05f));
  session->render(small_view(8));
  RenderRequest big = small_view(1024);
  big.step_length = 0.02;
  auto job = session->render_job(big);
  for (int i = 0; i < 2000 && job->progress().stage != "rendering"; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  job->cancel();
  EXPECT_THROW(job->get(), Cancelled);
}

TEST(SessionRender, ProgressiveRendersDeliverThePreviewFirst) {
  auto session = Session::open(test::small_sphere_grid(24));
  session->set_document(test::step_document(0.5, 0.3f));
  std::vector<Frame> frames;
  std::mutex m;
  auto job = session->render_job(small_view(64), [&](const Frame& f) {
    std::lock_guard lock(m);
    frames.push_back(f);
  });
  const Frame full = job->get();
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].quality, Quality::preview);
  EXPECT_EQ(frames[1].quality, Quality::full);
  EXPECT_EQ(frames[1].image.pixels, full.image.pixels);
  EXPECT_EQ(session->render(small_view(64)).image.pixels, full.image.pixels);
  EXPECT_NE(frames[0].image.pixels, full.image.pixels);  // every 4th pixel traced, the rest filled
}

// An ensemble of three widget TFs over value × |∇f|.
tf::Document three_members(const Session& s) {
  const auto& values = s.dataset().steps[0].stats;
  tf::Space space{.id = "vg",
                  .axes = {{.quantity = Quantity::value, .min = values.min, .max = values.max, .bins = 64},
                           {.quantity = Quantity::gradmag, .min = 0, .max = 6, .bins = 32}}};
  tf::Document doc = tf::new_document(space);
  doc.tfs[0].id = "a";
  for (const char* id : {"b", "c"}) {
    tf::TransferFunction t = doc.tfs[0];
    t.id = id;
    std::get<tf::WidgetSet>(t.body).widgets[0].centre[0] += id[0] == 'b' ? 0.2 : -0.2;
    doc.tfs.push_back(t);
  }
  doc.ensembles.push_back({.id = "mix", .space = "vg", .name = "",
                           .members = {{.ref = "a"}, {.ref = "b", .weight = 0.5}, {.ref = "c", .op = tf::Operator::max}}});
  doc.output = "mix";
  return doc;
}

TEST(SessionRender, AnEditReBakesOnlyTheNodesItChanges) {
  auto session = Session::open(test::small_sphere_grid(24));
  session->set_document(three_members(*session));
  const Frame first = session->render(small_view());
  const std::uint64_t after_first = session->bakes();
  EXPECT_GE(after_first, 4u);  // three members and the ensemble
  session->apply(tf::patch::move_widget(*session->document(), "b", 0, {0.45, 0, 0}));
  session->render(small_view());
  EXPECT_EQ(session->bakes() - after_first, 2u);  // b and the ensemble; a and c reused
  session->undo();
  EXPECT_EQ(session->render(small_view()).image.pixels, first.image.pixels);
  EXPECT_EQ(session->bakes() - after_first, 2u);  // everything from the cache
}

TEST(SessionRender, EditsDuringRendersNeverMixIntoAFrame) {
  const Dataset data = test::small_sphere_grid(20);
  auto session = Session::open(data);
  session->set_document(test::step_document(0.5, 0.3f));
  const std::uint64_t r0 = session->revision();
  // Thresholds as their JSON text reads back, so the fresh documents below are the same.
  const auto threshold = [](std::uint64_t i) {
    return std::stod(std::to_string(0.2 + 0.02 * static_cast<double>(i % 25)));
  };
  std::atomic<bool> done{false};
  std::thread editor([&] {
    for (std::uint64_t i = 1; i <= 40; ++i) {
      const std::string t = std::to_string(threshold(i));
      session->apply(R"([{"op": "replace", "path": "/tfs/0/opacity", "value": [[0, 0], [)" + t +
                     ", 0], [" + t + R"(, 0.3], [1, 0.3]]}])");
    }
    done = true;
  });
  std::vector<Frame> frames;
  while (!done || frames.size() < 3) frames.push_back(session->render(small_view(32)));
  editor.join();
  // Every frame equals a render of the document at its revision, made afresh.
  for (std::size_t f = 0; f < frames.size(); f += std::max<std::size_t>(1, frames.size() / 6)) {
    const std::uint64_t i = frames[f].revision - r0;
    auto fresh = Session::open(data);
    fresh->set_document(test::step_document(i == 0 ? 0.5 : threshold(i), 0.3f));
    EXPECT_EQ(fresh->render(small_view(32)).image.pixels, frames[f].image.pixels) << "revision " << i;
  }
}

TEST(SessionRender, UnknownNodesAreErrorsWithTheirPath) {
  auto session = Session::open(test::small_sphere_grid(8));
  RenderRequest r = small_view();
  r.node = "nowhere";
  EXPECT_THROW(session->render(r), Error);
  r.node.clear();
  r.step = 3;  // one step only
  try {
    session->render(r);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "render/step");
  }
}

}  // namespace
}  // namespace volsig
