// SPDX-License-Identifier: MIT
#pragma once
// What the grid and mesh ray casters share (METHODS.md §8): the TF lookup from
// interpolated channel values, opacity correction, front-to-back compositing, Blinn–Phong
// shading with a headlight, and the tile loop with the progressive fill.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>

#include "volsig/error.hpp"
#include "volsig/render.hpp"

namespace volsig::render::detail {

// Which channel feeds each table axis, resolved once per render.
struct AxisChannels {
  int dims = 1;
  std::array<const FloatBuffer*, 3> channel{nullptr, nullptr, nullptr};
};
// Throws volsig::Error("", "render/table", …) when the table needs a channel that is missing
// ("the TF is over value × gradmag: the renderer has no gradmag").
AxisChannels resolve_axes(const tf::Table& table, const SampleChannels& channels);

// Throws volsig::Error naming the option ("--step", "tile", …) when RenderOptions are out
// of range: step and reference_step > 0, tile ≥ 1, threads ≥ 0, subsample 1, 2, 4 or 8,
// termination > 0, lighting terms finite and ≥ 0. The camera is checked by View.
// for_each_tile calls it; renderers call it before any precomputation.
void check_options(const RenderOptions& options);
// Every non-empty channel has one value per sample (`samples` of them, called `unit`:
// "nodes", "points"), value is present, and the gradient has all three components or
// none. Throws volsig::Error naming the channel.
void check_channels(const SampleChannels& channels, std::size_t samples, const char* unit);

// Whether RenderOptions::cancel is set. Relaxed: the flag publishes no data, and a tile
// started just before it is set may finish.
inline bool cancel_requested(const RenderOptions& o) {
  return o.cancel != nullptr && o.cancel->load(std::memory_order_relaxed);
}
// At the start of a render: nothing done yet, so *stats (if given) is zeroed.
inline void throw_if_cancelled(const RenderOptions& o, RenderStats* stats) {
  if (!cancel_requested(o)) return;
  if (stats != nullptr) *stats = RenderStats{};
  throw Cancelled();
}

// α' = 1 − (1 − α)^(Δs/Δs₀) (METHODS.md §8).
inline float correct_opacity(float alpha, double step_ratio) {
  if (alpha <= 0.0f) return 0.0f;
  if (alpha >= 1.0f) return 1.0f;
  return static_cast<float>(1.0 - std::pow(1.0 - static_cast<double>(alpha), step_ratio));
}

// Front to back: C ← C + (1 − A)·α·c, A ← A + (1 − A)·α.
struct Accumulator {
  float r = 0, g = 0, b = 0, a = 0;
  void add(const tf::Rgba& c, float alpha) {
    const float w = (1.0f - a) * alpha;
    r += w * c.r;
    g += w * c.g;
    b += w * c.b;
    a += w;
  }
};

// Blinn–Phong with the light at the eye (so L = V = H = −ray direction), two-sided
// (|N·L|: boundaries look the same from either side). A zero gradient leaves the colour
// unshaded: there is no surface to light.
inline tf::Rgba shade(tf::Rgba c, double gx, double gy, double gz, const Vec3& ray_dir,
                      const Lighting& l) {
  if (!l.enabled) return c;
  const double n = std::sqrt(gx * gx + gy * gy + gz * gz);
  if (!(n > 0)) return c;
  const double ndotl = std::abs(gx * ray_dir[0] + gy * ray_dir[1] + gz * ray_dir[2]) / n;
  const double diffuse = l.ambient + l.diffuse * ndotl;
  const double spec = l.specular * std::pow(ndotl, l.shininess);
  const auto ch = [&](float v) {
    return static_cast<float>(std::min(1.0, static_cast<double>(v) * diffuse + spec));
  };
  return {ch(c.r), ch(c.g), ch(c.b), c.a};
}

// Calls trace(px, py) → RGBA for every traced pixel, in parallel over tiles (oneTBB, the
// options' thread count), and fills the pixels between traced ones bilinearly when
// options.subsample > 1. Each pixel depends only on its own ray: the image is the same for
// any thread count. Checks options.cancel before each tile; once it is set the remaining
// tiles are skipped and it throws volsig::Cancelled (after every started tile finished).
void for_each_tile(const RenderOptions& options, RgbaFloatImage& image,
                   const std::function<std::array<float, 4>(int px, int py)>& trace);

}  // namespace volsig::render::detail
