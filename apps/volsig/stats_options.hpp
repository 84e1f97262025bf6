// SPDX-License-Identifier: MIT
#pragma once
// The derivative options shared by hist, derive and smooth: names come from the one
// registry in the library (deriv::gradient_registry).
#include <CLI/CLI.hpp>

#include <optional>
#include <string>

#include "volsig/derivatives.hpp"

namespace volsig::cli {

struct StatsOptions {
  std::string gradient;  // empty: per data kind
  std::string d2 = "hessian";
  std::size_t k = 32;
  std::string neighbourhood = "knn";
  int smooth = 0;
};
void add_stats_options(CLI::App* cmd, StatsOptions& o);
void apply_stats_options(const StatsOptions& o, std::optional<deriv::Gradient>& gradient,
                         deriv::SecondDerivative& second, std::size_t& k,
                         deriv::NeighbourhoodKind& neighbourhood, int& smooth_levels);

}  // namespace volsig::cli
