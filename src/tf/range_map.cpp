// SPDX-License-Identifier: MIT
// Range maps (METHODS.md §7 "range mapping"): before the TF lookup the scalar, normalised
// over the value axis to x ∈ [0, 1], becomes y = f(x) with f monotone piecewise-linear,
// either through user points or through the CDF of a value histogram (equalisation).
#include <algorithm>
#include <cmath>
#include <string>

#include "volsig/error.hpp"
#include "volsig/tf/range_map.hpp"

namespace volsig::tf {

namespace {

constexpr double kEndTolerance = 1e-12;  // how close x_0 and x_n must be to 0 and 1

using Points = std::vector<std::pair<double, double>>;

// Linear interpolation through sorted points, constant beyond the ends.
double through(const Points& pts, double x) {
  const auto it = std::upper_bound(pts.begin(), pts.end(), x,
                                   [](double v, const auto& p) { return v < p.first; });
  if (it == pts.begin()) return pts.front().second;
  if (it == pts.end()) return pts.back().second;
  const auto& p0 = *(it - 1);
  const auto& p1 = *it;
  return p0.second + (x - p0.first) / (p1.first - p0.first) * (p1.second - p0.second);
}

Points identity_points() { return {{0.0, 0.0}, {1.0, 1.0}}; }

using Kind = RangeMap::Kind;
constexpr RangeMapKindInfo kKinds[] = {
    {Kind::identity, "identity", "y = x"},
    {Kind::piecewise, "piecewise",
     "monotone piecewise-linear through points from x = 0 to x = 1"},
    {Kind::equalize, "equalize",
     "histogram equalisation: the CDF of a value histogram, linear inside each bin"},
};
static_assert(std::size(kKinds) == static_cast<std::size_t>(Kind::equalize) + 1,
              "one row per RangeMap::Kind");

}  // namespace

std::span<const RangeMapKindInfo> range_map_kind_registry() { return kKinds; }

std::optional<RangeMap::Kind> parse_range_map_kind(std::string_view name) {
  for (const RangeMapKindInfo& k : kKinds)
    if (name == k.name) return k.id;
  return std::nullopt;
}

const char* range_map_kind_name(RangeMap::Kind k) {
  for (const RangeMapKindInfo& r : kKinds)
    if (r.id == k) return r.name;
  return kKinds[0].name;
}

double RangeMap::apply(double x) const {
  const double c = std::clamp(x, 0.0, 1.0);
  if (kind == Kind::identity || points.empty()) return c;
  return through(points, c);
}

void RangeMap::validate(const std::string& path) const {
  const std::string field = path + ".points";
  if (kind == Kind::identity) {
    if (!points.empty()) throw Error("", field, "an identity range map has no points");
    return;
  }
  if (points.size() < 2)
    throw Error("", field, "needs at least 2 points, from x = 0 to x = 1");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string at = field + "[" + std::to_string(i) + "]";
    const auto [x, y] = points[i];
    if (!std::isfinite(x) || !std::isfinite(y)) throw Error("", at, "x and y must be finite");
    if (x < 0 || x > 1 || y < 0 || y > 1) throw Error("", at, "x and y must lie in [0, 1]");
    if (i > 0 && !(x > points[i - 1].first))
      throw Error("", at, "x must increase strictly from point to point");
    if (i > 0 && y < points[i - 1].second)
      throw Error("", at, "y must not decrease (the map must be monotone)");
  }
  if (std::abs(points.front().first) > kEndTolerance)
    throw Error("", field + "[0]", "the first point must have x = 0");
  if (std::abs(points.back().first - 1) > kEndTolerance)
    throw Error("", field + "[" + std::to_string(points.size() - 1) + "]",
                "the last point must have x = 1");
}

RangeMap equalize(const hist::Histogram& h) {
  if (h.axes.empty()) throw Error("", "histogram", "has no axes to equalise over");
  const int n = h.axes[0].bins;
  // Value axis counts, the other axes summed (counts are x fastest).
  std::vector<double> counts(static_cast<std::size_t>(n), 0.0);
  for (std::size_t i = 0; i < h.counts.size(); ++i)
    counts[i % static_cast<std::size_t>(n)] += static_cast<double>(h.counts[i]);
  double total = 0;
  for (const double c : counts) total += c;
  if (!(total > 0))
    throw Error("", "histogram", "has no samples: there is no distribution to equalise");
  // f at bin edge i is the fraction of the samples in bins below it (linear inside a bin).
  RangeMap m;
  m.kind = RangeMap::Kind::equalize;
  m.points.reserve(static_cast<std::size_t>(n) + 1);
  double cumulative = 0;
  m.points.emplace_back(0.0, 0.0);
  for (int i = 0; i < n; ++i) {
    cumulative += counts[static_cast<std::size_t>(i)];
    const double x = i + 1 == n ? 1.0 : static_cast<double>(i + 1) / n;
    m.points.emplace_back(x, i + 1 == n ? 1.0 : std::min(1.0, cumulative / total));
  }
  return m;
}

RangeMap blend(const RangeMap& a, const RangeMap& b, double w) {
  if (a.kind == RangeMap::Kind::identity && b.kind == RangeMap::Kind::identity) return a;
  const Points pa = a.kind == RangeMap::Kind::identity ? identity_points() : a.points;
  const Points pb = b.kind == RangeMap::Kind::identity ? identity_points() : b.points;
  // Both maps are linear between their break points, so the convex combination is linear
  // between the union of them: the blend through the union is exact.
  std::vector<double> xs;
  xs.reserve(pa.size() + pb.size());
  for (const auto& p : pa) xs.push_back(p.first);
  for (const auto& p : pb) xs.push_back(p.first);
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  RangeMap m;
  m.kind = RangeMap::Kind::piecewise;
  m.points.reserve(xs.size());
  for (const double x : xs)
    m.points.emplace_back(x, (1 - w) * a.apply(x) + w * b.apply(x));
  return m;
}

}  // namespace volsig::tf
