// SPDX-License-Identifier: MIT
#pragma once
// The percentile rule of the histogram axes (METHODS.md §5), shared by the in-memory
// ranges (range.cpp) and the distributed ones (src/dist), which find the same order
// statistics without holding every sample in one process.
#include <cstdint>

#include "volsig/histogram.hpp"

namespace volsig::hist::detail {

// numpy.percentile's default ("linear", type 7 of Hyndman & Fan): with the n values
// sorted, h = (p/100)·(n − 1); the result interpolates between x_(k) and x_(k+1), k = ⌊h⌋,
// with weight h − ⌊h⌋ (x_(k+1) = x_(k) at the end).
struct PercentilePosition {
  std::uint64_t k = 0;
  double weight = 0;
};
PercentilePosition percentile_position(double p, std::uint64_t n);
// numpy's two-sided lerp, so that the weight-1 end is exact.
double lerp_numpy(double a, double b, double t);

// The axis of a given or percentile range [lo, hi]; one band of equal values (lo == hi)
// is widened by ±0.5 so that its samples still land in a bin.
Axis bounded_axis(Quantity quantity, int bins, double lo, double hi);

}  // namespace volsig::hist::detail
