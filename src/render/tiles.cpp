// SPDX-License-Identifier: MIT
// The tile loop of both ray casters (sampling.hpp): square tiles of options.tile pixels
// in parallel (oneTBB, in an arena of options.threads when > 0), then the progressive
// fill. Every traced pixel is written by exactly one call of trace(px, py) and the fill
// reads only traced pixels, so the image does not depend on the schedule. A cancel request
// (RenderOptions::cancel) is seen before each tile.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>

#include "sampling.hpp"

namespace volsig::render::detail {

namespace {

// Traced columns (rows) with subsample n: every n-th and the last one, so the fill only
// interpolates and never extrapolates.
bool traced(int i, int n, int size) { return i % n == 0 || i == size - 1; }

// The traced neighbours of i: i0 ≤ i ≤ i1 and the weight of i1.
struct Bracket {
  int i0, i1;
  float t;
};
Bracket bracket(int i, int n, int size) {
  const int i0 = i - i % n;
  const int i1 = std::min(i0 + n, size - 1);
  return {i0, i1, i1 > i0 ? static_cast<float>(i - i0) / static_cast<float>(i1 - i0) : 0.0f};
}

// Bilinear fill of the untraced pixels of row y from the traced pixels around them.
void fill_row(RgbaFloatImage& img, int y, int n) {
  const int w = img.width, h = img.height;
  const Bracket by = bracket(y, n, h);
  const auto px = [&](int x, int yy) { return img.pixels[static_cast<std::size_t>(yy) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)].data(); };
  const bool row_traced = traced(y, n, h);
  for (int x = 0; x < w; ++x) {
    if (row_traced && traced(x, n, w)) continue;
    const Bracket bx = bracket(x, n, w);
    const float* a = px(bx.i0, by.i0);
    const float* b = px(bx.i1, by.i0);
    const float* c = px(bx.i0, by.i1);
    const float* d = px(bx.i1, by.i1);
    float* out = px(x, y);
    for (int k = 0; k < 4; ++k) {
      const float top = a[k] + (b[k] - a[k]) * bx.t;
      const float bottom = c[k] + (d[k] - c[k]) * bx.t;
      out[k] = top + (bottom - top) * by.t;
    }
  }
}

// False when tiles were skipped because of a cancel request.
bool run_tiles(const RenderOptions& o, RgbaFloatImage& img,
               const std::function<std::array<float, 4>(int, int)>& trace) {
  const int tile = o.tile, n = o.subsample;
  const int tiles_x = (img.width + tile - 1) / tile, tiles_y = (img.height + tile - 1) / tile;
  std::atomic<bool> skipped{false};
  tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y), [&](const tbb::blocked_range<int>& r) {
    for (int t = r.begin(); t != r.end(); ++t) {
      if (cancel_requested(o)) {
        skipped.store(true, std::memory_order_relaxed);
        return;
      }
      const int x0 = (t % tiles_x) * tile, y0 = (t / tiles_x) * tile;
      const int x1 = std::min(x0 + tile, img.width), y1 = std::min(y0 + tile, img.height);
      for (int y = y0; y < y1; ++y) {
        if (!traced(y, n, img.height)) continue;
        for (int x = x0; x < x1; ++x) {
          if (!traced(x, n, img.width)) continue;
          img.pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x)] = trace(x, y);
        }
      }
    }
  });
  if (skipped.load()) return false;
  if (n > 1)
    tbb::parallel_for(tbb::blocked_range<int>(0, img.height), [&](const tbb::blocked_range<int>& r) {
      for (int y = r.begin(); y != r.end(); ++y) fill_row(img, y, n);
    });
  return true;
}

}  // namespace

void for_each_tile(const RenderOptions& options, RgbaFloatImage& image,
                   const std::function<std::array<float, 4>(int px, int py)>& trace) {
  check_options(options);
  image.width = options.camera.width;
  image.height = options.camera.height;
  image.pixels.assign(image.pixel_count(), RgbaFloat{});
  bool complete = false;
  if (options.threads > 0) {
    tbb::task_arena arena(options.threads);
    arena.execute([&] { complete = run_tiles(options, image, trace); });
  } else {
    complete = run_tiles(options, image, trace);
  }
  if (!complete) throw Cancelled();
}

}  // namespace volsig::render::detail
