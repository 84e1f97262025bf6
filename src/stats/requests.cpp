// SPDX-License-Identifier: MIT
// Validation of the estimator options and of histogram requests. Errors name the field
// ("estimator/k", "histogram/y"), never a CLI flag: the CLI maps fields to its flags
// (apps/volsig/field_flags.cpp), a session reports them as they are.
#include <string>

#include "request_rules.hpp"
#include "volsig/error.hpp"
#include "volsig/statistics.hpp"

namespace volsig::stats {

deriv::Gradient EstimatorOptions::gradient_for(const Dataset& data) const {
  if (gradient) return *gradient;
  return data.structured() ? deriv::GridDerivativeOptions{}.gradient : deriv::MeshDerivativeOptions{}.gradient;
}

void EstimatorOptions::validate(const Dataset& data) const {
  if (gradient) {
    const deriv::GradientInfo* info = nullptr;
    for (const auto& g : deriv::gradient_registry())
      if (g.id == *gradient) info = &g;
    if (info == nullptr) throw Error("", "estimator/gradient", "not an estimator of the registry");
    if (info->for_grids != data.structured())
      throw Error("", "estimator/gradient",
                  std::string(info->name) + " is for " + (info->for_grids ? "grids" : "meshes") +
                      ", this is " + kind_name(data.kind()) + " data");
  }
  bool second_known = second == deriv::SecondDerivative::none;
  for (const auto& s : deriv::second_derivative_registry()) {
    if (s.id != second) continue;
    second_known = true;
    if (!(data.structured() ? s.for_grids : s.for_meshes))
      throw Error("", "estimator/second",
                  std::string(s.name) + " needs a grid; use twice or hessian on meshes");
  }
  if (!second_known)
    throw Error("", "estimator/second", "expected none, laplacian, twice or hessian");
  if (!data.structured() && (k < kMinNeighbours || k > kMaxNeighbours))
    throw Error("", "estimator/k", "expected " + std::to_string(kMinNeighbours) + " ≤ k ≤ " +
                                       std::to_string(kMaxNeighbours));
  using deriv::NeighbourhoodKind;
  if (neighbourhood != NeighbourhoodKind::knn && neighbourhood != NeighbourhoodKind::ring1 &&
      neighbourhood != NeighbourhoodKind::ring2)
    throw Error("", "estimator/neighbourhood", "expected knn, ring1 or ring2");
  if (smooth_levels < 0 || smooth_levels > kMaxSmoothLevels)
    throw Error("", "estimator/smooth_levels", "expected 0 to " + std::to_string(kMaxSmoothLevels) + " levels");
  if (outlier_sigmas && !(*outlier_sigmas > 0))
    throw Error("", "estimator/outlier_sigmas", "expected n > 0");
}

namespace detail {

bool over_time(const HistogramRequest& r) {
  return r.x == Quantity::cov || r.y == Quantity::cov || r.y == Quantity::time;
}

void check_axes(const HistogramRequest& r) {
  for (int b : {r.bins_x, r.bins_y, r.bins_z})
    if (b < 1 || b > hist::kMaxBins)
      throw Error("", "histogram/bins",
                  "expected 1 to " + std::to_string(hist::kMaxBins) + " bins per axis");
  if (r.x == Quantity::time) throw Error("", "histogram/x", "expected value, gradmag, d2 or cov");
  if (r.x == Quantity::cov && r.y)
    throw Error("", "histogram/x", "cov on x makes a 1D histogram: no y (or x value, y cov)");
  if ((r.y == Quantity::cov || r.y == Quantity::time) && r.x != Quantity::value)
    throw Error("", "histogram/x", "value × cov and the time histogram have x = value");
  if (r.y == Quantity::value)
    throw Error("", "histogram/y", "expected gradmag, d2, cov, time or none (1D)");
  if (r.z && !(r.z == Quantity::d2 && r.y == Quantity::gradmag && r.x == Quantity::value))
    throw Error("", "histogram/z", "the histogram volume is value × gradmag × d2");
  if (r.time_step && r.all_steps)
    throw Error("", "histogram/all_steps", "give a time step or all steps, not both");
}

}  // namespace detail

void HistogramRequest::validate(const Dataset& data) const {
  detail::check_axes(*this);
  if (detail::over_time(*this) && data.steps.size() < 2)
    throw Error(data.source, x == Quantity::cov ? "histogram/x" : "histogram/y",
                std::string(x == Quantity::cov ? "cov" : quantity_name(*y)) +
                    " needs a time series (more than one step)");
  if (time_step && *time_step >= data.steps.size())
    throw Error("", "histogram/time_step",
                "expected a step below " + std::to_string(data.steps.size()));
  estimator.validate(data);
}

}  // namespace volsig::stats
