// SPDX-License-Identifier: MIT
// Axis ranges (METHODS.md §5): parsing "a:b" / "pLO:pHI" / "exact" / "auto", resolving
// them over the data, and the bin rule of an axis.
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <string_view>
#include <tuple>

#include "binning.hpp"
#include "order_statistics.hpp"
#include "tail_sketch.hpp"
#include "volsig/error.hpp"
#include "volsig/histogram.hpp"

namespace volsig::hist {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

// A whole-token finite number, or nothing.
std::optional<double> parse_number(std::string_view s) {
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v))
    return std::nullopt;
  return v;
}

[[noreturn]] void bad_range(const std::string& option, const std::string& text,
                            const std::string& why = {}) {
  std::string msg = "expected a:b, pLO:pHI, exact or auto, got '" + text + "'";
  if (!why.empty()) msg += " (" + why + ")";
  throw Error("", option, msg);
}

// Finite, non-excluded samples.
bool counts(std::span<const float> data, std::span<const std::uint8_t> excluded, std::size_t i) {
  return std::isfinite(data[i]) && (excluded.empty() || excluded[i] == 0);
}

// [min, max] of the counted samples; {+inf, -inf} when there are none. Fixed blocks, so
// the work split does not depend on the thread count (min/max are exact in any order).
std::pair<double, double> finite_min_max(std::span<const float> data,
                                         std::span<const std::uint8_t> excluded) {
  constexpr std::size_t kBlock = 1 << 16;
  const std::size_t blocks = (data.size() + kBlock - 1) / kBlock;
  std::vector<std::pair<double, double>> parts(blocks, {INFINITY, -INFINITY});
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    double lo = INFINITY, hi = -INFINITY;
    const std::size_t end = std::min(data.size(), (b + 1) * kBlock);
    for (std::size_t i = b * kBlock; i < end; ++i)
      if (counts(data, excluded, i)) {
        lo = std::min(lo, double(data[i]));
        hi = std::max(hi, double(data[i]));
      }
    parts[b] = {lo, hi};
  });
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& [a, b] : parts) {
    lo = std::min(lo, a);
    hi = std::max(hi, b);
  }
  return {lo, hi};
}

// The sketch of the counted samples (robust automatic ranges).
detail::TailSketch sketch_of(std::span<const float> data, std::span<const std::uint8_t> excluded) {
  constexpr std::size_t kBlock = 1 << 16;
  tbb::enumerable_thread_specific<detail::TailSketch> parts;
  tbb::parallel_for(std::size_t{0}, (data.size() + kBlock - 1) / kBlock, [&](std::size_t b) {
    detail::TailSketch& s = parts.local();
    const std::size_t end = std::min(data.size(), (b + 1) * kBlock);
    for (std::size_t i = b * kBlock; i < end; ++i)
      if (counts(data, excluded, i)) s.add(data[i]);
  });
  detail::TailSketch all;
  for (const auto& p : parts) all.merge(p);  // integer counts: exact in any order
  return all;
}

// from_zero: an automatic or exact range starts at 0 (given and percentile ranges are as
// asked).
Axis resolve_axis(Quantity quantity, int bins, const RangeSpec& range, std::span<const float> data,
                  std::span<const std::uint8_t> excluded, bool from_zero);

// Order statistics x_(k) and x_(k+1) of v (x_(k+1) = x_(k) at the end). Only v[first..] is
// rearranged: everything before `first` must already be ≤ what follows (nth_element's
// partition), which lets a second, higher percentile reuse the first one's work.
std::pair<double, double> order_pair(std::vector<float>& v, std::size_t first, std::size_t k) {
  std::nth_element(v.begin() + static_cast<std::ptrdiff_t>(first),
                   v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  const double xk = v[k];
  const double xk1 = k + 1 < v.size()
                         ? *std::min_element(v.begin() + static_cast<std::ptrdiff_t>(k + 1), v.end())
                         : xk;
  return {xk, xk1};
}

std::pair<double, double> percentiles(std::vector<float>& v, double p_lo, double p_hi) {
  const auto lo = detail::percentile_position(p_lo, v.size());
  const auto hi = detail::percentile_position(p_hi, v.size());
  const auto [a0, a1] = order_pair(v, 0, lo.k);
  const auto [b0, b1] = hi.k == lo.k ? std::pair{a0, a1} : order_pair(v, lo.k + 1, hi.k);
  return {detail::lerp_numpy(a0, a1, lo.weight), detail::lerp_numpy(b0, b1, hi.weight)};
}

}  // namespace

bool has_robust_range(Quantity q) { return q == Quantity::gradmag || q == Quantity::d2; }

RangeSpec parse_range(const std::string& text, const std::string& option) {
  const std::string_view s = trim(text);
  if (s.empty() || s == "auto") return {};
  if (s == "exact") return {.kind = RangeSpec::Kind::exact};
  const auto colon = s.find(':');
  if (colon == std::string_view::npos || s.find(':', colon + 1) != std::string_view::npos)
    bad_range(option, text);
  std::string_view lo = trim(s.substr(0, colon)), hi = trim(s.substr(colon + 1));
  const bool pct = !lo.empty() && (lo.front() == 'p' || lo.front() == 'P');
  if (pct) {
    if (hi.empty() || (hi.front() != 'p' && hi.front() != 'P')) bad_range(option, text);
    lo.remove_prefix(1);
    hi.remove_prefix(1);
  }
  const auto a = parse_number(lo), b = parse_number(hi);
  if (!a || !b) bad_range(option, text);
  if (pct && (*a < 0 || *a > 100 || *b < 0 || *b > 100))
    bad_range(option, text, "percentiles must lie in [0, 100]");
  if (!(*a < *b)) bad_range(option, text, "the lower bound must be less than the upper");
  return {.kind = pct ? RangeSpec::Kind::percentile : RangeSpec::Kind::given, .a = *a, .b = *b};
}

Axis make_axis(Quantity quantity, int bins, const RangeSpec& range, std::span<const float> data,
               std::span<const std::uint8_t> excluded) {
  return resolve_axis(quantity, bins, range, data, excluded, false);
}

Axis make_gradient_axis(int bins, const RangeSpec& range, std::span<const float> data,
                        std::span<const std::uint8_t> excluded) {
  return resolve_axis(Quantity::gradmag, bins, range, data, excluded, true);
}

namespace {

Axis resolve_axis(Quantity quantity, int bins, const RangeSpec& range, std::span<const float> data,
                  std::span<const std::uint8_t> excluded, bool from_zero) {
  const char* name = quantity_name(quantity);
  if (bins < 1 || bins > kMaxBins)
    throw Error("", name, "bins must be in 1.." + std::to_string(kMaxBins) + ", got " +
                              std::to_string(bins));
  if (!excluded.empty() && excluded.size() != data.size())
    throw Error("", name, "exclusion mask length differs from the data's");
  double lo = 0, hi = 0;
  switch (range.kind) {
    case RangeSpec::Kind::automatic:
    case RangeSpec::Kind::exact: {
      std::tie(lo, hi) = finite_min_max(data, excluded);
      const bool robust = range.kind == RangeSpec::Kind::automatic && has_robust_range(quantity);
      std::optional<detail::TailSketch> sketch;
      if (robust) sketch = sketch_of(data, excluded);
      return detail::extent_axis(quantity, bins, range.kind, lo, hi, sketch ? &*sketch : nullptr,
                                 from_zero);
    }
    case RangeSpec::Kind::given:
      if (!(std::isfinite(range.a) && std::isfinite(range.b) && range.a < range.b))
        throw Error("", name, "a given range needs finite a < b");
      lo = range.a;
      hi = range.b;
      break;
    case RangeSpec::Kind::percentile: {
      if (!(range.a >= 0 && range.b <= 100 && range.a < range.b))
        throw Error("", name, "percentiles need 0 <= lo < hi <= 100");
      std::vector<float> v;
      v.reserve(data.size());
      for (std::size_t i = 0; i < data.size(); ++i)
        if (counts(data, excluded, i)) v.push_back(data[i]);
      if (!v.empty()) std::tie(lo, hi) = percentiles(v, range.a, range.b);
      break;
    }
  }
  return detail::bounded_axis(quantity, bins, lo, hi);
}

}  // namespace

int Axis::bin(double v) const { return detail::Binning(*this)(v); }

double Axis::centre(int b) const {
  const detail::Binning r(*this);
  return 0.5 * (r.edge(b) + r.edge(b + 1));
}

}  // namespace volsig::hist
