// SPDX-License-Identifier: MIT
// Point sets of the sphere study (METHODS.md §9): sizes, corners, shell fractions,
// uniformity (binomial 5σ bounds), determinism, and the sphere sampled on a mesh.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <vector>

#include "volsig/synth.hpp"

namespace {

using volsig::Vec3;
using volsig::synth::BlurredSphere;
using volsig::synth::PointDistribution;
using volsig::synth::sphere_points;

double offset(const BlurredSphere& s, const Vec3& p) {
  return std::hypot(p[0] - s.centre[0], p[1] - s.centre[1], p[2] - s.centre[2]) - s.radius;
}
bool in_shell(const BlurredSphere& s, const Vec3& p) {
  return std::abs(offset(s, p)) < 0.5 * s.width;
}
std::size_t count_in_shell(const BlurredSphere& s, const std::vector<Vec3>& pts) {
  return static_cast<std::size_t>(
      std::count_if(pts.begin(), pts.end(), [&](const Vec3& p) { return in_shell(s, p); }));
}
// |successes − n·p| ≤ 5σ for a Binomial(n, p) count: a false failure has probability
// ≈ 6e-7 per check.
void expect_binomial(std::size_t successes, std::size_t n, double p, const char* what) {
  const double mean = double(n) * p, sigma = std::sqrt(double(n) * p * (1 - p));
  EXPECT_LE(std::abs(double(successes) - mean), 5 * sigma)
      << what << ": " << successes << " of " << n << ", expected " << mean << " ± 5·" << sigma;
}
double ball(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

std::size_t corner_count(const std::vector<Vec3>& pts, const Vec3& c) {
  return static_cast<std::size_t>(std::count(pts.begin(), pts.end(), c));
}
void expect_corners_once(const std::vector<Vec3>& pts) {
  for (int c = 0; c < 8; ++c) {
    const Vec3 corner{double(c & 1), double((c >> 1) & 1), double((c >> 2) & 1)};
    EXPECT_EQ(corner_count(pts, corner), 1u) << "corner " << c;
  }
}

const PointDistribution kRandomised[] = {PointDistribution::homogeneous,
                                         PointDistribution::boundary, PointDistribution::random};

TEST(PointSets, DistributionNames) {
  EXPECT_STREQ(volsig::synth::distribution_name(PointDistribution::regular), "regular");
  EXPECT_STREQ(volsig::synth::distribution_name(PointDistribution::homogeneous), "homogeneous");
  EXPECT_STREQ(volsig::synth::distribution_name(PointDistribution::boundary), "boundary");
  EXPECT_STREQ(volsig::synth::distribution_name(PointDistribution::random), "random");
}

TEST(PointSets, RegularIsThe46CubeLatticeWithItsCorners) {
  const BlurredSphere s;
  const auto pts = sphere_points(s, PointDistribution::regular, 100'000, 1);
  // round(∛10⁵) = round(46.42) = 46 per axis; the lattice spans [0,1]³, so its 8 corner
  // nodes are the box corners and nothing is added.
  ASSERT_EQ(pts.size(), 97'336u);
  expect_corners_once(pts);
  const std::set<Vec3> unique(pts.begin(), pts.end());
  EXPECT_EQ(unique.size(), pts.size());
  for (const Vec3& p : pts)
    for (double c : p) {
      const double i = c * 45.0;  // every coordinate is a multiple of 1/45
      ASSERT_NEAR(i, std::round(i), 1e-9);
      ASSERT_GE(c, 0.0);
      ASSERT_LE(c, 1.0);
    }
  EXPECT_EQ(sphere_points(s, PointDistribution::regular, 27, 1).size(), 27u);
  EXPECT_EQ(sphere_points(s, PointDistribution::regular, 0, 1).size(), 8u);  // ≥ 2 per axis
}

TEST(PointSets, RandomisedSetsHaveCountPlusCornersInTheBox) {
  const BlurredSphere s;
  for (PointDistribution d : kRandomised) {
    const auto pts = sphere_points(s, d, 5'000, 42);
    ASSERT_EQ(pts.size(), 5'008u) << volsig::synth::distribution_name(d);
    expect_corners_once(pts);
    for (const Vec3& p : pts)
      for (double c : p) {
        ASSERT_GE(c, 0.0);
        ASSERT_LE(c, 1.0);
      }
  }
}

TEST(PointSets, ShellFractionsAreExactByConstruction) {
  const BlurredSphere s;
  const auto boundary = sphere_points(s, PointDistribution::boundary, 100'000, 3);
  const auto homogeneous = sphere_points(s, PointDistribution::homogeneous, 100'000, 3);
  // The counts are fixed, not drawn: 80 % / 2 % of 10⁵ exactly; the corners are outside.
  EXPECT_EQ(count_in_shell(s, boundary), 80'000u);
  EXPECT_EQ(count_in_shell(s, homogeneous), 2'000u);
  // And so within any binomial bound around the stated fraction.
  expect_binomial(count_in_shell(s, boundary), boundary.size(), 0.8, "boundary");
  expect_binomial(count_in_shell(s, homogeneous), homogeneous.size(), 0.02, "homogeneous");
}

TEST(PointSets, RandomPointsHitTheShellByVolume) {
  // Uniform in the unit box: each point falls in the shell with probability equal to the
  // shell's volume (it lies inside the box: R + b/2 ≈ 0.38 < 0.5).
  const BlurredSphere s;
  const auto pts = sphere_points(s, PointDistribution::random, 100'000, 9);
  const double p = ball(s.radius + s.width / 2) - ball(s.radius - s.width / 2);
  std::vector<Vec3> drawn(pts.begin(), pts.end() - 8);
  expect_binomial(count_in_shell(s, drawn), drawn.size(), p, "random in shell");
  // Octant x < ½ holds half the box.
  const auto left =
      std::count_if(drawn.begin(), drawn.end(), [](const Vec3& q) { return q[0] < 0.5; });
  expect_binomial(std::size_t(left), drawn.size(), 0.5, "random x < 1/2");
}

TEST(PointSets, RefinedSetsAreUniformWithinTheirRegions) {
  const BlurredSphere s;
  // In-shell points uniform in the shell: the inner half (R − b/2 < r < R) holds the
  // volume fraction (R³ − (R−b/2)³) / ((R+b/2)³ − (R−b/2)³) ≈ 0.465 of them.
  const double lo = s.radius - s.width / 2, hi = s.radius + s.width / 2;
  const double p_inner = (ball(s.radius) - ball(lo)) / (ball(hi) - ball(lo));
  for (PointDistribution d : {PointDistribution::boundary, PointDistribution::homogeneous}) {
    const auto pts = sphere_points(s, d, 200'000, 21);
    std::size_t shell = 0, inner = 0, outside = 0, outside_left = 0, outside_inside_sphere = 0;
    for (std::size_t i = 0; i + 8 < pts.size(); ++i) {
      const Vec3& p = pts[i];
      if (in_shell(s, p)) {
        ++shell;
        if (offset(s, p) < 0) ++inner;
      } else {
        ++outside;
        if (p[0] < 0.5) ++outside_left;  // the outside region is symmetric in x ↔ 1 − x
        if (offset(s, p) < 0) ++outside_inside_sphere;
      }
    }
    const char* name = volsig::synth::distribution_name(d);
    expect_binomial(inner, shell, p_inner, name);
    expect_binomial(outside_left, outside, 0.5, name);
    // Outside points: the ball r < R − b/2 against the box minus the sphere r < R + b/2.
    const double p_core = ball(lo) / (1.0 - (ball(hi) - ball(lo)));
    expect_binomial(outside_inside_sphere, outside, p_core, name);
  }
}

TEST(PointSets, DeterministicPerSeed) {
  const BlurredSphere s;
  for (PointDistribution d : kRandomised) {
    const auto a = sphere_points(s, d, 2'000, 77);
    const auto b = sphere_points(s, d, 2'000, 77);
    const auto c = sphere_points(s, d, 2'000, 78);
    EXPECT_EQ(a, b) << volsig::synth::distribution_name(d);
    ASSERT_EQ(a.size(), c.size());
    std::size_t same = 0;
    for (std::size_t i = 0; i + 8 < a.size(); ++i) same += a[i] == c[i];
    EXPECT_EQ(same, 0u) << volsig::synth::distribution_name(d);
  }
  // The first point of seed 1 is fixed forever by mt19937_64 and the 53-bit mapping: a
  // change in generation order or mapping shows up here.
  const auto r = sphere_points(s, PointDistribution::random, 1, 1);
  std::mt19937_64 rng(1);
  for (int a = 0; a < 3; ++a) EXPECT_EQ(r[0][a], double(rng() >> 11) * 0x1.0p-53);
}

TEST(PointSets, SphereMeshSamplesTheSphere) {
  const BlurredSphere s;
  const volsig::Dataset d = volsig::synth::sphere_mesh(s, PointDistribution::boundary, 3'000, 5);
  d.validate();
  ASSERT_FALSE(d.structured());
  const volsig::TetMesh& m = d.mesh();
  EXPECT_EQ(m.points, sphere_points(s, PointDistribution::boundary, 3'000, 5));
  ASSERT_EQ(d.steps.size(), 1u);
  EXPECT_EQ(d.steps[0].name, "sphere");
  for (std::size_t i = 0; i < m.points.size(); ++i)
    ASSERT_EQ(d.steps[0].values[i], static_cast<float>(s.value(m.points[i])));
  EXPECT_EQ(d.steps[0].stats.finite, m.points.size());
  double volume = 0;
  for (const volsig::Tet& t : m.tets) {
    const Vec3 &a = m.points[t[0]], &b = m.points[t[1]], &c = m.points[t[2]], &e = m.points[t[3]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double w[3] = {e[0] - a[0], e[1] - a[1], e[2] - a[2]};
    volume += std::abs(u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
                       u[2] * (v[0] * w[1] - v[1] * w[0])) /
              6.0;
  }
  EXPECT_NEAR(volume, 1.0, 1e-9);  // the corners make the hull the unit box
}

}  // namespace
