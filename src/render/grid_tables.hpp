// SPDX-License-Identifier: MIT
#pragma once
// Per-render tables of the grid caster (grid_ray.hpp, METHODS.md §8), baked once so that
// the per-sample code does no transcendental maths:
// - the TF with the opacity already corrected for the full step, α' = 1 − (1 − α)^(Δs/Δs₀),
//   and the colour premultiplied by α' (as VTK's fixed-point caster bakes its tables). The
//   multilinear lookup then interpolates α' and α'·c between entries instead of correcting
//   the interpolated α: both are second-order close to the exact α' of the TF at the
//   sample, and equal where the TF is locally constant (the homogeneous-cube closed form
//   stays exact). Each used axis gets one padding entry (a copy of its last), so the upper
//   neighbour of a clamped entry coordinate needs no clamp.
// - the Blinn–Phong specular term k_s·(n·l)^shininess over n·l ∈ [0, 1], linear between
//   4096 intervals: the interpolation error is ≤ k_s·s(s − 1)/(8·4096²) (1e-5 at the
//   default shininess 24), far below an 8-bit image step.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "volsig/render.hpp"
#include "volsig/tf/bake.hpp"

namespace volsig::render::detail {

// Four floats in one SSE register (GCC/Clang vector extension): an RGBA entry, or a node's
// (gx, gy, gz, value), so one trilinear fetch interpolates all four at once.
typedef float V4 __attribute__((vector_size(16)));
typedef int I4 __attribute__((vector_size(16)));

// α' of one step whose length is `ratio` reference steps (METHODS.md §8), in double
// through log1p/expm1 so that small α keep their relative precision.
inline double corrected_opacity(double alpha, double ratio) {
  if (!(alpha > 0)) return 0;
  if (alpha >= 1) return 1;
  return -std::expm1(ratio * std::log1p(-alpha));
}

struct BakedTable {
  std::vector<V4> rgba;             // (α'·r, α'·g, α'·b, α'), padded axes, axis 0 fastest
  std::array<std::size_t, 3> stride{0, 0, 0};  // entries between neighbours along each axis
};

inline BakedTable bake_table(const tf::Table& t, double ratio) {
  const int dims = static_cast<int>(t.axes.size());
  std::array<std::size_t, 3> n{1, 1, 1}, p{1, 1, 1};
  for (int a = 0; a < dims; ++a) {
    n[static_cast<std::size_t>(a)] = static_cast<std::size_t>(t.size(a));
    p[static_cast<std::size_t>(a)] = n[static_cast<std::size_t>(a)] + 1;
  }
  BakedTable b;
  b.stride = {1, p[0], p[0] * p[1]};
  b.rgba.resize(p[0] * p[1] * p[2]);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, p[1] * p[2]), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t row = r.begin(); row != r.end(); ++row) {
      const std::size_t j = std::min(row % p[1], n[1] - 1), k = std::min(row / p[1], n[2] - 1);
      for (std::size_t i = 0; i < p[0]; ++i) {
        const tf::Rgba& c = t.rgba[std::min(i, n[0] - 1) + n[0] * (j + n[1] * k)];
        const float a = static_cast<float>(corrected_opacity(c.a, ratio));
        b.rgba[i + p[0] * row] = V4{a * c.r, a * c.g, a * c.b, a};
      }
    }
  });
  return b;
}

inline constexpr int kSpecularIntervals = 4096;

// k_s·x^s at x = i/4096, i = 0…4096, and one padding entry.
inline std::vector<float> specular_table(const Lighting& l) {
  std::vector<float> s(kSpecularIntervals + 2);
  for (int i = 0; i <= kSpecularIntervals; ++i)
    s[static_cast<std::size_t>(i)] =
        static_cast<float>(l.specular * std::pow(static_cast<double>(i) / kSpecularIntervals, l.shininess));
  s.back() = s[kSpecularIntervals];
  return s;
}

}  // namespace volsig::render::detail
