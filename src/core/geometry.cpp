// SPDX-License-Identifier: MIT
#include <algorithm>
#include <cmath>
#include <limits>

#include "volsig/error.hpp"
#include "volsig/geometry.hpp"

namespace volsig {

Vec3 GridGeometry::position(std::int64_t i, std::int64_t j, std::int64_t k) const {
  const double a[3] = {double(i) * spacing[0], double(j) * spacing[1], double(k) * spacing[2]};
  Vec3 p = origin;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) p[r] += direction[3 * r + c] * a[c];
  return p;
}

GridGeometry cube_grid(std::int64_t n, double lo, double hi) {
  GridGeometry g;
  g.dims = {n, n, n};
  g.origin = {lo, lo, lo};
  const double h = (hi - lo) / static_cast<double>(n - 1);
  g.spacing = {h, h, h};
  return g;
}

bool GridGeometry::axis_aligned() const {
  return direction == std::array<double, 9>{1, 0, 0, 0, 1, 0, 0, 0, 1};
}

std::array<double, 9> GridGeometry::world_to_index() const {
  std::array<double, 9> m = direction;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m[3 * r + c] *= spacing[c];
  const double a = m[0], b = m[1], c = m[2], d = m[3], e = m[4], f = m[5], g = m[6], h = m[7], i = m[8];
  const double det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
  if (!(std::abs(det) > 1e-300) || !std::isfinite(det))
    throw Error("", "direction", "the grid's direction matrix is singular");
  return {(e * i - f * h) / det, (c * h - b * i) / det, (b * f - c * e) / det,
          (f * g - d * i) / det, (a * i - c * g) / det, (c * d - a * f) / det,
          (d * h - e * g) / det, (b * g - a * h) / det, (a * e - b * d) / det};
}

namespace {
void grow(std::array<double, 6>& b, const Vec3& p) {
  for (int a = 0; a < 3; ++a) {
    b[2 * a] = std::min(b[2 * a], p[a]);
    b[2 * a + 1] = std::max(b[2 * a + 1], p[a]);
  }
}
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

std::array<double, 6> GridGeometry::bounds() const {
  std::array<double, 6> b{kInf, -kInf, kInf, -kInf, kInf, -kInf};
  // The node positions are an affine image of the index box: its 8 corners bound it.
  for (int c = 0; c < 8; ++c)
    grow(b, position((c & 1) ? dims[0] - 1 : 0, (c & 2) ? dims[1] - 1 : 0,
                     (c & 4) ? dims[2] - 1 : 0));
  return b;
}

std::array<double, 6> TetMesh::bounds() const {
  std::array<double, 6> b{kInf, -kInf, kInf, -kInf, kInf, -kInf};
  for (const auto& p : points) grow(b, p);
  return b;
}

double signed_volume(const TetMesh& m, const Tet& t) {
  const Vec3 &a = m.points[t[0]], &b = m.points[t[1]], &c = m.points[t[2]], &d = m.points[t[3]];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
          u[2] * (v[0] * w[1] - v[1] * w[0])) /
         6.0;
}

}  // namespace volsig
