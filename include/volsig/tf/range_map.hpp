// SPDX-License-Identifier: MIT
#pragma once
// Range maps (METHODS.md §7): the warp of the normalised value before lookup, piecewise
// or from a histogram's CDF, and blends of two maps for key-frames.
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "volsig/histogram.hpp"

namespace volsig::tf {

// METHODS.md §7: before lookup, the scalar normalised over the value axis, x ∈ [0, 1],
// becomes y = f(x). piecewise: monotone piecewise-linear through points from x = 0 to
// x = 1 (x strictly increasing, y non-decreasing, all in [0, 1]); equalize: the same, with
// the points the CDF of a value histogram at its bin edges. identity: y = x.
struct RangeMap {
  enum class Kind { identity, piecewise, equalize } kind = Kind::identity;
  std::vector<std::pair<double, double>> points;
  double apply(double x) const;  // x clamped to [0, 1]
  // Throws volsig::Error with field "points[i]" (prefixed by `path`) naming the problem.
  void validate(const std::string& path = "range_map") const;
  friend bool operator==(const RangeMap&, const RangeMap&) = default;
};
std::optional<RangeMap::Kind> parse_range_map_kind(std::string_view name);
const char* range_map_kind_name(RangeMap::Kind k);  // "identity", "piecewise", "equalize"
struct RangeMapKindInfo {
  RangeMap::Kind id;
  const char* name;
  const char* summary;
};
std::span<const RangeMapKindInfo> range_map_kind_registry();
// Equalisation from a 1D histogram (or the value axis of a 2D/3D one, summed): f(x) is the
// fraction of the samples at or below x, linear inside each bin.
RangeMap equalize(const hist::Histogram& h);
// (1 − w)·f_a + w·f_b, as a piecewise map through the union of both break points (a
// convex combination of monotone maps is monotone).
RangeMap blend(const RangeMap& a, const RangeMap& b, double w);

}  // namespace volsig::tf
