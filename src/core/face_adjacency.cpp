// SPDX-License-Identifier: MIT
// Face adjacency and edge statistics of tetrahedral meshes, both by sorting keys: no hash
// tables, deterministic, O(n log n), parallel.
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>

#include "volsig/geometry.hpp"

namespace volsig {

namespace {

struct FaceKey {
  std::uint32_t a, b, c;  // sorted vertex ids
  std::uint64_t slot;     // 4·tet + local face
  bool same_face(const FaceKey& o) const { return a == o.a && b == o.b && c == o.c; }
  bool operator<(const FaceKey& o) const {
    if (a != o.a) return a < o.a;
    if (b != o.b) return b < o.b;
    if (c != o.c) return c < o.c;
    return slot < o.slot;
  }
};

}  // namespace

FaceAdjacency compute_face_adjacency(const TetMesh& mesh) {
  const std::size_t n = mesh.tets.size();
  std::vector<FaceKey> keys(4 * n);
  for (std::size_t t = 0; t < n; ++t) {
    const Tet& tet = mesh.tets[t];
    for (int f = 0; f < 4; ++f) {
      std::uint32_t v[3];
      int m = 0;
      for (int i = 0; i < 4; ++i)
        if (i != f) v[m++] = tet[i];
      std::sort(v, v + 3);
      keys[4 * t + f] = {v[0], v[1], v[2], 4 * t + f};
    }
  }
  tbb::parallel_sort(keys.begin(), keys.end());

  FaceAdjacency adj;
  adj.neighbour.assign(4 * n, -1);
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i + 1;
    while (j < keys.size() && keys[j].same_face(keys[i])) ++j;
    if (j - i == 2) {
      adj.neighbour[keys[i].slot] = static_cast<std::int64_t>(keys[i + 1].slot / 4);
      adj.neighbour[keys[i + 1].slot] = static_cast<std::int64_t>(keys[i].slot / 4);
    } else if (j - i == 1) {
      ++adj.boundary_faces;
    } else {
      adj.nonmanifold_faces += j - i;
    }
    i = j;
  }
  return adj;
}

EdgeStats compute_edge_stats(const TetMesh& mesh) {
  static constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  std::vector<std::uint64_t> edges;
  edges.reserve(6 * mesh.tets.size());
  for (const Tet& t : mesh.tets)
    for (const auto& e : kEdges) {
      const std::uint64_t a = std::min(t[e[0]], t[e[1]]), b = std::max(t[e[0]], t[e[1]]);
      edges.push_back(a << 32 | b);
    }
  tbb::parallel_sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());

  EdgeStats s;
  double sum = 0;
  for (std::uint64_t e : edges) {
    const Vec3& p = mesh.points[e >> 32];
    const Vec3& q = mesh.points[e & 0xffffffffu];
    const double len = std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]);
    sum += len;
    s.max = std::max(s.max, len);
  }
  s.edges = edges.size();
  if (s.edges > 0) s.mean = sum / static_cast<double>(s.edges);
  return s;
}

}  // namespace volsig
