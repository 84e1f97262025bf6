// SPDX-License-Identifier: MIT
// Linking in the session: the samples of a histogram region (checked against a linear
// field whose selection is known exactly) and the pick under a pixel (checked against the
// blurred sphere's analytic surface).
#include <gtest/gtest.h>

#include <cmath>

#include "session_fixtures.hpp"
#include "volsig/error.hpp"

namespace volsig {
namespace {

TEST(SessionLinking, SelectsExactlyTheSamplesOfAValueRange) {
  // f = x on 11 × 7 × 5 nodes over [0, 1] in x: nodes i = 3..5 have f in [0.25, 0.55].
  Dataset d;
  GridGeometry g;
  g.dims = {11, 7, 5};
  g.spacing = {0.1, 0.2, 0.3};
  d.geometry = g;
  ScalarField f;
  f.name = "x";
  for (std::int64_t k = 0; k < 5; ++k)
    for (std::int64_t j = 0; j < 7; ++j)
      for (std::int64_t i = 0; i < 11; ++i) f.values.push_back(static_cast<float>(0.1 * static_cast<double>(i)));
  update_stats(f);
  d.steps.push_back(f);
  auto session = Session::open(d);
  const auto samples = session->select(render::parse_region("value=0.25:0.55"));
  ASSERT_EQ(samples.size(), 3u * 7 * 5);
  for (std::size_t s : samples) {
    const std::size_t i = s % 11;
    EXPECT_TRUE(i >= 3 && i <= 5) << s;
  }
  const auto where = session->positions(samples);
  for (const Vec3& p : where) EXPECT_TRUE(p[0] > 0.25 && p[0] < 0.55);
  // |∇f| = 1 everywhere (central differences are exact on a linear field): a region
  // above it selects nothing, one around it everything in the value range.
  EXPECT_TRUE(session->select(render::parse_region("value=0.25:0.55,gradmag=2:inf")).empty());
  EXPECT_EQ(session->select(render::parse_region("value=0.25:0.55,gradmag=0.9:1.1")).size(), samples.size());
}

TEST(SessionLinking, PicksTheSurfaceOfTheSphere) {
  // f = (1 + erf(12 (r − R)/b))/2 rises from 0 inside to 1 outside and is ½ exactly on the
  // sphere r = R (METHODS.md §9). Opaque where f ≤ ½: an orthographic view along +y through
  // the centre first meets opacity at y = 0.5 − R.
  const synth::BlurredSphere sphere;
  for (const Dataset& data : {test::small_sphere_grid(64), test::small_sphere_mesh(20000)}) {
    auto session = Session::open(data);
    tf::Document doc = test::step_document(0.5, 1.0f);
    std::get<tf::Curve1D>(doc.tfs[0].body).opacity = {{0, 1}, {0.5, 1}, {0.5, 0}, {1, 0}};
    session->set_document(doc);
    RenderRequest r;
    r.camera.azimuth = 0;
    r.camera.elevation = 0;
    r.camera.orthographic = true;
    r.camera.width = r.camera.height = 64;
    r.step_length = 0.25;
    stats::HistogramRequest hr;
    hr.bins_x = 32;
    hr.bins_y = 32;
    const hist::Histogram h = session->histogram(hr).histogram;
    const std::optional<Pick> p = session->pick(r, 32, 32, &h);
    ASSERT_TRUE(p.has_value());
    const double spacing = data.structured() ? 1.0 / 63 : 0.05;
    EXPECT_NEAR(p->position[1], 0.5 - sphere.radius, 2 * spacing);
    EXPECT_NEAR(p->position[0], 0.5, 2 * spacing);
    EXPECT_NEAR(p->position[2], 0.5, 2 * spacing);
    EXPECT_LE(p->value, 0.5);  // an opaque sample: the first one inside the surface
    EXPECT_EQ(p->bin_x, h.axes[0].bin(p->value));
    EXPECT_EQ(p->bin_y, h.axes[1].bin(p->gradmag));
    // A corner pixel's ray passes outside the sphere, where f > ½: nothing is opaque there.
    EXPECT_FALSE(session->pick(r, 0.5, 0.5).has_value());
  }
}

}  // namespace
}  // namespace volsig
