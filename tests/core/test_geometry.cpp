// SPDX-License-Identifier: MIT
// Grid → tets splitting, face adjacency and edge statistics, checked against counts and
// lengths derived by hand for small grids.
#include <tbb/global_control.h>

#include <cmath>
#include <set>

#include "support/test_support.hpp"
#include "volsig/geometry.hpp"

namespace volsig {
namespace {


GridGeometry grid(std::int64_t nx, std::int64_t ny, std::int64_t nz, Vec3 spacing = {1, 1, 1}) {
  GridGeometry g;
  g.dims = {nx, ny, nz};
  g.spacing = spacing;
  return g;
}

TEST(SignedVolume, CornerTetIsOneSixthWithOrientationSign) {
  TetMesh m;
  m.points = {{0, 0, 0}, {2, 0, 0}, {0, 3, 0}, {0, 0, 4}};
  EXPECT_DOUBLE_EQ(signed_volume(m, {0, 1, 2, 3}), 2.0 * 3 * 4 / 6);
  EXPECT_DOUBLE_EQ(signed_volume(m, {0, 2, 1, 3}), -2.0 * 3 * 4 / 6);  // two vertices swapped
  m.points.push_back({1, 1, 0});  // coplanar with 0, 1, 2
  EXPECT_DOUBLE_EQ(signed_volume(m, {0, 1, 2, 4}), 0.0);
}

TEST(GridToTets, FiveTetsPerCellFillTheBoxExactly) {
  const GridGeometry g = grid(4, 3, 5, {0.5, 2.0, 1.5});
  const TetMesh m = grid_to_tets(g);
  ASSERT_EQ(m.tets.size(), 5u * 3 * 2 * 4);
  double total = 0;
  for (const Tet& t : m.tets) {
    const double v = std::abs(signed_volume(m, t));
    // Each corner tet is 1/6 of its cell, the central one 1/3: never degenerate.
    EXPECT_GT(v, 0.16 * 0.5 * 2.0 * 1.5);
    total += v;
  }
  EXPECT_NEAR(total, 3 * 0.5 * 2 * 2.0 * 4 * 1.5, 1e-9);
}

TEST(GridToTets, OneCellHasTwelveAxisEdgesAndSixFaceDiagonals) {
  // The 5-tet split of a cube uses every cube edge and one diagonal per face, no body
  // diagonal: 18 edges, mean (12 + 6√2)/18, max √2.
  const EdgeStats e = compute_edge_stats(grid_to_tets(grid(2, 2, 2)));
  EXPECT_EQ(e.edges, 18u);
  EXPECT_NEAR(e.mean, (12 + 6 * std::sqrt(2.0)) / 18, 1e-12);
  EXPECT_NEAR(e.max, std::sqrt(2.0), 1e-12);
}

TEST(GridToTets, NeighbouringCellsShareFaceDiagonals) {
  // Two cells side by side: 20 axis edges and 11 quad faces. A conforming split cuts each
  // face along one diagonal (31 edges); a non-conforming one would cut the shared face
  // twice (32) and leave unpaired triangles there.
  const TetMesh m = grid_to_tets(grid(3, 2, 2));
  EXPECT_EQ(compute_edge_stats(m).edges, 31u);
  const FaceAdjacency adj = compute_face_adjacency(m);
  EXPECT_EQ(adj.boundary_faces, 20u);  // 10 outer quads × 2 triangles
  EXPECT_EQ(adj.nonmanifold_faces, 0u);
}

TEST(FaceAdjacency, IsSymmetricAndCountsTheHull) {
  const std::int64_t n = 5;
  const TetMesh m = grid_to_tets(grid(n, n, n));
  const FaceAdjacency adj = compute_face_adjacency(m);
  ASSERT_EQ(adj.neighbour.size(), 4 * m.tets.size());
  // 6 faces of (n−1)² quads, 2 triangles each.
  EXPECT_EQ(adj.boundary_faces, static_cast<std::size_t>(12 * (n - 1) * (n - 1)));
  std::size_t boundary = 0;
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    for (int f = 0; f < 4; ++f) {
      const std::int64_t o = adj.neighbour[4 * t + f];
      if (o < 0) {
        ++boundary;
        continue;
      }
      // The neighbour points back at us through exactly one of its faces, and the two
      // tets share the three vertices of face f.
      int back = 0;
      for (int g = 0; g < 4; ++g) back += adj.neighbour[4 * o + g] == std::int64_t(t);
      EXPECT_EQ(back, 1);
      std::set<std::uint32_t> mine, theirs(m.tets[o].begin(), m.tets[o].end());
      for (int i = 0; i < 4; ++i)
        if (i != f) mine.insert(m.tets[t][i]);
      for (auto v : mine) EXPECT_TRUE(theirs.count(v));
    }
  EXPECT_EQ(boundary, adj.boundary_faces);
}

TEST(FaceAdjacency, ReportsFacesSharedByThreeTets) {
  TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}, {1, 1, 1}};
  m.tets = {{0, 1, 2, 3}, {0, 1, 2, 4}, {0, 1, 2, 5}};
  const FaceAdjacency adj = compute_face_adjacency(m);
  EXPECT_EQ(adj.nonmanifold_faces, 3u);
  for (std::size_t t = 0; t < 3; ++t) EXPECT_EQ(adj.neighbour[4 * t + 3], -1);
}

TEST(EdgeStats, SingleTetWithKnownEdges) {
  TetMesh m;
  m.points = {{0, 0, 0}, {3, 0, 0}, {0, 4, 0}, {0, 0, 12}};
  m.tets = {{0, 1, 2, 3}};
  const EdgeStats e = compute_edge_stats(m);
  // 3, 4, 12, 5 (3-4), sqrt(153) (3-12), sqrt(160) (4-12).
  EXPECT_EQ(e.edges, 6u);
  EXPECT_NEAR(e.mean, (3 + 4 + 12 + 5 + std::sqrt(153.0) + std::sqrt(160.0)) / 6, 1e-12);
  EXPECT_NEAR(e.max, std::sqrt(160.0), 1e-12);
}

TEST(FaceAdjacency, SameResultWithOneThreadAndMany) {
  const TetMesh m = grid_to_tets(grid(9, 7, 6));
  FaceAdjacency one;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = compute_face_adjacency(m);
  }
  const FaceAdjacency many = compute_face_adjacency(m);
  EXPECT_EQ(one.neighbour, many.neighbour);
}

TEST(GridGeometry, PositionsAndBoundsFollowDirectionAndSpacing) {
  GridGeometry g = grid(3, 4, 5, {1, 2, 3});
  g.origin = {10, 20, 30};
  g.direction = {1, 0, 0, 0, -1, 0, 0, 0, -1};  // LIDC2's TransformMatrix
  const Vec3 p = g.position(2, 3, 4);
  EXPECT_DOUBLE_EQ(p[0], 12);
  EXPECT_DOUBLE_EQ(p[1], 20 - 6);
  EXPECT_DOUBLE_EQ(p[2], 30 - 12);
  const auto b = g.bounds();
  EXPECT_DOUBLE_EQ(b[2], 14);
  EXPECT_DOUBLE_EQ(b[3], 20);
  EXPECT_DOUBLE_EQ(b[4], 18);
  EXPECT_DOUBLE_EQ(b[5], 30);
  EXPECT_FALSE(g.axis_aligned());
}

}  // namespace
}  // namespace volsig
