// SPDX-License-Identifier: MIT
// Delaunay tetrahedralisation (CGAL): volume of the hull, orientation, every point used,
// the empty-circumsphere property by brute force, degenerate and duplicate input.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "volsig/error.hpp"
#include "volsig/synth.hpp"

namespace {

using volsig::Tet;
using volsig::TetMesh;
using volsig::Vec3;
using volsig::synth::delaunay;

std::vector<Vec3> random_points_with_corners(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Vec3> pts;
  auto u = [&] { return double(rng() >> 11) * 0x1.0p-53; };
  for (std::size_t i = 0; i < n; ++i) pts.push_back({u(), u(), u()});
  for (int c = 0; c < 8; ++c) pts.push_back({double(c & 1), double((c >> 1) & 1), double(c >> 2)});
  return pts;
}

void expect_fills_unit_box(const TetMesh& m) {
  double total = 0;
  for (const Tet& t : m.tets) {
    const double v = volsig::signed_volume(m, t);
    ASSERT_GT(v, 0.0);  // CGAL cells are positively oriented; none is flat
    total += v;
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
}

std::vector<bool> referenced(const TetMesh& m) {
  std::vector<bool> used(m.points.size(), false);
  for (const Tet& t : m.tets)
    for (std::uint32_t v : t) used[v] = true;
  return used;
}

// The 4×4 "insphere" determinant of rows (p_i − e, |p_i − e|²) in long double, and its
// permanent (the same sum with |products|), which bounds the rounding error: entries
// carry ≲ 4 ulp of double, so |computed − exact| ≲ 16ε·permanent; we allow 1e-12.
struct InSphere {
  long double det = 0, permanent = 0;
};
InSphere insphere(const std::array<Vec3, 4>& tet, const Vec3& e) {
  long double m[4][4];
  for (int r = 0; r < 4; ++r) {
    long double sq = 0;
    for (int c = 0; c < 3; ++c) {
      m[r][c] = static_cast<long double>(tet[r][c]) - e[c];
      sq += m[r][c] * m[r][c];
    }
    m[r][3] = sq;
  }
  std::array<int, 4> perm{0, 1, 2, 3};
  InSphere out;
  do {
    int inversions = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) inversions += perm[i] > perm[j];
    long double prod = 1;
    for (int r = 0; r < 4; ++r) prod *= m[r][perm[r]];
    out.det += (inversions % 2 ? -prod : prod);
    out.permanent += std::abs(prod);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return out;
}

// True when e lies strictly inside the circumsphere of tet beyond rounding. The sign of
// the determinant for "inside" depends on the tet's orientation: calibrate it with the
// centroid, which is always inside.
bool strictly_inside(const std::array<Vec3, 4>& tet, const Vec3& e) {
  Vec3 centroid{0, 0, 0};
  for (const Vec3& p : tet)
    for (int a = 0; a < 3; ++a) centroid[a] += p[a] / 4;
  const long double inside_sign = insphere(tet, centroid).det > 0 ? 1 : -1;
  const InSphere s = insphere(tet, e);
  return inside_sign * s.det > 1e-12L * s.permanent;
}

TEST(Delaunay, VolumesSumToTheHullAndArePositive) {
  const auto pts = random_points_with_corners(3'000, 1);
  const TetMesh m = delaunay(pts);
  EXPECT_EQ(m.points, pts);
  EXPECT_GT(m.tets.size(), pts.size());  // ≈ 6.5 tets per point for uniform points
  expect_fills_unit_box(m);
  // CGAL's spatial sort shuffles with a default-seeded boost::rand48: same input, same
  // tets in the same order.
  EXPECT_EQ(delaunay(pts).tets, m.tets);
}

TEST(Delaunay, EveryPointInGeneralPositionIsReferenced) {
  const auto pts = random_points_with_corners(2'000, 2);
  const auto used = referenced(delaunay(pts));
  EXPECT_EQ(std::count(used.begin(), used.end(), true), static_cast<long>(pts.size()));
}

TEST(Delaunay, CircumspheresAreEmptyByBruteForce) {
  // Sanity check of the predicate itself: the unit corner tet's circumsphere (centre
  // (½,½,½), radius √3/2) holds (0.3,0.3,0.3) but not (1,1,1).
  const std::array<Vec3, 4> unit{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  EXPECT_TRUE(strictly_inside(unit, {0.3, 0.3, 0.3}));
  EXPECT_FALSE(strictly_inside(unit, {1, 1, 1}));
  EXPECT_FALSE(strictly_inside(unit, {1.1, 1.1, 1.1}));

  const auto pts = random_points_with_corners(200, 3);
  const TetMesh m = delaunay(pts);
  ASSERT_FALSE(m.tets.empty());
  std::size_t violations = 0;
  for (const Tet& t : m.tets) {
    const std::array<Vec3, 4> tet{pts[t[0]], pts[t[1]], pts[t[2]], pts[t[3]]};
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (i == t[0] || i == t[1] || i == t[2] || i == t[3]) continue;
      violations += strictly_inside(tet, pts[i]);
    }
  }
  EXPECT_EQ(violations, 0u);
}

TEST(Delaunay, RegularLatticeIsDegenerateButValid) {
  // Every cube of a lattice has 8 cospherical corners: the triangulation is not unique,
  // but CGAL must still return a valid one that uses every node and fills the box.
  const auto pts = volsig::synth::sphere_points(volsig::synth::BlurredSphere{},
                                                volsig::synth::PointDistribution::regular, 125, 0);
  ASSERT_EQ(pts.size(), 125u);
  const TetMesh m = delaunay(pts);
  expect_fills_unit_box(m);
  const auto used = referenced(m);
  EXPECT_EQ(std::count(used.begin(), used.end(), true), 125);
}

TEST(Delaunay, DuplicatePointsStayUnreferenced) {
  auto pts = random_points_with_corners(50, 4);
  const std::size_t n = pts.size();
  pts.push_back(pts[0]);      // an interior point twice
  pts.push_back(pts[n - 1]);  // a corner twice
  const TetMesh m = delaunay(pts);
  ASSERT_EQ(m.points.size(), n + 2);  // the point list is the input, duplicates included
  expect_fills_unit_box(m);
  const auto used = referenced(m);
  EXPECT_EQ(std::count(used.begin(), used.end(), true), static_cast<long>(n));
  EXPECT_NE(used[0], used[n]);  // exactly one copy of each duplicated point
  EXPECT_NE(used[n - 1], used[n + 1]);
}

TEST(Delaunay, CoplanarOrTooFewPointsThrow) {
  const std::string expected = "delaunay: need at least 4 points not all coplanar";
  auto expect_error = [&](const std::vector<Vec3>& pts) {
    try {
      (void)delaunay(pts);
      ADD_FAILURE() << "no error for " << pts.size() << " degenerate points";
    } catch (const volsig::Error& e) {
      EXPECT_EQ(std::string(e.what()), expected);
    }
  };
  expect_error({});
  expect_error({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  std::vector<Vec3> plane;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) plane.push_back({0.1 * i, 0.2 * j, 0.5});
  expect_error(plane);
  expect_error({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}, {4, 4, 4}});  // collinear
  // Four points in general position are enough: one tet.
  const TetMesh one = delaunay({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
  ASSERT_EQ(one.tets.size(), 1u);
}

}  // namespace
