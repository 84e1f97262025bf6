// SPDX-License-Identifier: MIT
#pragma once
// Internal to src/simplify: the small geometry of tets and triangles the collapses test.
#include <array>

#include "volsig/geometry.hpp"

namespace volsig::simplify::detail {

inline Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
// Signed volume, positive when (b − a, c − a, d − a) is right-handed.
inline double tet_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return dot(sub(b, a), cross(sub(c, a), sub(d, a))) / 6.0;
}
// (b − a) × (c − a): twice the area, along the normal.
inline Vec3 triangle_normal(const Vec3& a, const Vec3& b, const Vec3& c) { return cross(sub(b, a), sub(c, a)); }

// Barycentric coordinates of x in tet (a, b, c, d); all four ≥ 0 inside. A flat tet gives
// −∞ for every coordinate (it holds nothing).
std::array<double, 4> barycentric(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
// The interpolant at clamped coordinates: outside points take the nearest face's blend.
double interpolate(std::array<double, 4> w, double fa, double fb, double fc, double fd);
// Euclidean distance from x to triangle (a, b, c) (Ericson, Real-Time Collision Detection §5.1.5).
double point_triangle_distance(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace volsig::simplify::detail
