// SPDX-License-Identifier: MIT
#pragma once
// The robust end of an automatic |∇f| or f'' axis (METHODS.md §5), found from a sketch of
// the samples: one count per float key, the top 16 bits of the float in value order (the
// sign, the exponent and 7 mantissa bits), so a quantile is known to within one key, a
// relative width of 2^-7, in one pass and without a sort. The fused grid histogram and the
// array path both resolve their axes through it, so they agree bin for bin.
#include <bit>
#include <cstdint>
#include <vector>

#include "volsig/histogram.hpp"

namespace volsig::hist::detail {

class TailSketch {
 public:
  static constexpr std::size_t kKeys = std::size_t{1} << 16;

  TailSketch() : counts_(kKeys, 0) {}

  // The key of a finite v: monotone in v (−0 and +0 share no key, but sit side by side).
  static std::uint32_t key(float v) {
    const auto b = std::bit_cast<std::uint32_t>(v);
    return ((b & 0x80000000u) != 0 ? ~b : b | 0x80000000u) >> 16;
  }
  void add(float v, std::uint64_t times = 1) {
    counts_[key(v)] += times;
    n_ += times;
  }
  void merge(const TailSketch& o);
  // The counts per key, and a sketch made of such counts (summed over processes by the
  // distributed histograms: integer sums, so the merged sketch is exact).
  const std::vector<std::uint64_t>& counts() const { return counts_; }
  static TailSketch from_counts(std::vector<std::uint64_t> counts);

  struct Ends {
    double lo, hi;
    bool clipped;
  };
  // The axis ends for data spanning [lo, hi]: each end moves in to the edge of the key that
  // leaves at most kTailFraction / 2 of the samples beyond it, but only when the data runs
  // on over kTailStretch times as far from 0 as that edge does (a vanishing tail).
  Ends robust_ends(double lo, double hi) const;

 private:
  std::vector<std::uint64_t> counts_;
  std::uint64_t n_ = 0;
};

// An axis over data spanning [lo, hi] (lo > hi: nothing finite), for an automatic or
// exact range kind. The robust rule applies where kind is automatic, the quantity has a
// robust range and a sketch is given. from_zero: the axis starts at 0 (|∇f|, whose arcs
// have their feet there). A degenerate range is widened by ±0.5.
Axis extent_axis(Quantity quantity, int bins, RangeSpec::Kind kind, double lo, double hi,
                 const TailSketch* sketch, bool from_zero);

}  // namespace volsig::hist::detail
