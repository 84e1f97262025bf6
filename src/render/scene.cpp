// SPDX-License-Identifier: MIT
#include <cmath>

#include "volsig/error.hpp"
#include "volsig/scene.hpp"

namespace volsig::render {

namespace {
std::variant<GridRenderer, MeshRenderer> make_caster(const Dataset& data, SampleChannels channels) {
  if (data.structured()) return GridRenderer(data.grid(), std::move(channels));
  return MeshRenderer(data.mesh(), std::move(channels));
}
}  // namespace

VolumeRenderer::VolumeRenderer(const Dataset& data, SampleChannels channels)
    : caster_(make_caster(data, std::move(channels))) {}

Image VolumeRenderer::render(const tf::Table& table, const RenderOptions& options,
                             RenderStats* stats) const {
  return std::visit([&](const auto& c) { return c.render(table, options, stats); }, caster_);
}
std::array<double, 6> VolumeRenderer::bounds() const {
  return std::visit([](const auto& c) { return c.bounds(); }, caster_);
}
double VolumeRenderer::reference_length() const {
  return std::visit([](const auto& c) { return c.reference_length(); }, caster_);
}
const SampleChannels& VolumeRenderer::channels() const {
  return std::visit([](const auto& c) -> const SampleChannels& { return c.channels(); }, caster_);
}

double step_time(const Dataset& data, std::size_t step) {
  if (step >= data.steps.size())
    throw Error("", "--data-step", "expected a step below " + std::to_string(data.steps.size()));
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
