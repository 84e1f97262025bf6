// SPDX-License-Identifier: MIT
#include "stats_options.hpp"

#include "volsig/request_options.hpp"

namespace volsig::cli {

void add_stats_options(CLI::App* cmd, StatsOptions& o) {
  cmd->add_option("--gradient", o.gradient, registry::summary("gradient") + " (volsig methods)");
  cmd->add_option("--d2", o.d2, registry::summary("second") + " (volsig methods)")->capture_default_str();
  cmd->add_option("--k", o.k, registry::summary("k"))->capture_default_str();
  cmd->add_option("--neighbourhood", o.neighbourhood, registry::summary("neighbourhood"))->capture_default_str();
  cmd->add_option("--smooth", o.smooth, registry::summary("smooth"));
}

stats::EstimatorOptions to_estimator(const StatsOptions& o) {
  stats::EstimatorOptions e;
  if (!o.gradient.empty()) e.gradient = registry::gradient_named(o.gradient, "--gradient");
  e.second = registry::second_derivative_named(o.d2, "--d2");
  e.k = o.k;
  e.neighbourhood = registry::neighbourhood_named(o.neighbourhood, "--neighbourhood");
  e.smooth_levels = o.smooth;
  e.outlier_sigmas = o.outlier;
  return e;
}

}  // namespace volsig::cli
