// SPDX-License-Identifier: MIT
#include <cmath>
#include <string>
#include <utility>

#include "volsig/error.hpp"
#include "volsig/scene.hpp"

namespace volsig::render {

std::unique_ptr<Renderer> make_renderer(const Dataset& data, SampleChannels channels) {
  if (data.structured()) return std::make_unique<GridRenderer>(data.grid(), std::move(channels));
  return std::make_unique<MeshRenderer>(data.mesh(), std::move(channels));
}

double step_time(const Dataset& data, std::size_t step) {
  if (step >= data.steps.size())
    throw Error("", "render/step", "expected a step below " + std::to_string(data.steps.size()));
  bool distinct = false;
  for (const ScalarField& s : data.steps)
    if (s.time != data.steps.front().time) distinct = true;
  return distinct ? data.steps[step].time : static_cast<double>(step);
}

std::size_t step_at(const Dataset& data, double t) {
  std::size_t best = 0;
  double best_d = INFINITY;
  for (std::size_t i = 0; i < data.steps.size(); ++i) {
    const double d = std::abs(step_time(data, i) - t);
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

}  // namespace volsig::render
