// SPDX-License-Identifier: MIT
#pragma once
// tf::Table::lookup in float with the axis maps resolved once per render: entry centres
// at min + (i + ½)(max − min)/n, multilinear between them, clamped beyond (NaN clamps to
// the first entry, as Table::lookup). The per-sample classify step of the mesh caster
// (METHODS.md §8).
#include <algorithm>
#include <array>
#include <cstddef>

#include "volsig/tf/bake.hpp"

namespace volsig::render::detail {

class TableLookup {
 public:
  explicit TableLookup(const tf::Table& t) : rgba_(t.rgba.data()) {
    for (std::size_t a = 0; a < t.axes.size() && a < 3; ++a) {
      const tf::SpaceAxis& ax = t.axes[a];
      const double span = ax.max - ax.min;
      size_[a] = ax.bins;
      last_[a] = static_cast<float>(ax.bins - 1);
      scale_[a] = span != 0 ? static_cast<float>(ax.bins / span) : 0.0f;
      offset_[a] = span != 0 ? static_cast<float>(-ax.min * ax.bins / span - 0.5) : 0.0f;
    }
  }

  // The continuous entry coordinate of channel value q on axis a, clamped to [0, n − 1]
  // (NaN → 0), as at() computes it: the sample reads entries ⌊f⌋ and ⌊f⌋ + 1.
  float coordinate(int a, float q) const {
    float f = q * scale_[static_cast<std::size_t>(a)] + offset_[static_cast<std::size_t>(a)];
    if (!(f > 0)) f = 0;
    if (f > last_[static_cast<std::size_t>(a)]) f = last_[static_cast<std::size_t>(a)];
    return f;
  }

  template <int kDims>
  [[gnu::always_inline]] tf::Rgba at(const float* q) const {
    int i0[3] = {0, 0, 0}, i1[3] = {0, 0, 0};
    float t[3] = {0, 0, 0};
    for (int a = 0; a < kDims; ++a) {
      float f = q[a] * scale_[a] + offset_[a];
      if (!(f > 0)) f = 0;
      if (f > last_[a]) f = last_[a];
      i0[a] = static_cast<int>(f);
      i1[a] = std::min(i0[a] + 1, size_[a] - 1);
      t[a] = f - static_cast<float>(i0[a]);
    }
    const auto mix = [](const tf::Rgba& a, const tf::Rgba& b, float w) {
      return tf::Rgba{a.r + (b.r - a.r) * w, a.g + (b.g - a.g) * w, a.b + (b.b - a.b) * w,
                      a.a + (b.a - a.a) * w};
    };
    const auto n0 = static_cast<std::size_t>(size_[0]), n1 = static_cast<std::size_t>(size_[1]);
    const auto row = [&](int j, int k) {
      const tf::Rgba* r = rgba_ + n0 * (static_cast<std::size_t>(j) + n1 * static_cast<std::size_t>(k));
      return mix(r[i0[0]], r[i1[0]], t[0]);
    };
    if constexpr (kDims == 1) return row(0, 0);
    const auto plane = [&](int k) { return mix(row(i0[1], k), row(i1[1], k), t[1]); };
    if constexpr (kDims == 2) return plane(0);
    return mix(plane(i0[2]), plane(i1[2]), t[2]);
  }

 private:
  const tf::Rgba* rgba_ = nullptr;
  std::array<int, 3> size_{1, 1, 1};
  std::array<float, 3> scale_{}, offset_{}, last_{};
};

}  // namespace volsig::render::detail
