// SPDX-License-Identifier: MIT
#pragma once
// The per-ray kernel of the grid caster (grid_renderer.cpp, METHODS.md §8), in the named
// steps of STYLE.md habit 11: entry/exit (slabs in index space) → sample (trilinear) →
// classify (multilinear table lookup, as tf::Table::lookup) → shade → composite →
// terminate, with the macro-cell skip before the sample. Everything the kernel needs is
// resolved once per render into GridRay; the table dimension and shading are template
// parameters, so the per-sample code has no branches on them, no virtual calls and no
// allocation.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "macro_cells.hpp"
#include "sampling.hpp"

namespace volsig::render::detail {

// Table axis coordinate → continuous entry index f = x·scale + offset, clamped to
// [0, last] (tf::Table::lookup's centres at min + (i + ½)(max − min)/n).
struct AxisMap {
  float scale = 0, offset = 0, last = 0;
};

struct RayCounts {
  std::size_t rays = 0, samples = 0, skipped = 0;
};

// Opacity correction α' = 1 − (1 − α)^ratio (METHODS.md §8) in float, through log1p and
// expm1 so that small α keep their relative precision (1 − α would round them).
inline float corrected_alpha(float alpha, float ratio) {
  if (alpha >= 1.0f) return 1.0f;
  return -std::expm1(ratio * std::log1p(-alpha));
}
// The same for the full steps, whose ratio is fixed per render: the default ratio ½
// (step 0.5, reference 1) and 1 are exact identities that avoid two transcendental
// functions per sample, 1 − (1 − α)^½ = α / (1 + √(1 − α)) (no cancellation for small α).
enum class RatioKind { one, half, general };
template <RatioKind kKind>
inline float corrected_alpha_fixed(float alpha, float ratio) {
  if constexpr (kKind == RatioKind::one) return alpha;
  if constexpr (kKind == RatioKind::half) return alpha >= 1.0f ? 1.0f : alpha / (1.0f + std::sqrt(1.0f - alpha));
  return corrected_alpha(alpha, ratio);
}

struct GridRay {
  Index3 dims{0, 0, 0};
  Vec3 origin{0, 0, 0};
  std::array<double, 9> to_index{};
  const tf::Rgba* table = nullptr;
  std::array<int, 3> table_size{1, 1, 1};
  std::array<AxisMap, 3> axis{};
  std::array<const float*, 3> axis_channel{nullptr, nullptr, nullptr};
  const float *gx = nullptr, *gy = nullptr, *gz = nullptr;
  Lighting lighting;
  double step = 1, step_ratio = 1, reference = 1;  // Δs and Δs₀ in world units
  float termination = 1;
  const std::uint8_t* empty = nullptr;  // per macro-cell, or null: no skipping
  std::array<std::int64_t, 3> macro_dims{0, 0, 0};

  // The trilinear cell of an index-space point: base node and fractions.
  struct Cell {
    std::size_t base = 0;
    std::array<std::int64_t, 3> i{0, 0, 0};
    float fx = 0, fy = 0, fz = 0;
  };
  [[gnu::always_inline]] Cell cell_at(const double* p) const {
    Cell c;
    float f[3];
    for (int a = 0; a < 3; ++a) {
      const double hi = static_cast<double>(dims[a] - 1);
      const double x = std::clamp(p[a], 0.0, hi);  // rounding may step just outside
      c.i[a] = std::min(static_cast<std::int64_t>(x), dims[a] - 2);
      f[a] = static_cast<float>(x - static_cast<double>(c.i[a]));
    }
    c.fx = f[0], c.fy = f[1], c.fz = f[2];
    c.base = static_cast<std::size_t>(c.i[0] + dims[0] * (c.i[1] + dims[1] * c.i[2]));
    return c;
  }
  [[gnu::always_inline]] float interp(const float* v, const Cell& c) const {
    const std::size_t sy = static_cast<std::size_t>(dims[0]);
    const std::size_t sz = sy * static_cast<std::size_t>(dims[1]);
    const float* p = v + c.base;
    const float x00 = p[0] + (p[1] - p[0]) * c.fx;
    const float x10 = p[sy] + (p[sy + 1] - p[sy]) * c.fx;
    const float x01 = p[sz] + (p[sz + 1] - p[sz]) * c.fx;
    const float x11 = p[sz + sy] + (p[sz + sy + 1] - p[sz + sy]) * c.fx;
    const float y0 = x00 + (x10 - x00) * c.fy, y1 = x01 + (x11 - x01) * c.fy;
    return y0 + (y1 - y0) * c.fz;
  }

  template <int kDims>
  [[gnu::always_inline]] tf::Rgba lookup(const float* q) const {
    int i0[3] = {0, 0, 0}, i1[3] = {0, 0, 0};
    float t[3] = {0, 0, 0};
    for (int a = 0; a < kDims; ++a) {
      float f = q[a] * axis[a].scale + axis[a].offset;
      if (!(f > 0)) f = 0;  // also NaN, as tf::Table::lookup
      if (f > axis[a].last) f = axis[a].last;
      i0[a] = static_cast<int>(f);
      i1[a] = std::min(i0[a] + 1, table_size[a] - 1);
      t[a] = f - static_cast<float>(i0[a]);
    }
    const auto mix = [](const tf::Rgba& a, const tf::Rgba& b, float w) {
      return tf::Rgba{a.r + (b.r - a.r) * w, a.g + (b.g - a.g) * w, a.b + (b.b - a.b) * w,
                      a.a + (b.a - a.a) * w};
    };
    const std::size_t n0 = static_cast<std::size_t>(table_size[0]);
    const std::size_t n1 = static_cast<std::size_t>(table_size[1]);
    const auto row = [&](int j, int k) {
      const tf::Rgba* r = table + n0 * (static_cast<std::size_t>(j) + n1 * static_cast<std::size_t>(k));
      return mix(r[i0[0]], r[i1[0]], t[0]);
    };
    if constexpr (kDims == 1) return row(0, 0);
    const auto plane = [&](int k) { return mix(row(i0[1], k), row(i1[1], k), t[1]); };
    if constexpr (kDims == 2) return plane(0);
    return mix(plane(i0[2]), plane(i1[2]), t[2]);
  }

  // Where the ray (index space o + t·d) leaves the macro-cell holding cell c.
  double macro_exit(const Cell& c, const double* o, const double* inv_d) const {
    double t = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(inv_d[a])) continue;
      const std::int64_t lo = (c.i[a] >> kMacroShift) << kMacroShift;
      const double bound = inv_d[a] > 0 ? static_cast<double>(std::min(lo + kMacroCells, dims[a] - 1))
                                        : static_cast<double>(lo);
      t = std::min(t, (bound - o[a]) * inv_d[a]);
    }
    return t;
  }

  template <int kDims, bool kShade, RatioKind kRatio>
  std::array<float, 4> trace(const Ray& ray, RayCounts& counts) const {
    // Entry/exit: the ray in index space, clipped to the node box [0, n − 1]³.
    double o[3], d[3], inv_d[3];
    for (int r = 0; r < 3; ++r) {
      o[r] = d[r] = 0;
      for (int c = 0; c < 3; ++c) {
        o[r] += to_index[3 * r + c] * (ray.origin[c] - origin[c]);
        d[r] += to_index[3 * r + c] * ray.direction[c];
      }
    }
    double t0 = 0, t1 = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      const double hi = static_cast<double>(dims[a] - 1);
      inv_d[a] = d[a] != 0 ? 1.0 / d[a] : std::numeric_limits<double>::infinity();
      if (d[a] == 0) {
        if (o[a] < 0 || o[a] > hi) return {0, 0, 0, 0};
        continue;
      }
      double ta = -o[a] * inv_d[a], tb = (hi - o[a]) * inv_d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (!(t1 > t0)) return {0, 0, 0, 0};
    ++counts.rays;

    // Midpoints of N full steps, then the partial step's midpoint (grid_renderer.cpp).
    const double length = t1 - t0;
    const auto full = static_cast<std::int64_t>(std::floor(length / step));
    const double rest = length - static_cast<double>(full) * step;
    const std::int64_t total = full + (rest > 1e-6 * step ? 1 : 0);
    const float full_ratio = static_cast<float>(step_ratio);
    const float rest_ratio = static_cast<float>(rest / reference);

    Accumulator acc;
    std::int64_t k = 0;
    while (k < total) {
      const bool partial = k >= full;
      const double t = partial ? t0 + static_cast<double>(full) * step + 0.5 * rest
                               : t0 + (static_cast<double>(k) + 0.5) * step;
      const double p[3] = {o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2]};
      const Cell cell = cell_at(p);
      if (empty != nullptr) {
        const auto m = static_cast<std::size_t>(
            (cell.i[0] >> kMacroShift) +
            macro_dims[0] * ((cell.i[1] >> kMacroShift) + macro_dims[1] * (cell.i[2] >> kMacroShift)));
        if (empty[m] != 0) {
          // Skip: α = 0 everywhere in the macro-cell, so its samples add nothing; go on
          // at the first sample past its exit (the same sample positions as without).
          ++counts.skipped;
          const double exit = macro_exit(cell, o, inv_d);
          const double next = std::floor((exit - t0) / step - 0.5) + 1;
          k = std::max(k + 1, next < static_cast<double>(full) ? static_cast<std::int64_t>(next) : full);
          continue;
        }
      }
      // Sample and classify.
      float q[3] = {0, 0, 0};
      for (int a = 0; a < kDims; ++a) q[a] = interp(axis_channel[a], cell);
      ++counts.samples;
      tf::Rgba c = lookup<kDims>(q);
      ++k;
      if (!(c.a > 0)) continue;
      const float alpha = partial ? corrected_alpha(c.a, rest_ratio)
                                  : corrected_alpha_fixed<kRatio>(c.a, full_ratio);
      if constexpr (kShade)
        c = shade(c, interp(gx, cell), interp(gy, cell), interp(gz, cell), ray.direction, lighting);
      // Composite and terminate.
      acc.add(c, alpha);
      if (acc.a >= termination) break;
    }
    return {acc.r, acc.g, acc.b, acc.a};
  }
};

}  // namespace volsig::render::detail
