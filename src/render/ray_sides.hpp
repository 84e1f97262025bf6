// SPDX-License-Identifier: MIT
#pragma once
// Which side of a mesh edge a ray passes (the Plücker test of Platis & Theoharis 2003 and
// Marmitt & Slusallek 2006), shared by the boundary BVH and the tet walk (METHODS.md §8).
// For a ray o + t·d and an edge (u, v), side(u, v) = d · ((u − o) × (v − o)) is the
// permuted inner product of the two lines' Plücker coordinates: its sign says on which
// side of the edge the ray passes, and for a triangle (a, b, c) the ray crosses it iff
// side(a,b), side(b,c), side(c,a) share a sign; they are then the barycentric weights of
// c, a, b. The walk is watertight because side(u, v) is always computed from the vertex
// with the lower index, so every tet around an edge sees bit-identical values: a ray can
// never slip between two faces that share the edge.
// A ray exactly through a vertex or along an edge or a face (axis-aligned views of
// structured meshes) gives sides of exactly 0, where the walk's weights become 0/0. Those
// are resolved by simulation of simplicity (Edelsbrunner & Mücke 1990): the ray origin
// is moved by ε·g1 + ε²·g2 (fixed generic directions), which adds ε·(d × g1)·(v − u) +
// ε²·(d × g2)·(v − u) to side(u, v); an exact 0 becomes ±kTiny by the sign of the first
// term that is not 0, far below any real side, so it decides signs and vanishes from
// the weights. Only an edge parallel to the ray keeps 0: the moved ray never crosses a
// face through such an edge.
#include <cstdint>

#include "volsig/geometry.hpp"

namespace volsig::render::detail {

// A mesh vertex as seen from one ray.
struct RayVertex {
  std::uint32_t id = 0;
  double p[3]{};  // position − ray origin
  double q[3]{};  // d × p
  double s = 0;   // p · d: the ray parameter of the vertex's projection onto the ray
};

struct RayFrame {
  Vec3 origin{}, dir{};  // dir of unit length: t is the world distance
  double tie1[3]{}, tie2[3]{};  // d × g1, d × g2: the simulated shift's effect on sides

  RayFrame() = default;
  RayFrame(const Vec3& o, const Vec3& d) : origin(o), dir(d) {
    // Directions no mesh edge and axis-aligned view is likely to share a plane with.
    constexpr double g1[3] = {0.5773502691896258, 0.6153846153846154, -0.5371900826446281};
    constexpr double g2[3] = {-0.3090169943749474, 0.8090169943749474, 0.4999999999999999};
    cross(d, g1, tie1);
    cross(d, g2, tie2);
  }
  static void cross(const Vec3& a, const double* b, double* out) {
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
  }

  [[gnu::always_inline]] RayVertex see(std::uint32_t id, const Vec3& x) const {
    RayVertex v;
    v.id = id;
    for (int a = 0; a < 3; ++a) v.p[a] = x[a] - origin[a];
    v.q[0] = dir[1] * v.p[2] - dir[2] * v.p[1];
    v.q[1] = dir[2] * v.p[0] - dir[0] * v.p[2];
    v.q[2] = dir[0] * v.p[1] - dir[1] * v.p[0];
    v.s = v.p[0] * dir[0] + v.p[1] * dir[1] + v.p[2] * dir[2];
    return v;
  }
};

// Stands in for an exact 0 (see above): decides signs, vanishes in sums of real sides.
inline constexpr double kTiny = 1e-200;

namespace sides {
// side(u, v) for u.id < v.id.
inline double ordered(const RayFrame& r, const RayVertex& u, const RayVertex& v) {
  const double s = u.q[0] * v.p[0] + u.q[1] * v.p[1] + u.q[2] * v.p[2];
  if (s != 0) return s;
  const double e[3] = {v.p[0] - u.p[0], v.p[1] - u.p[1], v.p[2] - u.p[2]};
  const double t1 = r.tie1[0] * e[0] + r.tie1[1] * e[1] + r.tie1[2] * e[2];
  if (t1 != 0) return t1 > 0 ? kTiny : -kTiny;
  const double t2 = r.tie2[0] * e[0] + r.tie2[1] * e[1] + r.tie2[2] * e[2];
  if (t2 != 0) return t2 > 0 ? kTiny : -kTiny;
  return 0;  // the edge is parallel to the ray
}
}  // namespace sides

// side(u, v) = (d × u')·v' = d·(u' × v'), antisymmetric, evaluated from the lower id.
// Both orders are computed and one is selected (a conditional move, not a branch: which
// id is lower is a coin toss along a walk); the same expression as sides::ordered, so
// the value is bit-identical to it. Exact zeros take the tie-breaking path.
[[gnu::always_inline]] inline double side(const RayFrame& r, const RayVertex& u, const RayVertex& v) {
  const double uv = u.q[0] * v.p[0] + u.q[1] * v.p[1] + u.q[2] * v.p[2];
  const double vu = v.q[0] * u.p[0] + v.q[1] * u.p[1] + v.q[2] * u.p[2];
  const bool lower = u.id < v.id;
  const double s = lower ? uv : -vu;
  if (s != 0) [[likely]]
    return s;
  return lower ? sides::ordered(r, u, v) : -sides::ordered(r, v, u);
}

}  // namespace volsig::render::detail
