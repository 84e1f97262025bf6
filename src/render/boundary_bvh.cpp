// SPDX-License-Identifier: MIT
// The boundary-face BVH (boundary_bvh.hpp). Boxes are stored in float and grown by a
// small pad, so the float slab test never culls a face the exact (double) face test
// would hit, including faces that lie in a box side the ray runs along.
#include "boundary_bvh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace volsig::render::detail {

namespace {

constexpr int kMaxDepth = 64;            // traversal stack; median splits stay far below it
constexpr double kRelativePad = 1e-5;    // box growth, relative to the scene's size

struct RaySlab {
  float o[3], inv[3];
  explicit RaySlab(const RayFrame& r) {
    for (int a = 0; a < 3; ++a) {
      o[a] = static_cast<float>(r.origin[a]);
      inv[a] = 1.0f / static_cast<float>(r.dir[a]);  // ±inf on an axis-parallel ray
    }
  }
  // Entry parameter of the box within [t0, t1], or +inf when it is missed. NaN (0·inf:
  // a ray in a box side) fails every comparison and so leaves the interval unchanged.
  float enter(const float* lo, const float* hi, float t0, float t1) const {
    for (int a = 0; a < 3; ++a) {
      float n = (lo[a] - o[a]) * inv[a], f = (hi[a] - o[a]) * inv[a];
      if (n > f) std::swap(n, f);
      if (n > t0) t0 = n;
      if (f < t1) t1 = f;
    }
    return t0 <= t1 ? t0 : std::numeric_limits<float>::infinity();
  }
};

}  // namespace

BoundaryBvh::BoundaryBvh(const std::vector<Vec3>& points, std::vector<BoundaryFace> faces)
    : faces_(std::move(faces)) {
  if (faces_.empty()) return;
  if (faces_.size() >= std::numeric_limits<std::uint32_t>::max() / 2)
    throw std::logic_error("boundary BVH: too many faces");
  double extent = 0;
  std::vector<Vec3> centroid(faces_.size());
  for (std::size_t i = 0; i < faces_.size(); ++i) {
    Vec3 c{0, 0, 0};
    for (std::uint32_t v : faces_[i].v)
      for (int a = 0; a < 3; ++a) {
        c[a] += points[v][a] / 3;
        extent = std::max(extent, std::abs(points[v][a]));
      }
    centroid[i] = c;
  }
  pad_ = static_cast<float>(kRelativePad * std::max(extent, 1e-30));
  std::vector<std::uint32_t> order(faces_.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  nodes_.reserve(2 * faces_.size() / kLeafFaces + 1);
  build(order, centroid, points, 0, static_cast<std::uint32_t>(order.size()));
  std::vector<BoundaryFace> sorted(faces_.size());
  for (std::size_t i = 0; i < order.size(); ++i) sorted[i] = faces_[order[i]];
  faces_ = std::move(sorted);
}

std::uint32_t BoundaryBvh::build(std::vector<std::uint32_t>& order,
                                 const std::vector<Vec3>& centroid,
                                 const std::vector<Vec3>& points, std::uint32_t begin,
                                 std::uint32_t end) {
  const auto me = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back({});
  double lo[3], hi[3], clo[3], chi[3];
  for (int a = 0; a < 3; ++a) lo[a] = clo[a] = INFINITY, hi[a] = chi[a] = -INFINITY;
  for (std::uint32_t i = begin; i < end; ++i) {
    for (std::uint32_t v : faces_[order[i]].v)
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], points[v][a]), hi[a] = std::max(hi[a], points[v][a]);
    for (int a = 0; a < 3; ++a)
      clo[a] = std::min(clo[a], centroid[order[i]][a]), chi[a] = std::max(chi[a], centroid[order[i]][a]);
  }
  Node& n = nodes_[me];
  for (int a = 0; a < 3; ++a) {
    n.lo[a] = static_cast<float>(lo[a]) - pad_;
    n.hi[a] = static_cast<float>(hi[a]) + pad_;
  }
  if (end - begin <= kLeafFaces) {
    n.index = begin;
    n.count = end - begin;
    return me;
  }
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (chi[a] - clo[a] > chi[axis] - clo[axis]) axis = a;
  const std::uint32_t mid = begin + (end - begin) / 2;
  // Ties broken by index, so the tree (and every image) is the same on every run.
  std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                   [&](std::uint32_t x, std::uint32_t y) {
                     const double cx = centroid[x][axis], cy = centroid[y][axis];
                     return cx < cy || (cx == cy && x < y);
                   });
  build(order, centroid, points, begin, mid);
  const std::uint32_t right = build(order, centroid, points, mid, end);
  nodes_[me].index = right;  // `n` may dangle: the vector grew
  nodes_[me].count = 0;
  return me;
}

bool BoundaryBvh::hits_bounds(const RayFrame& ray) const {
  if (nodes_.empty()) return false;
  const RaySlab slab(ray);
  return slab.enter(nodes_[0].lo, nodes_[0].hi, 0.0f, std::numeric_limits<float>::infinity()) <
         std::numeric_limits<float>::infinity();
}

bool BoundaryBvh::first_entry(const RayFrame& ray, const std::vector<Vec3>& points, double t_min,
                              bool strict, std::int64_t skip, BoundaryHit& hit) const {
  if (nodes_.empty()) return false;
  const RaySlab slab(ray);
  const float inf = std::numeric_limits<float>::infinity();
  const float slack = 4 * pad_;  // the slab test runs in float on padded boxes
  double best = INFINITY;
  bool found = false;
  const auto box_t1 = [&] { return found ? static_cast<float>(best) + slack : inf; };
  const float box_t0 = static_cast<float>(t_min) - slack;

  std::uint32_t stack[kMaxDepth];
  int top = 0;
  if (slab.enter(nodes_[0].lo, nodes_[0].hi, box_t0, inf) == inf) return false;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (n.count == 0) {
      const std::uint32_t l = static_cast<std::uint32_t>(&n - nodes_.data()) + 1, r = n.index;
      const float tl = slab.enter(nodes_[l].lo, nodes_[l].hi, box_t0, box_t1());
      const float tr = slab.enter(nodes_[r].lo, nodes_[r].hi, box_t0, box_t1());
      // Nearer child on top of the stack.
      if (tl <= tr) {
        if (tr < inf) stack[top++] = r;
        if (tl < inf) stack[top++] = l;
      } else {
        if (tl < inf) stack[top++] = l;
        stack[top++] = r;
      }
      if (top > kMaxDepth - 2) throw std::logic_error("boundary BVH: stack overflow");
      continue;
    }
    for (std::uint32_t i = n.index; i < n.index + n.count; ++i) {
      if (static_cast<std::int64_t>(i) == skip) continue;
      const BoundaryFace& f = faces_[i];
      RayVertex v[3];
      for (int k = 0; k < 3; ++k) v[k] = ray.see(f.v[k], points[f.v[k]]);
      const double s0 = side(ray, v[0], v[1]), s1 = side(ray, v[1], v[2]), s2 = side(ray, v[2], v[0]);
      if (!(s0 >= 0 && s1 >= 0 && s2 >= 0)) continue;  // missed, or leaving through it
      const double sum = s0 + s1 + s2;
      if (!(sum > 0)) continue;  // the ray lies in the face's plane
      // Weights of v0, v1, v2: the sides of the opposite edges.
      const double t = (s1 * v[0].s + s2 * v[1].s + s0 * v[2].s) / sum;
      if (t < t_min || (strict && t == t_min) || !(t < best)) continue;
      best = t;
      found = true;
      hit.face = i;
      hit.t = t;
      for (int k = 0; k < 3; ++k) hit.v[k] = v[k];
      hit.side[0] = s0;
      hit.side[1] = s1;
      hit.side[2] = s2;
    }
  }
  return found;
}

}  // namespace volsig::render::detail
