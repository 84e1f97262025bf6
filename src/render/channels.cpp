// SPDX-License-Identifier: MIT
// The per-sample channels a render needs: the step's values, the derivatives of
// the statistics pipeline (METHODS.md §2–3: the same smoothing and estimators as the
// histograms the TF was designed on, so a widget over |∇f| selects the same samples in
// the image as in the histogram) and the coefficient of variation over time (§6).
// SampleChannels::channel lives with the sampling code (tiles.cpp).
#include <cmath>
#include <string>
#include <utility>

#include "volsig/error.hpp"
#include "volsig/render.hpp"
#include "volsig/time_stats.hpp"

namespace volsig::render {

// CoV per sample over every step. Where it is undefined (mean 0, METHODS.md §6) or the
// series has a non-finite value, the channel holds 0: the renderers interpolate channels
// trilinearly or linearly inside tets, and a NaN would spread to every sample touching
// that node (the histograms exclude such samples; an image has no such choice).
std::vector<float> cov_channel(const std::vector<ScalarField>& steps, const std::string& source) {
  if (steps.size() < 2)
    throw Error(source, "render/table", "the TF is over cov, which needs a time series (more than one step)");
  std::vector<float> cov = hist::time_statistics(steps).cov;
  for (float& c : cov)
    if (!std::isfinite(c)) c = 0.0f;
  return cov;
}

SampleChannels make_channels(const Dataset& data, std::size_t step, const ChannelNeeds& needs,
                             const stats::EstimatorOptions& estimator) {
  if (step >= data.steps.size())
    throw Error(data.source, "render/time_step",
                "expected a step below " + std::to_string(data.steps.size()));
  SampleChannels ch;
  if (needs.gradient || needs.d2) {
    stats::DeriveRequest r{.estimator = estimator, .time_step = step};
    // f'' costs as much as the gradient again (Hessian path): only when a table axis asks.
    if (!needs.d2) {
      r.estimator.second = deriv::SecondDerivative::none;
    } else if (r.estimator.second == deriv::SecondDerivative::none) {
      throw Error(data.source, "estimator/second",
                  "the TF is over d2: choose an f'' estimator, not none");
    }
    stats::DeriveResult d = stats::derive(data, r);
    ch.value = std::move(d.values);
    if (needs.gradient) {
      ch.gradmag = std::move(d.derivatives.gradmag);
      ch.gx = std::move(d.derivatives.gx);
      ch.gy = std::move(d.derivatives.gy);
      ch.gz = std::move(d.derivatives.gz);
    }
    if (needs.d2) ch.d2 = std::move(d.derivatives.d2);
  } else {
    // No derivative: only the smoothing the histograms applied (a copy when levels = 0).
    ch.value = stats::smooth(data, step, estimator.smooth_levels, estimator.k);
  }
  if (needs.cov) ch.cov = cov_channel(data.steps, data.source);
  return ch;
}

ChannelNeeds needs_for(const tf::Table& table, bool shading) {
  ChannelNeeds n;
  n.gradient = shading;
  for (const tf::SpaceAxis& a : table.axes) {
    switch (a.quantity) {
      case tf::Quantity::value: break;
      case tf::Quantity::gradmag: n.gradient = true; break;
      case tf::Quantity::d2: n.d2 = true; break;
      case tf::Quantity::cov: n.cov = true; break;
      case tf::Quantity::time: break;  // tables are never over time (tf validate); no channel
    }
  }
  return n;
}

}  // namespace volsig::render
