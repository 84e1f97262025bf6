// SPDX-License-Identifier: MIT
#pragma once
// One mesh sample's gradient from a neighbour list given by the caller, fitted exactly as
// mesh_derivatives fits every sample (METHODS.md §2): for code that changes a mesh and
// refits the few samples a change touches (simplification).
#include <cstddef>
#include <cstdint>
#include <span>

#include "volsig/derivatives.hpp"
#include "volsig/geometry.hpp"

namespace volsig::deriv {

// ∇f at points[i] from the LS / WLS plane through the differences to `neighbours` (a mesh
// estimator: knn-ls, knn-wls, knn-wls-dc). Duplicate points are skipped; fewer than 3
// usable neighbours give the minimum-norm (pseudo-inverse) fit, never NaN.
Vec3 sample_gradient(Gradient gradient, std::span<const Vec3> points, std::span<const float> values,
                     std::size_t i, std::span<const std::uint32_t> neighbours);

}  // namespace volsig::deriv
