// SPDX-License-Identifier: MIT
// Tet and triangle geometry for the collapses (tet_geometry.hpp) and the mean ratio.
#include "simplify/tet_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "volsig/simplify.hpp"

namespace volsig::simplify {

double mean_ratio(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  using detail::sub, detail::dot;
  const Vec3 e[6] = {sub(b, a), sub(c, a), sub(d, a), sub(c, b), sub(d, b), sub(d, c)};
  double sum = 0;
  for (const Vec3& x : e) sum += dot(x, x);
  if (!(sum > 0)) return 0;
  const double v = std::abs(detail::tet_volume(a, b, c, d));
  return 12.0 * std::cbrt(9.0 * v * v) / sum;
}

namespace detail {

std::array<double, 4> barycentric(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double v = tet_volume(a, b, c, d);
  if (v == 0) {
    const double no = -std::numeric_limits<double>::infinity();
    return {no, no, no, no};
  }
  const double wa = tet_volume(x, b, c, d) / v, wb = tet_volume(a, x, c, d) / v, wc = tet_volume(a, b, x, d) / v;
  return {wa, wb, wc, 1.0 - wa - wb - wc};
}

double interpolate(std::array<double, 4> w, double fa, double fb, double fc, double fd) {
  double sum = 0;
  for (double& x : w) sum += (x = std::max(x, 0.0));
  if (!(sum > 0)) return (fa + fb + fc + fd) / 4;
  return (w[0] * fa + w[1] * fb + w[2] * fc + w[3] * fd) / sum;
}

double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  auto dist = [&](const Vec3& q) {
    const Vec3 d = sub(p, q);
    return std::sqrt(dot(d, d));
  };
  auto along = [](const Vec3& o, const Vec3& u, double t) {
    return Vec3{o[0] + t * u[0], o[1] + t * u[1], o[2] + t * u[2]};
  };
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return dist(a);
  const Vec3 bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return dist(b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return dist(along(a, ab, d1 / (d1 - d3)));
  const Vec3 cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return dist(c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return dist(along(a, ac, d2 / (d2 - d6)));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return dist(along(b, sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6))));
  const double denom = va + vb + vc;
  if (!(denom != 0)) return std::min({dist(a), dist(b), dist(c)});  // a degenerate triangle
  const double v = vb / denom, w = vc / denom;
  return dist({a[0] + ab[0] * v + ac[0] * w, a[1] + ab[1] * v + ac[1] * w, a[2] + ab[2] * v + ac[2] * w});
}

}  // namespace detail
}  // namespace volsig::simplify
