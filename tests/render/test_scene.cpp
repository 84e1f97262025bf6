// SPDX-License-Identifier: MIT
// scene.hpp: make_renderer picks the caster by geometry and renders what that caster
// renders; step_time and step_at on series with and without distinct step times.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "mesh_fixtures.hpp"
#include "volsig/error.hpp"
#include "volsig/scene.hpp"
#include "volsig/synth.hpp"

namespace volsig::render {
namespace {

tf::Table ramp() {
  return test::table_1d({tf::Rgba{1, 0, 0, 0.0f}, tf::Rgba{0, 1, 0, 0.3f}, tf::Rgba{0, 0, 1, 0.6f}});
}

TEST(Scene, GridDatasetGetsTheGridCaster) {
  Dataset d = synth::sphere_grid({}, 12);
  d.grid().spacing = {d.grid().spacing[0], 0.5 * d.grid().spacing[1], d.grid().spacing[2]};
  const SampleChannels ch{.value = d.steps[0].values.to_vector()};
  const std::unique_ptr<Renderer> r = make_renderer(d, ch);
  ASSERT_NE(r, nullptr);
  EXPECT_TRUE(r->grid());
  EXPECT_NE(dynamic_cast<const GridRenderer*>(r.get()), nullptr);
  EXPECT_EQ(r->bounds(), d.grid().bounds());
  EXPECT_DOUBLE_EQ(r->reference_length(), d.grid().spacing[1]);  // the smallest spacing
  EXPECT_EQ(r->channels().value, ch.value);
  const RenderOptions o = test::plain_options(40, 25, 24);
  EXPECT_EQ(r->render(ramp(), o).pixels, GridRenderer(d.grid(), ch).render(ramp(), o).pixels);
}

TEST(Scene, MeshDatasetGetsTheMeshCaster) {
  Dataset d;
  d.geometry = test::cube_tets(4, -1, 1);
  ScalarField f;
  f.values = test::sampled(d.mesh(), [](const Vec3& p) { return 0.5 + 0.4 * p[0] * p[1]; });
  d.steps.push_back(f);
  const SampleChannels ch{.value = f.values.to_vector()};
  const std::unique_ptr<Renderer> r = make_renderer(d, ch);
  ASSERT_NE(r, nullptr);
  EXPECT_FALSE(r->grid());
  EXPECT_NE(dynamic_cast<const MeshRenderer*>(r.get()), nullptr);
  EXPECT_EQ(r->bounds(), d.mesh().bounds());
  EXPECT_DOUBLE_EQ(r->reference_length(), compute_edge_stats(d.mesh()).mean);
  const RenderOptions o = test::plain_options(40, 25, 24);
  EXPECT_EQ(r->render(ramp(), o).pixels, MeshRenderer(d.mesh(), ch).render(ramp(), o).pixels);
}

Dataset series(const std::vector<double>& times) {
  Dataset d;
  d.geometry = cube_grid(2);
  for (const double t : times) {
    ScalarField f;
    f.values = std::vector<float>(8, 0.0f);
    f.time = t;
    d.steps.push_back(f);
  }
  return d;
}

TEST(Scene, StepTimesAreTheStepIndicesWhenTheTimesDoNotDiffer) {
  const Dataset d = series({0, 0, 0, 0});
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(step_time(d, i), static_cast<double>(i));
  EXPECT_EQ(step_at(d, -3), 0u);
  EXPECT_EQ(step_at(d, 1.4), 1u);
  EXPECT_EQ(step_at(d, 1.5), 1u);  // a tie: the earlier step
  EXPECT_EQ(step_at(d, 1.6), 2u);
  EXPECT_EQ(step_at(d, 99), 3u);
  EXPECT_EQ(step_time(series({7.5}), 0), 0.0);  // one step: its index
  try {
    step_time(d, 4);
    ADD_FAILURE() << "no error for a step past the end";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "render/step");
  }
}

TEST(Scene, StepTimesAreTheStepsOwnWhenTheyDiffer) {
  const Dataset d = series({0.5, 1.0, 2.0, 4.0});
  EXPECT_EQ(step_time(d, 0), 0.5);
  EXPECT_EQ(step_time(d, 3), 4.0);
  EXPECT_EQ(step_at(d, 0), 0u);
  EXPECT_EQ(step_at(d, 1.4), 1u);
  EXPECT_EQ(step_at(d, 1.5), 1u);  // a tie between 1.0 and 2.0: the earlier
  EXPECT_EQ(step_at(d, 2.9), 2u);
  EXPECT_EQ(step_at(d, 3.1), 3u);
  EXPECT_EQ(step_at(d, 1e9), 3u);
  // Two equal times among distinct ones are still the steps' own times.
  const Dataset e = series({1.0, 1.0, 3.0});
  EXPECT_EQ(step_time(e, 1), 1.0);
  EXPECT_EQ(step_at(e, 1.0), 0u);
  EXPECT_EQ(step_at(e, 2.5), 2u);
}

}  // namespace
}  // namespace volsig::render
