// SPDX-License-Identifier: MIT
// Cancelling a render (RenderOptions::cancel): a flag set before the render throws
// volsig::Cancelled before any ray is traced; one set by another thread during a long
// render stops it with fewer rays traced than the full render has. Both casters.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <type_traits>

#include "mesh_fixtures.hpp"
#include "volsig/error.hpp"
#include "volsig/render.hpp"
#include "volsig/scene.hpp"
#include "volsig/synth.hpp"

namespace volsig::render {
namespace {

static_assert(!std::is_base_of_v<Error, Cancelled>,
              "a cancelled render is not bad input: no handler of volsig::Error may catch it");

// Faint everywhere, so every ray runs through the whole volume (no early termination).
tf::Table faint() { return test::table_1d({tf::Rgba{0.9f, 0.6f, 0.3f, 0.002f}, tf::Rgba{0.3f, 0.6f, 0.9f, 0.004f}}); }

RenderOptions slow_options(int size, double step) {
  RenderOptions o = test::plain_options(30, 20, size);
  o.step = step;
  o.empty_space_skipping = false;
  o.tile = 8;
  o.threads = 0;
  return o;
}

std::unique_ptr<Renderer> grid_renderer() {
  const Dataset d = synth::sphere_grid({}, 32);
  return make_renderer(d, SampleChannels{.value = d.steps[0].values.to_vector()});
}

std::unique_ptr<Renderer> mesh_renderer() {
  const TetMesh mesh = test::cube_tets(9);
  return std::make_unique<MeshRenderer>(mesh, SampleChannels{.value = test::sampled(mesh, [](const Vec3& p) {
                                                return p[0];
                                              })});
}

void expect_cancelled_at_once(const Renderer& r) {
  RenderOptions o = slow_options(64, 0.5);
  const std::atomic<bool> cancel{true};
  o.cancel = &cancel;
  RenderStats stats;
  stats.rays = 12345;
  EXPECT_THROW(r.render(faint(), o, &stats), Cancelled);
  EXPECT_EQ(stats.rays, 0u) << "thrown before any ray";
  o.cancel = nullptr;
  EXPECT_NO_THROW(r.render(faint(), o));
}

// The rays that hit the bounds do not depend on the step: a coarse full render counts
// them. The fine render would take seconds (much longer under the sanitizers); the flag is
// set a few milliseconds after it starts.
void expect_cancelled_midway(const Renderer& r, int size, double fine_step) {
  RenderOptions o = slow_options(size, 4.0);
  RenderStats full;
  r.render(faint(), o, &full);
  ASSERT_GT(full.rays, 0u);

  o.step = fine_step;
  std::atomic<bool> cancel{false};
  o.cancel = &cancel;
  std::thread stopper([&cancel] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    cancel = true;
  });
  RenderStats partial;
  bool cancelled = false;
  try {
    r.render(faint(), o, &partial);
  } catch (const Cancelled&) {
    cancelled = true;
  }
  stopper.join();
  EXPECT_TRUE(cancelled);
  EXPECT_LT(partial.rays, full.rays) << "tiles after the request were skipped";
  ::testing::Test::RecordProperty("rays_traced_of_" + std::to_string(full.rays), std::to_string(partial.rays));
}

TEST(RenderCancel, GridThrowsAtOnceWhenSetBefore) { expect_cancelled_at_once(*grid_renderer()); }
TEST(RenderCancel, MeshThrowsAtOnceWhenSetBefore) { expect_cancelled_at_once(*mesh_renderer()); }
TEST(RenderCancel, GridStopsWhenSetDuringTheRender) { expect_cancelled_midway(*grid_renderer(), 512, 0.02); }
TEST(RenderCancel, MeshStopsWhenSetDuringTheRender) { expect_cancelled_midway(*mesh_renderer(), 512, 0.01); }

}  // namespace
}  // namespace volsig::render
