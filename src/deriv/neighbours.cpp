// SPDX-License-Identifier: MIT
// Neighbourhoods of mesh samples (METHODS.md §2 "Unstructured grids"): k nearest
// neighbours from one nanoflann k-d tree, or the 1-ring / 2-ring of the tet mesh.
#include "volsig/neighbours.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>

#include "volsig/error.hpp"

namespace volsig::deriv {
namespace {

// nanoflann's dataset adaptor over the caller's points (no copy).
struct PointCloud {
  const std::vector<Vec3>& points;
  std::size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return points[i][dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;  // let nanoflann compute it
  }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloud>,
                                                   PointCloud, 3, std::uint32_t>;

// Leaf size of the k-d tree: measured on 10⁶ uniform points with k = 32, 16 beats
// nanoflann's default of 10 slightly and larger leaves lose again (docs/PERFORMANCE.md).
constexpr std::size_t kLeafSize = 16;

// A k-NN result set ordered by (squared distance, index), skipping the query point
// itself. nanoflann's KNNResultSet orders by distance only, so which of several
// equidistant points survive would depend on the tree traversal; with this order the
// result is exactly the k smallest (distance, index) pairs, the same as a brute-force
// search, which makes ties (grid-like point sets, duplicates) deterministic.
class OrderedResultSet {
 public:
  using DistanceType = double;
  using IndexType = std::uint32_t;

  OrderedResultSet(std::uint32_t self, std::size_t capacity, std::uint32_t* index,
                   double* dist2)
      : self_(self), capacity_(capacity), index_(index), dist2_(dist2) {}

  std::size_t size() const { return count_; }
  bool full() const { return count_ == capacity_; }

  bool addPoint(double d2, std::uint32_t i) {
    if (i == self_) return true;
    if (capacity_ == 0) return true;
    if (full() && !less(d2, i, dist2_[count_ - 1], index_[count_ - 1])) return true;
    std::size_t pos = full() ? count_ - 1 : count_;
    while (pos > 0 && less(d2, i, dist2_[pos - 1], index_[pos - 1])) {
      dist2_[pos] = dist2_[pos - 1];
      index_[pos] = index_[pos - 1];
      --pos;
    }
    dist2_[pos] = d2;
    index_[pos] = i;
    if (!full()) ++count_;
    return true;
  }

  // nanoflann admits a point only when its distance is strictly below this, and prunes
  // a branch when its lower bound exceeds it: report a value a hair above the current
  // worst, so that points tying with it reach addPoint (which decides by index) and
  // rounding in the branch bounds cannot prune a tying point.
  double worstDist() const {
    if (!full() || count_ == 0) return std::numeric_limits<double>::max();
    const double worst = dist2_[count_ - 1];
    return worst > 0.0 ? worst * (1.0 + 1e-12) : std::numeric_limits<double>::denorm_min();
  }

 private:
  static bool less(double da, std::uint32_t ia, double db, std::uint32_t ib) {
    return da < db || (da == db && ia < ib);
  }
  std::uint32_t self_;
  std::size_t capacity_;
  std::size_t count_ = 0;
  std::uint32_t* index_;
  double* dist2_;
};

double distance(const Vec3& a, const Vec3& b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

void check_index_range(std::size_t n) {
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw Error("neighbours: more than 2^32 points are not supported");
}

// Sorted, unique edge neighbours of every point (CSR), from the 6 edges of each tet.
// Counting first and sorting each row in parallel avoids sorting all 12·T half-edges.
void ring1_rows(const TetMesh& mesh, std::vector<std::size_t>& offsets,
                std::vector<std::uint32_t>& index) {
  const std::size_t n = mesh.points.size();
  std::vector<std::size_t> raw(n + 1, 0);
  for (const Tet& t : mesh.tets)
    for (std::uint32_t v : t) {
      if (v >= n) throw Error("ring neighbours: a tet references a missing point");
      raw[v + 1] += 3;
    }
  for (std::size_t i = 0; i < n; ++i) raw[i + 1] += raw[i];
  std::vector<std::uint32_t> half(raw[n]);
  std::vector<std::size_t> fill(raw.begin(), raw.end() - 1);
  for (const Tet& t : mesh.tets)
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        if (a != b) half[fill[t[a]]++] = t[b];
  std::vector<std::size_t> unique_count(n, 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      auto first = half.begin() + static_cast<std::ptrdiff_t>(raw[i]);
      auto last = half.begin() + static_cast<std::ptrdiff_t>(raw[i + 1]);
      std::sort(first, last);
      unique_count[i] = static_cast<std::size_t>(std::unique(first, last) - first);
    }
  });
  offsets.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) offsets[i + 1] = offsets[i] + unique_count[i];
  index.resize(offsets[n]);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i)
      std::copy_n(half.begin() + static_cast<std::ptrdiff_t>(raw[i]), unique_count[i],
                  index.begin() + static_cast<std::ptrdiff_t>(offsets[i]));
  });
}

// Row i of ring2: ring1(i) ∪ ring1(j) for j in ring1(i), without i, sorted.
void ring2_row(const std::vector<std::size_t>& off1, const std::vector<std::uint32_t>& idx1,
               std::size_t i, std::vector<std::uint32_t>& row) {
  row.clear();
  for (std::size_t a = off1[i]; a < off1[i + 1]; ++a) {
    const std::uint32_t j = idx1[a];
    row.push_back(j);
    for (std::size_t b = off1[j]; b < off1[j + 1]; ++b)
      if (idx1[b] != i) row.push_back(idx1[b]);
  }
  std::sort(row.begin(), row.end());
  row.erase(std::unique(row.begin(), row.end()), row.end());
}

void fill_distances(const std::vector<Vec3>& points, Neighbours& nb) {
  nb.distance.resize(nb.index.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nb.size()), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i)
      for (std::size_t a = nb.offsets[i]; a < nb.offsets[i + 1]; ++a)
        nb.distance[a] = static_cast<float>(distance(points[i], points[nb.index[a]]));
  });
}

// For each point, the lowest index at its exact position (itself where it has no twin),
// and how many points have a lower-indexed twin. Sorting by position finds the groups.
std::pair<std::vector<std::uint32_t>, std::size_t> coincident_groups(const std::vector<Vec3>& points) {
  const std::size_t n = points.size();
  for (std::size_t i = 0; i < n; ++i)  // the sort below needs an order: no NaN
    for (double c : points[i])
      if (!std::isfinite(c))
        throw Error("neighbours: point " + std::to_string(i) + " has a non-finite coordinate");
  std::vector<std::uint32_t> order(n), rep(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = rep[i] = static_cast<std::uint32_t>(i);
  tbb::parallel_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return points[a] < points[b] || (points[a] == points[b] && a < b);
  });
  std::size_t twins = 0;
  for (std::size_t a = 1; a < n; ++a)
    if (points[order[a]] == points[order[a - 1]]) {
      rep[order[a]] = rep[order[a - 1]];
      ++twins;
    }
  return {std::move(rep), twins};
}

}  // namespace

Neighbours knn_neighbours(const std::vector<Vec3>& points, std::size_t k) {
  const std::size_t n = points.size();
  check_index_range(n);
  // Coincident points are merged for the search (METHODS.md §2): the tree holds one point
  // per position, the lowest-indexed, so a twin neither takes a slot beside its group nor
  // appears in its own row. Without twins, `unique` is every point.
  // Named members, not a structured binding: the lambdas below use the count, and
  // clang before 16 cannot capture a binding.
  const auto groups = coincident_groups(points);
  const auto& rep = groups.first;
  const std::size_t twins = groups.second;
  std::vector<std::uint32_t> unique;  // tree index → point index
  std::vector<std::uint32_t> slot(n);  // point index → its position's tree index
  unique.reserve(n - twins);
  for (std::size_t i = 0; i < n; ++i) {
    if (rep[i] == i) unique.push_back(static_cast<std::uint32_t>(i));
    slot[i] = rep[i] == i ? static_cast<std::uint32_t>(unique.size() - 1) : slot[rep[i]];
  }
  std::vector<Vec3> unique_points;
  if (twins > 0) {
    unique_points.reserve(unique.size());
    for (std::uint32_t i : unique) unique_points.push_back(points[i]);
  }
  const std::vector<Vec3>& tree_points = twins > 0 ? unique_points : points;
  const std::size_t m = tree_points.size();
  // k ≥ m − 1: every other position (METHODS.md §2: k larger than the point count).
  const std::size_t kk = m == 0 ? 0 : std::min(k, m - 1);
  Neighbours nb;
  nb.kind = NeighbourhoodKind::knn;
  nb.merged = twins;
  nb.offsets.resize(n + 1);
  for (std::size_t i = 0; i <= n; ++i) nb.offsets[i] = i * kk;
  nb.index.resize(n * kk);
  nb.distance.resize(n * kk);
  if (kk == 0) return nb;

  const PointCloud cloud{tree_points};
  const KdTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize));
  // Queries run in the tree's leaf order (vAcc), so that consecutive queries walk the
  // same nodes and points: on 10⁶ random points this is several times faster than the
  // input order, whose neighbours are scattered over memory. Each row is still written
  // at its own point's place, so the order does not show in the result. A twin's row
  // is its group's, queried once more.
  const std::vector<std::uint32_t>& order = tree.vAcc;
  std::vector<std::uint32_t> twin_rows;
  for (std::size_t i = 0; i < n && twins > 0; ++i)
    if (rep[i] != i) twin_rows.push_back(static_cast<std::uint32_t>(i));
  const std::size_t queries = m + twin_rows.size();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, queries, 256), [&](const auto& r) {
    std::vector<double> dist2(kk);
    for (std::size_t pos = r.begin(); pos != r.end(); ++pos) {
      const std::size_t i = pos < m ? (twins > 0 ? unique[order[pos]] : order[pos]) : twin_rows[pos - m];
      std::uint32_t* row = nb.index.data() + i * kk;
      OrderedResultSet result(slot[i], kk, row, dist2.data());
      tree.findNeighbors(result, points[i].data(), nanoflann::SearchParams());
      // Tree indices back to point indices; nanoflann's squared distances to Euclidean.
      for (std::size_t a = 0; a < kk; ++a) {
        if (twins > 0) row[a] = unique[row[a]];
        nb.distance[i * kk + a] = static_cast<float>(std::sqrt(dist2[a]));
      }
    }
  });
  return nb;
}

Neighbours ring_neighbours(const TetMesh& mesh, int rings) {
  if (rings != 1 && rings != 2)
    throw Error("ring neighbours: rings must be 1 or 2, got " + std::to_string(rings));
  const std::size_t n = mesh.points.size();
  check_index_range(n);
  Neighbours nb;
  nb.kind = rings == 1 ? NeighbourhoodKind::ring1 : NeighbourhoodKind::ring2;
  ring1_rows(mesh, nb.offsets, nb.index);
  if (rings == 2) {
    std::vector<std::size_t> size2(n, 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const auto& r) {
      std::vector<std::uint32_t> row;
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        ring2_row(nb.offsets, nb.index, i, row);
        size2[i] = row.size();
      }
    });
    std::vector<std::size_t> off2(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i) off2[i + 1] = off2[i] + size2[i];
    std::vector<std::uint32_t> idx2(off2[n]);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const auto& r) {
      std::vector<std::uint32_t> row;
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        ring2_row(nb.offsets, nb.index, i, row);
        std::copy(row.begin(), row.end(), idx2.begin() + static_cast<std::ptrdiff_t>(off2[i]));
      }
    });
    nb.offsets = std::move(off2);
    nb.index = std::move(idx2);
  }
  fill_distances(mesh.points, nb);
  return nb;
}

}  // namespace volsig::deriv
