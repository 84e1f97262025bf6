// SPDX-License-Identifier: MIT
// 1D TF lookup (METHODS.md §7): colour and opacity are two independent piecewise-linear
// point lists, as ParaView keeps them. Constant beyond the end points; two points at the
// same x make a step, and a value exactly at the step takes the later point (the list is
// read as right-continuous, like ParaView's "sharpness 0" steps).
#include <algorithm>

#include "volsig/tf/model.hpp"

namespace volsig::tf {

namespace {

// Index k of the first point with x > v: the segment is [k − 1, k]; k == 0 or k == n are
// the constant ends. Because x_{k−1} ≤ v < x_k the segment never has zero width.
template <class Point>
std::size_t segment_end(const std::vector<Point>& pts, double v) {
  return static_cast<std::size_t>(
      std::upper_bound(pts.begin(), pts.end(), v,
                       [](double x, const Point& p) { return x < p.x; }) -
      pts.begin());
}

template <class Point>
double fraction(const Point& p0, const Point& p1, double v) {
  return (v - p0.x) / (p1.x - p0.x);
}

float lerp(float a, float b, double t) {
  return static_cast<float>(a + (static_cast<double>(b) - a) * t);
}

}  // namespace

Rgba Curve1D::at(double v) const {
  Rgba out;
  if (!colour.empty()) {
    const std::size_t k = segment_end(colour, v);
    if (k == 0 || k == colour.size()) {
      const ColourPoint& p = colour[k == 0 ? 0 : k - 1];
      out.r = p.r, out.g = p.g, out.b = p.b;
    } else {
      const ColourPoint& p0 = colour[k - 1];
      const ColourPoint& p1 = colour[k];
      const double t = fraction(p0, p1, v);
      out.r = lerp(p0.r, p1.r, t), out.g = lerp(p0.g, p1.g, t), out.b = lerp(p0.b, p1.b, t);
    }
  }
  if (!opacity.empty()) {
    const std::size_t k = segment_end(opacity, v);
    if (k == 0 || k == opacity.size()) {
      out.a = opacity[k == 0 ? 0 : k - 1].a;
    } else {
      const OpacityPoint& p0 = opacity[k - 1];
      const OpacityPoint& p1 = opacity[k];
      out.a = lerp(p0.a, p1.a, fraction(p0, p1, v));
    }
  }
  return out;
}

}  // namespace volsig::tf
