// SPDX-License-Identifier: MIT
// One sample's mesh gradient from a given neighbour list: the gather and plane fit of
// mesh_gradient.cpp, on a list instead of a neighbourhood table.
#include "volsig/sample_gradient.hpp"

#include "deriv/mesh_fit.hpp"

namespace volsig::deriv {

Vec3 sample_gradient(Gradient gradient, std::span<const Vec3> points, std::span<const float> values,
                     std::size_t i, std::span<const std::uint32_t> neighbours) {
  thread_local mesh::Neighbourhood nb;
  mesh::gather(points, neighbours, values, i, nb);
  Vec3 g{0, 0, 0};
  double ratio = 0;
  mesh::plane_fit(gradient, nb, g, ratio);
  return {g[0] / nb.scale, g[1] / nb.scale, g[2] / nb.scale};
}

}  // namespace volsig::deriv
