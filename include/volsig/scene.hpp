// SPDX-License-Identifier: MIT
#pragma once
// A dataset step ready to render: the caster for its geometry (grid or tetrahedral mesh)
// behind the one Renderer interface (render.hpp), and the time bookkeeping of
// `volsig render` / `volsig animate`.
#include <cstddef>
#include <memory>

#include "volsig/render.hpp"

namespace volsig::render {

// A GridRenderer for a structured dataset, else a MeshRenderer over its tetrahedra, with
// `channels` of one of its steps (make_channels).
std::unique_ptr<Renderer> make_renderer(const Dataset& data, SampleChannels channels);

// The time of step i: the steps' own time values when they differ, else i.
double step_time(const Dataset& data, std::size_t step);
// The step whose time is nearest t (ties: the earlier).
std::size_t step_at(const Dataset& data, double t);

}  // namespace volsig::render
