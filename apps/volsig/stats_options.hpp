// SPDX-License-Identifier: MIT
#pragma once
// The estimator options shared by hist, derive, render and the tf commands: names come
// from the one registry in the library (deriv::gradient_registry), the help texts from its
// request options (volsig/request_options.hpp).
#include <CLI/CLI.hpp>

#include <optional>
#include <string>

#include "volsig/statistics.hpp"

namespace volsig::cli {

// The library's defaults (stats::EstimatorOptions), as text where the flag takes a name.
struct StatsOptions {
  std::string gradient;  // empty: per data kind
  std::string d2{deriv::second_derivative_name(stats::EstimatorOptions{}.second)};
  std::size_t k = stats::EstimatorOptions{}.k;
  std::string neighbourhood{deriv::neighbourhood_name(stats::EstimatorOptions{}.neighbourhood)};
  int smooth = stats::EstimatorOptions{}.smooth_levels;
  std::optional<double> outlier;  // `hist --outlier` (registered by that command)
};
// --gradient, --d2, --k, --neighbourhood, --smooth.
void add_stats_options(CLI::App* cmd, StatsOptions& o);
// The names parsed (throws volsig::Error for an unknown one); the rest is checked by
// stats::EstimatorOptions::validate once the data is known.
stats::EstimatorOptions to_estimator(const StatsOptions& o);

}  // namespace volsig::cli
