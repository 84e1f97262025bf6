// SPDX-License-Identifier: MIT
// The collapses' geometry against closed forms: the mean ratio of known tets, barycentric
// coordinates, and point-to-triangle distances in each of the closest-feature regions.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "simplify/tet_geometry.hpp"
#include "volsig/simplify.hpp"

namespace volsig::test {
namespace {

using simplify::detail::barycentric;
using simplify::detail::point_triangle_distance;

TEST(TetGeometry, MeanRatioOfKnownTets) {
  // The regular tet (edge √2, inscribed in the unit cube): 1.
  EXPECT_NEAR(simplify::mean_ratio({0, 0, 0}, {1, 1, 0}, {1, 0, 1}, {0, 1, 1}), 1.0, 1e-12);
  // The corner tet of the unit cube: V = 1/6, Σ edge² = 3·1 + 3·2 = 9, so 12·(1/2)^(2/3)/9.
  EXPECT_NEAR(simplify::mean_ratio({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}), 12.0 * std::cbrt(0.25) / 9.0, 1e-12);
  // Flat: 0; orientation does not matter.
  EXPECT_EQ(simplify::mean_ratio({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}), 0.0);
  EXPECT_NEAR(simplify::mean_ratio({0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}),
              simplify::mean_ratio({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}), 1e-15);
  // Scale-free.
  EXPECT_NEAR(simplify::mean_ratio({0, 0, 0}, {7, 7, 0}, {7, 0, 7}, {0, 7, 7}), 1.0, 1e-12);
}

TEST(TetGeometry, BarycentricCoordinatesReproducePoints) {
  const Vec3 a{0.1, 0.2, 0.3}, b{1.3, 0.1, 0.2}, c{0.2, 1.1, 0.4}, d{0.3, 0.2, 1.5};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 1.5);
  for (int n = 0; n < 100; ++n) {
    const Vec3 x{u(rng), u(rng), u(rng)};
    const auto w = barycentric(x, a, b, c, d);
    EXPECT_NEAR(w[0] + w[1] + w[2] + w[3], 1.0, 1e-12);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(w[0] * a[k] + w[1] * b[k] + w[2] * c[k] + w[3] * d[k], x[k], 1e-12);
  }
  // A linear function is interpolated exactly inside.
  auto lin = [](const Vec3& p) { return 2 * p[0] - p[1] + 0.5 * p[2] + 1; };
  const Vec3 x{0.4, 0.4, 0.5};
  const auto w = barycentric(x, a, b, c, d);
  ASSERT_GE(std::min({w[0], w[1], w[2], w[3]}), 0.0);
  EXPECT_NEAR(simplify::detail::interpolate(w, lin(a), lin(b), lin(c), lin(d)), lin(x), 1e-12);
}

TEST(TetGeometry, PointTriangleDistanceInEveryRegion) {
  const Vec3 a{0, 0, 0}, b{2, 0, 0}, c{0, 2, 0};
  EXPECT_NEAR(point_triangle_distance({0.5, 0.5, 3}, a, b, c), 3.0, 1e-12);               // over the face
  EXPECT_NEAR(point_triangle_distance({-1, -1, 0}, a, b, c), std::sqrt(2.0), 1e-12);      // vertex a
  EXPECT_NEAR(point_triangle_distance({3, -1, 1}, a, b, c), std::sqrt(3.0), 1e-12);       // vertex b
  EXPECT_NEAR(point_triangle_distance({-0.5, 3, 0}, a, b, c), std::sqrt(1.25), 1e-12);    // vertex c
  EXPECT_NEAR(point_triangle_distance({1, -2, 0}, a, b, c), 2.0, 1e-12);                  // edge ab
  EXPECT_NEAR(point_triangle_distance({-3, 1, 4}, a, b, c), 5.0, 1e-12);                  // edge ca
  EXPECT_NEAR(point_triangle_distance({2, 2, 0}, a, b, c), std::sqrt(2.0), 1e-12);        // edge bc
  // Against a fine sampling of the triangle, anywhere.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2, 4);
  for (int n = 0; n < 50; ++n) {
    const Vec3 x{u(rng), u(rng), u(rng) - 1};
    double best = 1e300;
    for (int i = 0; i <= 400; ++i)
      for (int j = 0; i + j <= 400; ++j) {
        const double s = i / 400.0, t = j / 400.0;
        const Vec3 q{a[0] + s * (b[0] - a[0]) + t * (c[0] - a[0]), a[1] + s * (b[1] - a[1]) + t * (c[1] - a[1]), 0};
        best = std::min(best, std::hypot(x[0] - q[0], x[1] - q[1], x[2] - q[2]));
      }
    EXPECT_NEAR(point_triangle_distance(x, a, b, c), best, 6e-3);
    EXPECT_LE(point_triangle_distance(x, a, b, c), best + 1e-12);
  }
}

}  // namespace
}  // namespace volsig::test
