// SPDX-License-Identifier: MIT
#pragma once
// The function-statistics pipeline behind `volsig hist` (and later the server): smoothing
// → derivatives → outlier filter → histogram, with the estimator chosen per data kind
// (grids: prewitt; meshes: knn-wls) and timings per stage. One options struct, shared by
// the CLI and the JSON API; validation happens once, in validate().
#include <optional>
#include <string>

#include "volsig/dataset.hpp"
#include "volsig/derivatives.hpp"
#include "volsig/histogram.hpp"
#include "volsig/time_stats.hpp"

namespace volsig::stats {

// What a histogram axis measures. value: f; gradmag: |∇f|; d2: f''; cov: coefficient of
// variation over time (x then shows the per-sample mean over time, METHODS.md §6);
// time: one row per time step (the time histogram).
enum class Measure { value, gradmag, d2, cov, time, none };
std::optional<Measure> parse_measure(const std::string& name);
const char* measure_name(Measure m);

// The limits validate() enforces: mesh neighbourhood size k and smoothing levels.
inline constexpr std::size_t kMinNeighbours = 3, kMaxNeighbours = 1024;
inline constexpr int kMaxSmoothLevels = 100;

struct HistogramRequest {
  Measure x = Measure::value;
  Measure y = Measure::gradmag;  // none: a 1D histogram of x
  Measure z = Measure::none;     // d2 with y = gradmag: the 3D histogram volume
  int bins_x = 512, bins_y = 512, bins_z = 128;
  hist::RangeSpec range_x, range_y, range_z;
  std::optional<deriv::Gradient> gradient;  // default: prewitt on grids, knn-wls on meshes
  deriv::SecondDerivative second = deriv::SecondDerivative::hessian;
  std::size_t k = 32;                        // mesh neighbourhood size
  deriv::NeighbourhoodKind neighbourhood = deriv::NeighbourhoodKind::knn;
  int smooth_levels = 0;
  std::optional<double> outlier_sigmas;      // METHODS.md §4; off unless given
  std::optional<std::size_t> time_step;      // which step (default 0)
  bool all_steps = false;                    // pool the samples of every step
  bool allow_fused = true;                   // grids: one-pass stencil + histogram

  // Throws volsig::Error naming the option (e.g. "--y: cov needs a time series").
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
  std::uint64_t undefined_cov = 0;
  std::string gradient;          // estimator used (registry name), empty if none
  bool fused = false;            // the one-pass grid path was used
  // Time histograms: statistically static or dynamic, and the measure (METHODS.md §6).
  std::optional<hist::Dynamics> dynamics;
  StageTimings timings;
};

HistogramResult compute_histogram(const Dataset& data, const HistogramRequest& request);

// Per-sample derivative arrays of one step (for `volsig derive`), smoothing applied first.
struct DeriveRequest {
  std::optional<deriv::Gradient> gradient;
  deriv::SecondDerivative second = deriv::SecondDerivative::hessian;
  std::size_t k = 32;
  deriv::NeighbourhoodKind neighbourhood = deriv::NeighbourhoodKind::knn;
  int smooth_levels = 0;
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
