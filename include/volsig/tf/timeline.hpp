// SPDX-License-Identifier: MIT
#pragma once
// Key-frames (METHODS.md §7): transition curves between keys and the timeline of keys,
// each a TF or ensemble id with an optional range map of its own.
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "volsig/tf/range_map.hpp"

namespace volsig::tf {

// The curve w = curve(s) between two keys (METHODS.md §7): linear; ease-in-out (the cubic
// Hermite with zero end slopes, 3s² − 2s³); hold (0 until s = 1); monotone: a monotone
// piecewise cubic (Fritsch–Carlson, as scipy's PchipInterpolator) through control points
// from (0, 0) to (1, 1), x strictly increasing, y non-decreasing.
struct TransitionCurve {
  enum class Kind { linear, ease_in_out, hold, monotone } kind = Kind::linear;
  std::vector<std::pair<double, double>> points;  // monotone only
  double operator()(double s) const;              // s clamped to [0, 1]
  void validate(const std::string& path = "curve") const;
  friend bool operator==(const TransitionCurve&, const TransitionCurve&) = default;
};
std::optional<TransitionCurve::Kind> parse_curve_kind(std::string_view name);
const char* curve_kind_name(TransitionCurve::Kind k);  // "linear", "ease-in-out", "hold", "monotone"
struct CurveKindInfo {
  TransitionCurve::Kind id;
  const char* name;
  const char* summary;
};
std::span<const CurveKindInfo> curve_kind_registry();

struct Key {
  double time = 0;
  std::string ref;                     // a TF or ensemble id
  std::optional<RangeMap> range_map;   // key-framed range map (else the document's)
  friend bool operator==(const Key&, const Key&) = default;
};
// Keys sorted by strictly increasing time; curves[i] runs from keys[i] to keys[i+1].
// Before the first key the first key's table holds, after the last the last one's.
struct Timeline {
  std::string space;
  std::vector<Key> keys;
  std::vector<TransitionCurve> curves;  // keys.size() − 1
  friend bool operator==(const Timeline&, const Timeline&) = default;
};

}  // namespace volsig::tf
