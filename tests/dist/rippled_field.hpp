// SPDX-License-Identifier: MIT
#pragma once
// The distributed tests' grid: 37 × 29 × 23 nodes, anisotropic, rotated about z, a blurred
// sphere with a ripple (so that every stencil sees varying data); for the histograms also a
// constant background corner (the fused path skips it) and three NaN samples.
#include <cmath>
#include <limits>
#include <vector>

#include "volsig/dataset.hpp"
#include "volsig/synth.hpp"

namespace volsig::test {

inline Dataset rippled_field(bool background_and_nans) {
  GridGeometry g;
  g.dims = {37, 29, 23};
  g.spacing = {0.9, 1.1, 1.7};
  g.origin = {-3, 2, 5};
  const double c = std::cos(0.5), s = std::sin(0.5);
  g.direction = {c, -s, 0, s, c, 0, 0, 0, 1};
  const synth::BlurredSphere sphere{.centre = {0.5, 0.5, 0.5}, .radius = 0.3, .width = 0.2};
  ScalarField f;
  f.name = "rippled";
  std::vector<float> v(g.node_count());
  for (std::int64_t k = 0; k < 23; ++k)
    for (std::int64_t j = 0; j < 29; ++j)
      for (std::int64_t i = 0; i < 37; ++i) {
        const Vec3 p{i / 36.0, j / 28.0, k / 22.0};
        double x = sphere.value(p) + 0.05 * std::sin(9 * p[0] + 4 * p[1] * p[2]);
        if (background_and_nans && i < 6 && j < 6 && k < 6) x = 0.25;
        v[g.index(i, j, k)] = static_cast<float>(x);
      }
  if (background_and_nans)
    for (const std::size_t i : {std::size_t{400}, std::size_t{9000}, g.node_count() - 2})
      v[i] = std::numeric_limits<float>::quiet_NaN();
  f.values = std::move(v);
  update_stats(f);
  Dataset d;
  d.geometry = g;
  d.steps.push_back(std::move(f));
  return d;
}

}  // namespace volsig::test
