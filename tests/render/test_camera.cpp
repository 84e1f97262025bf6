// SPDX-License-Identifier: MIT
// The orbit camera (camera.hpp): framing at zoom 1, ray ↔ project round trips, the
// Slicer-like conventions, orthographic rays and rejected settings.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "volsig/camera.hpp"
#include "volsig/error.hpp"

namespace volsig::render {
namespace {

constexpr std::array<double, 6> kBounds{0, 1, -1, 2, 0, 0.5};

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Extreme projected rows and columns of points on the bounds' bounding sphere.
struct Extent {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
};
Extent sphere_extent(const View& v) {
  const Vec3 c{0.5, 0.5, 0.25};
  const double r = std::sqrt(0.25 + 2.25 + 0.0625);
  Extent e;
  const int n = 720;
  for (int i = 0; i <= n / 2; ++i)
    for (int j = 0; j < n; ++j) {
      const double th = std::numbers::pi * i / (n / 2), ph = 2 * std::numbers::pi * j / n;
      const Vec3 p{c[0] + r * std::sin(th) * std::cos(ph), c[1] + r * std::sin(th) * std::sin(ph),
                   c[2] + r * std::cos(th)};
      const auto q = v.project(p);
      if (!q) continue;
      e.x0 = std::min(e.x0, (*q)[0]), e.x1 = std::max(e.x1, (*q)[0]);
      e.y0 = std::min(e.y0, (*q)[1]), e.y1 = std::max(e.y1, (*q)[1]);
    }
  return e;
}

TEST(Camera, BoundingSphereFitsTheHeightAtZoomOne) {
  for (bool ortho : {false, true}) {
    Camera cam;
    cam.width = 160, cam.height = 100, cam.orthographic = ortho;
    const View v(cam, kBounds);
    const Extent e = sphere_extent(v);
    // The sphere's outline touches the top and bottom rows (to the sampling of the
    // sphere, ≈ 0.05 px here) and stays inside the wider image horizontally.
    EXPECT_NEAR(e.y0, 0.0, 0.1) << "orthographic " << ortho;
    EXPECT_NEAR(e.y1, 100.0, 0.1) << "orthographic " << ortho;
    EXPECT_GT(e.x0, 0.0);
    EXPECT_LT(e.x1, 160.0);
    // Zoom 2 makes it twice as large (orthographic) or moves closer (perspective).
    cam.zoom = 2;
    const Extent z = sphere_extent(View(cam, kBounds));
    EXPECT_LT(z.y0, -20.0);
    EXPECT_GT(z.y1, 120.0);
  }
}

TEST(Camera, ProjectInvertsRay) {
  for (bool ortho : {false, true}) {
    Camera cam;
    cam.width = 64, cam.height = 48, cam.orthographic = ortho, cam.azimuth = -70, cam.elevation = 55;
    const View v(cam, kBounds);
    for (double px : {0.0, 10.5, 31.25, 64.0})
      for (double py : {0.0, 7.5, 47.0}) {
        const Ray r = v.ray(px, py);
        EXPECT_NEAR(dot(r.direction, r.direction), 1.0, 1e-12);
        for (double s : {0.5, 3.0}) {
          const Vec3 p{r.origin[0] + s * r.direction[0], r.origin[1] + s * r.direction[1],
                       r.origin[2] + s * r.direction[2]};
          const auto q = v.project(p);
          ASSERT_TRUE(q.has_value());
          EXPECT_NEAR((*q)[0], px, 1e-9);
          EXPECT_NEAR((*q)[1], py, 1e-9);
          const Vec3 e{p[0] - v.eye()[0], p[1] - v.eye()[1], p[2] - v.eye()[2]};
          EXPECT_NEAR((*q)[2], dot(e, v.forward()), 1e-9);
        }
      }
    if (!ortho) {  // behind the eye
      const Vec3 b{v.eye()[0] - v.forward()[0], v.eye()[1] - v.forward()[1], v.eye()[2] - v.forward()[2]};
      EXPECT_FALSE(v.project(b).has_value());
    }
  }
}

TEST(Camera, SlicerConventions) {
  Camera cam;
  cam.azimuth = 0, cam.elevation = 0;
  View v(cam, kBounds);
  EXPECT_NEAR(v.forward()[1], 1.0, 1e-12);  // looks along +y from −y
  EXPECT_NEAR(v.up()[2], 1.0, 1e-12);
  EXPECT_NEAR(v.right()[0], 1.0, 1e-12);    // +x to the right
  EXPECT_LT(v.eye()[1], 0.5);
  EXPECT_NEAR(v.look_at()[0], 0.5, 1e-12);  // default: the bounds' centre
  EXPECT_NEAR(v.look_at()[2], 0.25, 1e-12);
  // Azimuth 90 turns the eye counter-clockwise seen from above: from −y to +x.
  cam.azimuth = 90;
  v = View(cam, kBounds);
  EXPECT_NEAR(v.forward()[0], -1.0, 1e-12);
  EXPECT_GT(v.eye()[0], 1.0);
  // Elevation just under 90 looks down −z, with the image's up being the projection of +z
  // (here: +y at azimuth 0).
  cam.azimuth = 0, cam.elevation = 89.999;
  v = View(cam, kBounds);
  EXPECT_LT(v.forward()[2], -0.999999);
  EXPECT_NEAR(dot(v.up(), v.forward()), 0.0, 1e-12);
  EXPECT_GT(v.up()[1], 0.999);
  // A point above the look-at point projects above the image centre (rows top to bottom).
  cam.elevation = 20;
  v = View(cam, kBounds);
  const auto above = v.project(Vec3{0.5, 0.5, 1.0});
  ASSERT_TRUE(above.has_value());
  EXPECT_LT((*above)[1], cam.height / 2.0);
  // An explicit look-at point sits at the image centre.
  cam.look_at = Vec3{0.2, 0.1, 0.0};
  v = View(cam, kBounds);
  const auto centre = v.project(*cam.look_at);
  EXPECT_NEAR((*centre)[0], cam.width / 2.0, 1e-9);
  EXPECT_NEAR((*centre)[1], cam.height / 2.0, 1e-9);
}

TEST(Camera, OrthographicRaysAreParallel) {
  Camera cam;
  cam.orthographic = true, cam.width = 40, cam.height = 30;
  const View v(cam, kBounds);
  const Ray a = v.ray(0, 0), b = v.ray(39.5, 29.5);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(a.direction[i], b.direction[i]);
  EXPECT_GT(std::abs(a.origin[0] - b.origin[0]) + std::abs(a.origin[2] - b.origin[2]), 0.1);
  // Perspective rays diverge.
  cam.orthographic = false;
  const View p(cam, kBounds);
  EXPECT_LT(dot(p.ray(0, 0).direction, p.ray(39.5, 29.5).direction), 0.99);
}

TEST(Camera, RejectsBadSettings) {
  const auto bad = [](auto change) {
    Camera c;
    change(c);
    EXPECT_THROW(View(c, kBounds), volsig::Error);
  };
  bad([](Camera& c) { c.width = 0; });
  bad([](Camera& c) { c.height = 16385; });
  bad([](Camera& c) { c.zoom = 0; });
  bad([](Camera& c) { c.zoom = -1; });
  bad([](Camera& c) { c.elevation = 90; });
  bad([](Camera& c) { c.elevation = -95; });
  bad([](Camera& c) { c.fov_y = 0; });
  bad([](Camera& c) { c.fov_y = 180; });
  bad([](Camera& c) { c.azimuth = std::nan(""); });
  EXPECT_THROW(View(Camera{}, {0, std::nan(""), 0, 1, 0, 1}), volsig::Error);
  EXPECT_NO_THROW(View(Camera{}, {1, 1, 1, 1, 1, 1}));  // a single point still frames
}

}  // namespace
}  // namespace volsig::render
