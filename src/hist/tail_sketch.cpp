// SPDX-License-Identifier: MIT
// The robust axis rule of METHODS.md §5 (tail_sketch.hpp).
#include "tail_sketch.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "volsig/error.hpp"

namespace volsig::hist::detail {

namespace {

// The float whose ordered bits are u (the inverse of TailSketch::key before the shift).
double value_of(std::uint32_t u) {
  return std::bit_cast<float>((u & 0x80000000u) != 0 ? u & 0x7fffffffu : ~u);
}

}  // namespace

void TailSketch::merge(const TailSketch& o) {
  for (std::size_t k = 0; k < kKeys; ++k) counts_[k] += o.counts_[k];
  n_ += o.n_;
}

TailSketch TailSketch::from_counts(std::vector<std::uint64_t> counts) {
  TailSketch s;
  if (counts.size() != kKeys)
    throw Error("", "sketch", "expected " + std::to_string(kKeys) + " counts, got " + std::to_string(counts.size()));
  s.counts_ = std::move(counts);
  for (const auto c : s.counts_) s.n_ += c;
  return s;
}

TailSketch::Ends TailSketch::robust_ends(double lo, double hi) const {
  Ends e{lo, hi, false};
  const auto budget = static_cast<std::uint64_t>(std::floor(kTailFraction / 2 * double(n_)));
  if (budget == 0 || !(lo <= hi)) return e;
  // Top: the lowest key with at most `budget` samples above it; its upper edge.
  std::uint64_t above = 0;
  std::size_t k = kKeys - 1;
  while (k > 0 && above + counts_[k] <= budget) above += counts_[k--];
  const double top = value_of((static_cast<std::uint32_t>(k) << 16) | 0xffffu);
  if (top > 0 && hi > kTailStretch * top) e.hi = top, e.clipped = true;
  // Bottom, mirrored: the highest key with at most `budget` samples below it; its lower edge.
  std::uint64_t below = 0;
  k = 0;
  while (k + 1 < kKeys && below + counts_[k] <= budget) below += counts_[k++];
  const double bottom = value_of(static_cast<std::uint32_t>(k) << 16);
  if (bottom < 0 && lo < kTailStretch * bottom) e.lo = bottom, e.clipped = true;
  return e;
}

Axis extent_axis(Quantity quantity, int bins, RangeSpec::Kind kind, double lo, double hi,
                 const TailSketch* sketch, bool from_zero) {
  Axis axis{.quantity = quantity, .bins = bins};
  if (lo > hi) lo = hi = 0;  // nothing finite: a unit range around 0 (widened below)
  axis.exact_min = from_zero ? 0 : lo;
  axis.exact_max = from_zero ? std::max(hi, 0.0) : hi;
  if (kind == RangeSpec::Kind::automatic && sketch != nullptr && has_robust_range(quantity)) {
    const TailSketch::Ends e = sketch->robust_ends(lo, hi);
    lo = e.lo;
    hi = e.hi;
    axis.clipped = e.clipped;
  }
  if (from_zero) {
    lo = 0;
    hi = std::max(hi, 0.0);
  }
  // A constant field still needs a bin to land in.
  if (lo == hi) {
    lo -= 0.5;
    hi += 0.5;
  }
  axis.min = lo;
  axis.max = hi;
  return axis;
}

}  // namespace volsig::hist::detail
