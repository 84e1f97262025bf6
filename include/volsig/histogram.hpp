// SPDX-License-Identifier: MIT
#pragma once
// Histograms of function statistics (METHODS.md §5): 1D, 2D and 3D, with automatic, given
// or percentile ranges. Bins cover [min, max]; a value equal to max falls in the last bin;
// values outside a given range are counted as out of range, not clamped. NaN/Inf samples
// are excluded and counted. Accumulation is multi-threaded and exact.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "volsig/quantity.hpp"

namespace volsig::hist {

constexpr int kMaxBins = 1024;  // per axis

// How an axis range is chosen: the data's [min, max], a given [a, b], or percentiles
// ("p1:p99": robust to outliers and skewed data).
struct RangeSpec {
  enum class Kind { automatic, given, percentile } kind = Kind::automatic;
  double a = 0, b = 0;  // given bounds, or percentiles in [0, 100]
};
// Parses "a:b" (given), "p1:p99" (percentile) or "" / "auto". Throws volsig::Error naming
// `option` on bad text.
RangeSpec parse_range(const std::string& text, const std::string& option);

struct Axis {
  Quantity quantity = Quantity::value;  // labels pictures, CSV and NRRD (quantity_name)
  int bins = 256;
  double min = 0, max = 1;

  // Bin of v, or -1 when v is outside [min, max] (or not finite).
  int bin(double v) const;
  double centre(int b) const;
};

// Resolves a RangeSpec over data (finite values only, mask[i] != 0 excluded).
// A degenerate range (min == max) is widened by ±0.5 so every sample lands in a bin.
Axis make_axis(Quantity quantity, int bins, const RangeSpec& range, std::span<const float> data,
               std::span<const std::uint8_t> excluded = {});

// Counts over 1–3 axes, x fastest: counts[x + bins_x·(y + bins_y·z)].
struct Histogram {
  std::vector<Axis> axes;
  std::vector<std::uint64_t> counts;
  std::uint64_t samples = 0;       // samples that landed in a bin
  std::uint64_t out_of_range = 0;  // finite samples outside the axis ranges
  std::uint64_t nonfinite = 0;     // NaN/Inf samples (any coordinate)
  std::uint64_t excluded = 0;      // samples removed by a mask (e.g. the outlier filter)

  std::uint64_t at(int x, int y = 0, int z = 0) const;
  std::uint64_t max_count() const;
  std::uint64_t total() const;  // Σ counts (== samples)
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
