// SPDX-License-Identifier: MIT
#pragma once
// Small generated grid fields shared by the grid derivative, smoothing and fused histogram
// tests (tests/deriv/test_grid_*.cpp, test_fused_histogram.cpp).
#include <cstdint>
#include <random>
#include <vector>

#include "volsig/derivatives.hpp"
#include "volsig/geometry.hpp"

namespace volsig::test {

inline GridGeometry make_grid(Index3 dims, Vec3 spacing, Vec3 origin = {0, 0, 0}) {
  GridGeometry g;
  g.dims = dims;
  g.spacing = spacing;
  g.origin = origin;
  return g;
}

// f(position) at every node, x fastest.
template <class F>
std::vector<float> sample(const GridGeometry& g, F&& f) {
  std::vector<float> v(g.node_count());
  for (std::int64_t k = 0; k < g.dims[2]; ++k)
    for (std::int64_t j = 0; j < g.dims[1]; ++j)
      for (std::int64_t i = 0; i < g.dims[0]; ++i)
        v[g.index(i, j, k)] = static_cast<float>(f(g.position(i, j, k)));
  return v;
}

inline std::vector<float> white_noise(std::size_t n, std::uint64_t seed, float lo = -1,
                                      float hi = 1) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(lo, hi);
  std::vector<float> v(n);
  for (float& x : v) x = u(rng);
  return v;
}

inline bool interior(const GridGeometry& g, std::int64_t i, std::int64_t j, std::int64_t k,
                     std::int64_t margin = 1) {
  return i >= margin && j >= margin && k >= margin && i < g.dims[0] - margin &&
         j < g.dims[1] - margin && k < g.dims[2] - margin;
}

// Every grid gradient estimator, from the registry.
inline std::vector<deriv::Gradient> grid_gradients() {
  std::vector<deriv::Gradient> out;
  for (const auto& info : deriv::gradient_registry())
    if (info.for_grids) out.push_back(info.id);
  return out;
}

}  // namespace volsig::test
