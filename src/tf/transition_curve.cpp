// SPDX-License-Identifier: MIT
// Key-frame transition curves w = curve(s) (METHODS.md §7). The monotone curve is the
// Fritsch–Carlson piecewise cubic Hermite interpolant computed exactly as
// scipy.interpolate.PchipInterpolator does (so designs made in Python and here agree):
// interior slopes are the weighted harmonic mean of the neighbouring secants (0 where
// they change sign or one is 0), end slopes the one-sided three-point formula with
// scipy's sign and 3·secant limits; two points give the straight line.
#include <algorithm>
#include <cmath>
#include <string>

#include "volsig/error.hpp"
#include "volsig/tf/timeline.hpp"

namespace volsig::tf {

namespace {

constexpr double kEndTolerance = 1e-12;

double sign(double v) { return (v > 0) - (v < 0); }

// scipy PchipInterpolator._edge_case (after Moler, Numerical Computing with MATLAB §3.6).
double edge_slope(double h0, double h1, double m0, double m1) {
  double d = ((2 * h0 + h1) * m0 - h0 * m1) / (h0 + h1);
  if (sign(d) != sign(m0)) {
    d = 0;
  } else if (sign(m0) != sign(m1) && std::abs(d) > 3 * std::abs(m0)) {
    d = 3 * m0;
  }
  return d;
}

std::vector<double> pchip_slopes(const std::vector<std::pair<double, double>>& p) {
  const std::size_t n = p.size();
  std::vector<double> h(n - 1), m(n - 1), d(n, 0.0);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    h[i] = p[i + 1].first - p[i].first;
    m[i] = (p[i + 1].second - p[i].second) / h[i];
  }
  if (n == 2) return {m[0], m[0]};
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double m0 = m[k - 1], m1 = m[k];
    if (sign(m0) != sign(m1) || m0 == 0 || m1 == 0) continue;  // d = 0: a flat extremum
    const double w1 = 2 * h[k] + h[k - 1];
    const double w2 = h[k] + 2 * h[k - 1];
    d[k] = (w1 + w2) / (w1 / m0 + w2 / m1);
  }
  d[0] = edge_slope(h[0], h[1], m[0], m[1]);
  d[n - 1] = edge_slope(h[n - 2], h[n - 3], m[n - 2], m[n - 3]);
  return d;
}

double pchip(const std::vector<std::pair<double, double>>& p, double s) {
  if (p.size() < 2) return s;  // not validated: fall back to linear
  const auto d = pchip_slopes(p);
  const auto it = std::upper_bound(p.begin(), p.end(), s,
                                   [](double v, const auto& q) { return v < q.first; });
  std::size_t k = static_cast<std::size_t>(it - p.begin());
  k = std::clamp<std::size_t>(k, 1, p.size() - 1) - 1;  // segment [k, k + 1]
  const double h = p[k + 1].first - p[k].first;
  const double t = (s - p[k].first) / h;
  const double t2 = t * t, t3 = t2 * t;
  // Cubic Hermite basis on [0, 1].
  return (2 * t3 - 3 * t2 + 1) * p[k].second + (t3 - 2 * t2 + t) * h * d[k] +
         (-2 * t3 + 3 * t2) * p[k + 1].second + (t3 - t2) * h * d[k + 1];
}

using Kind = TransitionCurve::Kind;
constexpr CurveKindInfo kCurves[] = {
    {Kind::linear, "linear", "w = s"},
    {Kind::ease_in_out, "ease-in-out", "w = 3s^2 - 2s^3, slope 0 at both keys"},
    {Kind::hold, "hold", "w = 0 until the next key (a step)"},
    {Kind::monotone, "monotone",
     "monotone piecewise cubic (Fritsch-Carlson, as scipy's PchipInterpolator) through "
     "control points from (0, 0) to (1, 1)"},
};
static_assert(std::size(kCurves) == static_cast<std::size_t>(Kind::monotone) + 1,
              "one row per TransitionCurve::Kind");
constexpr bool in_enum_order() {
  for (std::size_t i = 0; i < std::size(kCurves); ++i)
    if (static_cast<std::size_t>(kCurves[i].id) != i) return false;
  return true;
}
static_assert(in_enum_order(), "curve_kind_name indexes kCurves by enumerator");

}  // namespace

double TransitionCurve::operator()(double s) const {
  const double c = std::clamp(s, 0.0, 1.0);
  switch (kind) {
    case Kind::linear:
      return c;
    case Kind::ease_in_out:
      return c * c * (3 - 2 * c);  // cubic Hermite with zero end slopes
    case Kind::hold:
      return c < 1 ? 0.0 : 1.0;
    case Kind::monotone:
      return pchip(points, c);
  }
  return c;
}

void TransitionCurve::validate(const std::string& path) const {
  const std::string field = path + ".points";
  if (kind != Kind::monotone) {
    if (!points.empty())
      throw Error("", field, std::string("a '") + curve_kind_name(kind) + "' curve has no points");
    return;
  }
  if (points.size() < 2)
    throw Error("", field, "a monotone curve needs at least 2 points, from (0, 0) to (1, 1)");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string at = field + "[" + std::to_string(i) + "]";
    const auto [x, y] = points[i];
    if (!std::isfinite(x) || !std::isfinite(y)) throw Error("", at, "x and y must be finite");
    if (i > 0 && !(x > points[i - 1].first))
      throw Error("", at, "x must increase strictly from point to point");
    if (i > 0 && y < points[i - 1].second)
      throw Error("", at, "y must not decrease (the curve must be monotone)");
  }
  const auto& first = points.front();
  const auto& last = points.back();
  if (std::abs(first.first) > kEndTolerance || std::abs(first.second) > kEndTolerance)
    throw Error("", field + "[0]", "the first point must be (0, 0)");
  if (std::abs(last.first - 1) > kEndTolerance || std::abs(last.second - 1) > kEndTolerance)
    throw Error("", field + "[" + std::to_string(points.size() - 1) + "]",
                "the last point must be (1, 1)");
}

std::optional<TransitionCurve::Kind> parse_curve_kind(std::string_view name) {
  for (const CurveKindInfo& c : kCurves)
    if (name == c.name) return c.id;
  return std::nullopt;
}

const char* curve_kind_name(TransitionCurve::Kind k) { return kCurves[static_cast<int>(k)].name; }

std::span<const CurveKindInfo> curve_kind_registry() { return kCurves; }

}  // namespace volsig::tf
