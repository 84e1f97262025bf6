// SPDX-License-Identifier: MIT
#pragma once
// Histograms of function statistics (METHODS.md §5): 1D, 2D and 3D, with automatic, exact,
// given or percentile ranges. Bins cover [min, max]; a value equal to max falls in the last
// bin; values outside the range are counted as out of range, not clamped, and those beyond
// the last axis also as an overflow row. NaN/Inf samples are excluded and counted.
// Accumulation is multi-threaded and exact.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "volsig/quantity.hpp"

namespace volsig::hist {

constexpr int kMaxBins = 1024;  // per axis

// How an axis range is chosen:
// - automatic: the data's finite [min, max], except that a |∇f| or f'' axis ends before a
//   vanishing tail (the robust rule of METHODS.md §5: at most kTailFraction of the samples
//   are cut, and only where the exact end lies over kTailStretch times as far out);
// - exact: the data's finite [min, max] for every quantity;
// - given [a, b], or percentiles ("p1:p99").
struct RangeSpec {
  enum class Kind { automatic, given, percentile, exact } kind = Kind::automatic;
  double a = 0, b = 0;  // given bounds, or percentiles in [0, 100]
};
inline constexpr double kTailFraction = 1e-3, kTailStretch = 2;
// Whether an automatic range of q may end before its data does (|∇f| and f'').
bool has_robust_range(Quantity q);
// Parses "a:b" (given), "p1:p99" (percentile), "exact" or "" / "auto". Throws
// volsig::Error naming `option` on bad text.
RangeSpec parse_range(const std::string& text, const std::string& option);

struct Axis {
  Quantity quantity = Quantity::value;  // labels pictures, CSV and NRRD (quantity_name)
  int bins = 256;
  double min = 0, max = 1;
  // Where the range was automatic or exact: the exact range (the finite data's extent; a
  // |∇f| axis of make_gradient_axis from 0), and whether the robust rule ended the axis
  // before it (the samples beyond are counted in the edge rows).
  double exact_min = 0, exact_max = 0;
  bool clipped = false;

  // Bin of v, or -1 when v is outside [min, max] (or not finite).
  int bin(double v) const;
  double centre(int b) const;
};

// Resolves a RangeSpec over data (finite values only, mask[i] != 0 excluded).
// A degenerate range (min == max) is widened by ±0.5 so every sample lands in a bin.
// `quantity` decides whether the automatic range is robust (has_robust_range).
Axis make_axis(Quantity quantity, int bins, const RangeSpec& range, std::span<const float> data,
               std::span<const std::uint8_t> excluded = {});
// A |∇f| axis as the histograms draw it: as make_axis, but an automatic or exact range
// starts at 0, where the boundary arcs have their feet.
Axis make_gradient_axis(int bins, const RangeSpec& range, std::span<const float> data,
                        std::span<const std::uint8_t> excluded = {});

// Counts over 1–3 axes, x fastest: counts[x + bins_x·(y + bins_y·z)].
struct Histogram {
  std::vector<Axis> axes;
  std::vector<std::uint64_t> counts;
  std::uint64_t samples = 0;       // samples that landed in a bin
  std::uint64_t out_of_range = 0;  // finite samples outside the axis ranges
  std::uint64_t nonfinite = 0;     // NaN/Inf samples (any coordinate)
  std::uint64_t excluded = 0;      // samples removed by a mask (e.g. the outlier filter)
  // Samples beyond the last axis's max (overflow) or below its min (underflow) whose other
  // coordinates are in range, binned over the other axes (x fastest; one entry for a 1D
  // histogram). They are part of out_of_range too. Empty when there are none.
  std::vector<std::uint64_t> overflow, underflow;

  std::uint64_t at(int x, int y = 0, int z = 0) const;
  std::uint64_t max_count() const;
  std::uint64_t total() const;  // Σ counts (== samples)
  std::uint64_t overflow_total() const;
  std::uint64_t underflow_total() const;
};

// One array per axis (all the same length); `excluded[i] != 0` drops sample i.
Histogram histogram(const std::vector<Axis>& axes, const std::vector<std::span<const float>>& data,
                    std::span<const std::uint8_t> excluded = {});

// Statistical outlier filter (METHODS.md §4): marks samples with |f' − μ| > n·s, where μ and
// s are the mean and standard deviation of f' over all finite samples.
struct OutlierMask {
  std::vector<std::uint8_t> excluded;
  std::uint64_t dropped = 0;
  double mean = 0, stddev = 0;
};
OutlierMask outlier_mask(std::span<const float> gradmag, double n_sigma);
// n of METHODS.md §4 where a caller asks for the filter without choosing n.
inline constexpr double kDefaultOutlierSigmas = 10;
// The outlier filters by name (the one above so far), for the registry
// (volsig/registry.hpp); there is no enum to parse into while there is one filter.
struct OutlierFilterInfo {
  std::string_view name;
  std::string_view summary;
};
std::span<const OutlierFilterInfo> outlier_filter_registry();

}  // namespace volsig::hist
