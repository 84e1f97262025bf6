// SPDX-License-Identifier: MIT
#pragma once
// A dataset step ready to render: its channels and the caster for its geometry (grid or
// tetrahedral mesh), and the time bookkeeping of `volsig render` / `volsig animate`. The
// designer keeps one VolumeRenderer per dataset and re-renders it on every TF edit.
#include <variant>

#include "volsig/render.hpp"

namespace volsig::render {

class VolumeRenderer {
 public:
  VolumeRenderer(const Dataset& data, SampleChannels channels);
  Image render(const tf::Table& table, const RenderOptions& options, RenderStats* stats = nullptr) const;
  std::array<double, 6> bounds() const;
  double reference_length() const;
  const SampleChannels& channels() const;
  bool grid() const { return std::holds_alternative<GridRenderer>(caster_); }

 private:
  std::variant<GridRenderer, MeshRenderer> caster_;
};

// The time of step i: the steps' own time values when they differ, else i.
double step_time(const Dataset& data, std::size_t step);
// The step whose time is nearest t (ties: the earlier).
std::size_t step_at(const Dataset& data, double t);

}  // namespace volsig::render
