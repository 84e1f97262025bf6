// SPDX-License-Identifier: MIT
#include "stats_options.hpp"

#include "volsig/error.hpp"
#include "volsig/registry.hpp"

namespace volsig::cli {

void add_stats_options(CLI::App* cmd, StatsOptions& o) {
  cmd->add_option("--gradient", o.gradient,
                  "Gradient estimator: " + registry::names("gradient", "|") + " (default: " +
                      std::string(deriv::gradient_name(deriv::GridDerivativeOptions{}.gradient)) +
                      " on grids, " +
                      std::string(deriv::gradient_name(deriv::MeshDerivativeOptions{}.gradient)) +
                      " on meshes; volsig methods)");
  cmd->add_option("--d2", o.d2, "f'' estimator: " + registry::choice_list("second-derivative") +
                                    " (volsig methods)")
      ->capture_default_str();
  cmd->add_option("--k", o.k, "Mesh neighbourhood size (k nearest neighbours)")->capture_default_str();
  cmd->add_option("--neighbourhood", o.neighbourhood,
                  "Mesh neighbourhood: " + registry::choice_list("neighbourhood"))
      ->capture_default_str();
  cmd->add_option("--smooth", o.smooth, "Levels of Gaussian smoothing first (docs/METHODS.md §3)");
}

stats::EstimatorOptions to_estimator(const StatsOptions& o) {
  stats::EstimatorOptions e;
  if (!o.gradient.empty()) {
    e.gradient = deriv::parse_gradient(o.gradient);
    if (!e.gradient) throw Error("", "--gradient", "unknown estimator '" + o.gradient + "'");
  }
  const auto d2 = deriv::parse_second_derivative(o.d2);
  if (!d2) throw Error("", "--d2", "expected laplacian, twice or hessian, got '" + o.d2 + "'");
  e.second = *d2;
  e.k = o.k;
  const auto nb = deriv::parse_neighbourhood(o.neighbourhood);
  if (!nb)
    throw Error("", "--neighbourhood",
                "expected " + registry::choice_list("neighbourhood") + ", got '" + o.neighbourhood + "'");
  e.neighbourhood = *nb;
  e.smooth_levels = o.smooth;
  e.outlier_sigmas = o.outlier;
  return e;
}

}  // namespace volsig::cli
