// SPDX-License-Identifier: MIT
#pragma once
// Time-varying statistics (METHODS.md §6): per-sample mean, variance and coefficient of
// variation over the steps of a series, and the time histogram.
#include <cstdint>
#include <span>
#include <vector>

#include "volsig/histogram.hpp"
#include "volsig/scalars.hpp"

namespace volsig::hist {

// E = Σ s_t / n, Var = Σ s_t² / n − E², Cv = sqrt(Var) / E. Where E = 0 the CoV is
// undefined: cov is NaN there and the sample is counted in `undefined`. A sample with a
// NaN/Inf value at some step has NaN statistics and is counted in `nonfinite` instead.
// Var is clamped at 0 (the formula can round slightly below it for constant series).
// Throws volsig::Error when there are no steps or the steps differ in length.
struct TimeStatistics {
  std::vector<float> mean, variance, cov;
  std::uint64_t undefined = 0;
  std::uint64_t nonfinite = 0;
};
TimeStatistics time_statistics(const std::vector<ScalarField>& steps);

// One 1D value histogram per step, stacked as rows (axes: value, time). All rows share
// one value axis resolved over every step. The time axis has one bin per step, over
// [-0.5, steps - 0.5], so that bin t is step t and centre(t) == t.
Histogram time_histogram(const std::vector<ScalarField>& steps, int bins, const RangeSpec& range);

// "Statistically static" when the time histogram's rows barely change: the measure is the
// largest total-variation distance between consecutive normalised rows (0 = identical,
// 1 = disjoint); static when it is below `threshold`.
struct Dynamics {
  double max_row_distance = 0;
  bool is_static = true;
  double threshold = 0.05;
};
Dynamics classify_dynamics(const Histogram& time_hist, double threshold = 0.05);

}  // namespace volsig::hist
