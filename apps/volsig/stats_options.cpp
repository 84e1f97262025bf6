// SPDX-License-Identifier: MIT
#include "stats_options.hpp"

#include "volsig/error.hpp"

namespace volsig::cli {

void add_stats_options(CLI::App* cmd, StatsOptions& o) {
  std::string names;
  for (const auto& g : deriv::gradient_registry()) names += (names.empty() ? "" : "|") + std::string(g.name);
  cmd->add_option("--gradient", o.gradient, "Gradient estimator: " + names +
                                                " (default: prewitt on grids, knn-wls on meshes)");
  cmd->add_option("--d2", o.d2, "f'' estimator: laplacian (grids), twice or hessian")->capture_default_str();
  cmd->add_option("--k", o.k, "Mesh neighbourhood size (k nearest neighbours)")->capture_default_str();
  cmd->add_option("--neighbourhood", o.neighbourhood, "Mesh neighbourhood: knn, ring1 or ring2")
      ->capture_default_str();
  cmd->add_option("--smooth", o.smooth, "Levels of Gaussian smoothing first (METHODS.md §3)");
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
  if (o.neighbourhood == "knn") e.neighbourhood = deriv::NeighbourhoodKind::knn;
  else if (o.neighbourhood == "ring1") e.neighbourhood = deriv::NeighbourhoodKind::ring1;
  else if (o.neighbourhood == "ring2") e.neighbourhood = deriv::NeighbourhoodKind::ring2;
  else throw Error("", "--neighbourhood", "expected knn, ring1 or ring2, got '" + o.neighbourhood + "'");
  e.smooth_levels = o.smooth;
  e.outlier_sigmas = o.outlier;
  return e;
}

}  // namespace volsig::cli
