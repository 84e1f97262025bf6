// SPDX-License-Identifier: MIT
// k-NN against a brute-force oracle, ties and duplicates, and the 1-/2-ring of a known mesh.
#include <tbb/global_control.h>

#include <algorithm>
#include <set>
#include <utility>

#include "deriv/mesh_test_support.hpp"
#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/neighbours.hpp"

namespace volsig {
namespace {

using deriv::knn_neighbours;
using deriv::Neighbours;

double dist2(const Vec3& a, const Vec3& b) {
  double s = 0;
  for (int c = 0; c < 3; ++c) s += (a[c] - b[c]) * (a[c] - b[c]);
  return s;
}

// The k smallest (distance, index) pairs, the sample itself excluded.
std::vector<std::uint32_t> brute_force(const std::vector<Vec3>& p, std::size_t i, std::size_t k) {
  std::vector<std::pair<double, std::uint32_t>> all;
  for (std::size_t j = 0; j < p.size(); ++j)
    if (j != i) all.push_back({dist2(p[i], p[j]), static_cast<std::uint32_t>(j)});
  std::sort(all.begin(), all.end());
  all.resize(std::min(k, all.size()));
  std::vector<std::uint32_t> out;
  for (const auto& a : all) out.push_back(a.second);
  return out;
}

void expect_matches_oracle(const std::vector<Vec3>& p, std::size_t k) {
  const Neighbours nb = knn_neighbours(p, k);
  ASSERT_EQ(nb.size(), p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto row = nb.of(i);
    const auto expected = brute_force(p, i, k);
    ASSERT_EQ(std::vector<std::uint32_t>(row.begin(), row.end()), expected) << "point " << i;
    const auto d = nb.distances_of(i);
    for (std::size_t a = 0; a < row.size(); ++a) {
      EXPECT_FLOAT_EQ(d[a], static_cast<float>(std::sqrt(dist2(p[i], p[row[a]]))));
      if (a > 0) {
        EXPECT_LE(d[a - 1], d[a]);
      }
    }
  }
}

TEST(Neighbours, KnnMatchesBruteForceOnRandomPoints) {
  const auto p = test::random_points(1500, 11);
  expect_matches_oracle(p, 32);
  expect_matches_oracle(p, 1);
}

TEST(Neighbours, KnnTiesOnALatticeBrokenByIndex) {
  // Integer lattice: every distance is exact, so many neighbours tie.
  std::vector<Vec3> p;
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 6; ++i) p.push_back({double(i), double(j), double(k)});
  expect_matches_oracle(p, 7);
  expect_matches_oracle(p, 20);
}

// The k smallest (distance, index) pairs over the positions other than p[i]'s, each
// position standing as its lowest index: the merged search's definition, by brute force.
std::vector<std::uint32_t> brute_force_merged(const std::vector<Vec3>& p, std::size_t i, std::size_t k) {
  std::vector<std::pair<double, std::uint32_t>> all;
  for (std::size_t j = 0; j < p.size(); ++j) {
    bool first = true;
    for (std::size_t e = 0; e < j && first; ++e) first = p[e] != p[j];
    if (first && p[j] != p[i]) all.push_back({dist2(p[i], p[j]), static_cast<std::uint32_t>(j)});
  }
  std::sort(all.begin(), all.end());
  all.resize(std::min(k, all.size()));
  std::vector<std::uint32_t> out;
  for (const auto& a : all) out.push_back(a.second);
  return out;
}

TEST(Neighbours, KnnMergesCoincidentPoints) {
  // Index 10 three times (10, 200, 201), index 50 twice (50, 202): PLOT3D's collapsed
  // edges. No row holds a point at its own position or two points at one position; a
  // twin's row is its group's.
  auto p = test::random_points(200, 3);
  p.push_back(p[10]);
  p.push_back(p[10]);
  p.push_back(p[50]);
  const Neighbours nb = knn_neighbours(p, 8);
  EXPECT_EQ(nb.merged, 3u);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto row = nb.of(i);
    ASSERT_EQ(std::vector<std::uint32_t>(row.begin(), row.end()), brute_force_merged(p, i, 8)) << "point " << i;
    for (std::size_t a = 0; a < row.size(); ++a) {
      EXPECT_GT(nb.distances_of(i)[a], 0.0f) << "point " << i;
      EXPECT_FLOAT_EQ(nb.distances_of(i)[a], static_cast<float>(std::sqrt(dist2(p[i], p[row[a]]))));
    }
  }
  const auto same_row = [&](std::size_t a, std::size_t b) {
    return std::equal(nb.of(a).begin(), nb.of(a).end(), nb.of(b).begin(), nb.of(b).end());
  };
  EXPECT_TRUE(same_row(10, 200));
  EXPECT_TRUE(same_row(10, 201));
  EXPECT_TRUE(same_row(50, 202));
  EXPECT_EQ(knn_neighbours(test::random_points(50, 4), 8).merged, 0u);
  // Two positions only: each point's row is the other position, once.
  const Neighbours two = knn_neighbours({Vec3{0, 0, 0}, Vec3{0, 0, 0}, Vec3{1, 0, 0}}, 4);
  EXPECT_EQ(std::vector<std::uint32_t>(two.of(0).begin(), two.of(0).end()), std::vector<std::uint32_t>{2});
  EXPECT_EQ(std::vector<std::uint32_t>(two.of(1).begin(), two.of(1).end()), std::vector<std::uint32_t>{2});
  EXPECT_EQ(std::vector<std::uint32_t>(two.of(2).begin(), two.of(2).end()), std::vector<std::uint32_t>{0});
}

TEST(Neighbours, KnnRejectsNonFinitePoints) {
  EXPECT_THROW(knn_neighbours({Vec3{0, 0, 0}, Vec3{std::nan(""), 0, 0}}, 4), Error);
}

TEST(Neighbours, KnnLargerThanPointCountGivesAllOthers) {
  const auto p = test::random_points(5, 1);
  const Neighbours nb = knn_neighbours(p, 32);
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(nb.of(i).size(), 4u);
  expect_matches_oracle(p, 32);
  EXPECT_EQ(knn_neighbours({}, 4).size(), 0u);
  const Neighbours one = knn_neighbours({Vec3{0, 0, 0}}, 4);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_TRUE(one.of(0).empty());
}

TEST(Neighbours, KnnIndependentOfThreadCount) {
  const auto p = test::random_points(20000, 5);
  const Neighbours many = knn_neighbours(p, 16);
  Neighbours single;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    single = knn_neighbours(p, 16);
  }
  EXPECT_EQ(many.offsets, single.offsets);
  EXPECT_EQ(many.index, single.index);
  EXPECT_EQ(many.distance, single.distance);
}

// Edge sets straight from the tets, the oracle for the rings.
std::vector<std::set<std::uint32_t>> edge_sets(const TetMesh& m) {
  std::vector<std::set<std::uint32_t>> s(m.points.size());
  for (const Tet& t : m.tets)
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        if (a != b) s[t[a]].insert(t[b]);
  return s;
}

TEST(Neighbours, Ring1OfAGridMesh) {
  // 3×3×3 nodes, 5 tets per cell. grid_to_tets puts every cell's central tet on the nodes
  // with i+j+k odd, so such a node is joined to its 6 axis neighbours and, through the
  // central tets of its 8 cells, to the 12 face-diagonal ones: 18 (never the 8 body
  // diagonals). An even node such as the corner (0,0,0) lies only in corner tets, which
  // join it to its axis neighbours: (1,0,0) = 1, (0,1,0) = 3, (0,0,1) = 9.
  const TetMesh mesh = grid_to_tets(Index3{3, 3, 3}, [] {
    std::vector<Vec3> p;
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) p.push_back({double(i), double(j), double(k)});
    return p;
  }());
  const Neighbours nb = deriv::ring_neighbours(mesh, 1);
  EXPECT_EQ(nb.kind, deriv::NeighbourhoodKind::ring1);
  const auto centre = nb.of(13);
  ASSERT_EQ(centre.size(), 18u);
  for (std::uint32_t j : centre) {
    const int i = int(j) % 3, jj = int(j) / 3 % 3, k = int(j) / 9;
    const int off = (i != 1) + (jj != 1) + (k != 1);
    EXPECT_TRUE(off == 1 || off == 2) << "node " << j << " is a body diagonal";
  }
  EXPECT_TRUE(std::is_sorted(centre.begin(), centre.end()));
  const auto corner = nb.of(0);
  EXPECT_EQ(std::vector<std::uint32_t>(corner.begin(), corner.end()),
            (std::vector<std::uint32_t>{1, 3, 9}));
  EXPECT_FLOAT_EQ(nb.distances_of(13)[0], std::sqrt(2.0f));  // node 1 = (1,0,0)→(1,1,1)
  // Every row equals the oracle's, and the total is twice the mesh's edge count.
  const auto oracle = edge_sets(mesh);
  for (std::size_t i = 0; i < oracle.size(); ++i) {
    const auto row = nb.of(i);
    EXPECT_EQ(std::set<std::uint32_t>(row.begin(), row.end()), oracle[i]);
  }
  EXPECT_EQ(nb.index.size(), 2 * compute_edge_stats(mesh).edges);
}

TEST(Neighbours, Ring2IsRing1OfRing1) {
  const TetMesh mesh = synth::delaunay(test::random_points(3000, 9));
  const Neighbours r2 = deriv::ring_neighbours(mesh, 2);
  EXPECT_EQ(r2.kind, deriv::NeighbourhoodKind::ring2);
  const auto e = edge_sets(mesh);
  for (std::size_t i = 0; i < e.size(); i += 7) {
    std::set<std::uint32_t> expected = e[i];
    for (std::uint32_t j : e[i]) expected.insert(e[j].begin(), e[j].end());
    expected.erase(static_cast<std::uint32_t>(i));
    const auto row = r2.of(i);
    EXPECT_TRUE(std::is_sorted(row.begin(), row.end()));
    EXPECT_EQ(std::set<std::uint32_t>(row.begin(), row.end()), expected);
    EXPECT_EQ(row.size(), expected.size());
  }
  EXPECT_THROW(deriv::ring_neighbours(mesh, 3), Error);
}

}  // namespace
}  // namespace volsig
