// SPDX-License-Identifier: MIT
#pragma once
// The function-statistics pipeline behind `volsig hist` (and later the server): smoothing
// → derivatives → outlier filter → histogram, with the estimator chosen per data kind
// (grids: prewitt; meshes: knn-wls) and timings per stage. One estimator options struct,
// shared by the CLI and the live session; validation happens once, in validate(), and its
// errors name fields ("estimator/k"), which the CLI maps to its flags.
#include <optional>
#include <span>
#include <string>

#include "volsig/dataset.hpp"
#include "volsig/derivatives.hpp"
#include "volsig/histogram.hpp"
#include "volsig/quantity.hpp"
#include "volsig/time_stats.hpp"

namespace volsig::stats {

// How the per-sample statistics are estimated (METHODS.md §2–§4): shared by histograms,
// derivative arrays, render channels and the CLI, so each path reads the same options.
struct EstimatorOptions {
  std::optional<deriv::Gradient> gradient;  // empty: prewitt on grids, knn-wls on meshes
  deriv::SecondDerivative second = deriv::SecondDerivative::hessian;
  std::size_t k = 32;                       // mesh neighbourhood size (and mesh smoothing)
  deriv::NeighbourhoodKind neighbourhood = deriv::NeighbourhoodKind::knn;
  int smooth_levels = 0;                    // METHODS.md §3
  std::optional<double> outlier_sigmas;     // METHODS.md §4; off unless given

  deriv::Gradient gradient_for(const Dataset& data) const;  // the estimator actually used
  // Throws volsig::Error with the field path, e.g. "estimator/gradient".
  void validate(const Dataset& data) const;
  friend bool operator==(const EstimatorOptions&, const EstimatorOptions&) = default;
};

// The limits validate() enforces: mesh neighbourhood size k and smoothing levels.
inline constexpr std::size_t kMinNeighbours = 3, kMaxNeighbours = 1024;
inline constexpr int kMaxSmoothLevels = 100;

// x, y, z: what the axes measure (Quantity::time only as y: the time histogram; cov: x of a
// 1D histogram, or y over x = value, the per-sample mean over time, METHODS.md §6).
struct HistogramRequest {
  Quantity x = Quantity::value;
  std::optional<Quantity> y = Quantity::gradmag;  // empty: 1D
  std::optional<Quantity> z;                      // d2 with y = gradmag: histogram volume
  int bins_x = 512, bins_y = 512, bins_z = 128;
  hist::RangeSpec range_x, range_y, range_z;
  EstimatorOptions estimator;
  std::optional<std::size_t> time_step;  // which step (default 0)
  bool all_steps = false;                // pool the samples of every step

  // Throws volsig::Error with the field path ("histogram/y", "estimator/k", …).
  void validate(const Dataset& data) const;
};

struct StageTimings {
  double smooth = 0, derivatives = 0, histogram = 0;
  double compute() const { return smooth + derivatives + histogram; }
};

struct HistogramResult {
  hist::Histogram histogram;
  std::uint64_t outliers = 0;    // samples dropped by the outlier filter
  std::uint64_t degenerate = 0;  // mesh neighbourhoods solved by pseudo-inverse
  std::uint64_t widened = 0;     // mesh samples fitted on their 1- or 2-ring instead of k-NN
  std::uint64_t undefined_cov = 0;
  std::string gradient;          // estimator used (registry name), empty if none
  bool fused = false;            // the one-pass grid path was used (an optimisation for grid
                                 // value × |∇f| without outlier filter or percentiles)
  // Time histograms: statistically static or dynamic, and the measure (METHODS.md §6).
  std::optional<hist::Dynamics> dynamics;
  StageTimings timings;
};

HistogramResult compute_histogram(const Dataset& data, const HistogramRequest& request);

// The histogram of given per-sample arrays (value, and gradmag/d2 where the request's axes
// need them; cov/time requests are not accepted here), with the request's bins, ranges
// and outlier filter, with exactly the same axis rules as compute_histogram.
HistogramResult histogram_of_arrays(const HistogramRequest& request, std::span<const float> value,
                                    std::span<const float> gradmag, std::span<const float> d2);

// Per-sample derivative arrays of one step (for `volsig derive`), smoothing applied first
// (the outlier filter does not apply: arrays keep every sample).
struct DeriveRequest {
  EstimatorOptions estimator;
  std::size_t time_step = 0;
};
struct DeriveResult {
  std::vector<float> values;  // f after smoothing
  deriv::Derivatives derivatives;
  std::string gradient;
  StageTimings timings;
};
DeriveResult derive(const Dataset& data, const DeriveRequest& request);

// Smoothing of one step with the METHODS.md §3 defaults for the data kind.
std::vector<float> smooth(const Dataset& data, std::size_t step, int levels, std::size_t k = 32);

}  // namespace volsig::stats
