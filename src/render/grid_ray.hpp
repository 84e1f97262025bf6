// SPDX-License-Identifier: MIT
#pragma once
// The per-ray kernel of the grid caster (grid_renderer.cpp, METHODS.md §8), in the named
// steps of a ray (docs/RENDERING.md): entry/exit (slabs in index space) → sample (trilinear) →
// classify (multilinear lookup in the per-render table with α' already corrected for the
// step, grid_tables.hpp) → shade → composite → terminate, with the macro-cell skip before
// the sample. Everything the kernel needs is resolved once per render into GridRay; the
// table dimension and shading are template parameters, so the per-sample code has no
// branches on them, no virtual calls, no allocation and no transcendental functions.
// Speed (docs/PERFORMANCE.md): the shaded kernel reads one interleaved
// (gx, gy, gz, value) float quadruple per node, so a trilinear fetch of value and gradient
// is 8 aligned 16-byte loads and 7 four-wide lerps; sample positions are float
// (index-space coordinates ≤ 2^24, position error ≤ 1e-4 cell for 256³); macro-cells are
// walked by a 3D DDA, so the sample loop itself has no skip test; compositing is
// branch-free; on x86-64 the sample loop is also built for AVX2 + FMA, chosen at run time
// (measured 2.2× less CPU time than the previous kernel on the benchmark, 1 thread).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "grid_tables.hpp"
#include "macro_cells.hpp"
#include "sampling.hpp"

// x86-64 builds also compile the sample loop for AVX2 + FMA and pick it at run time.
#if defined(__x86_64__) && defined(__GNUC__)
#define VOLSIG_GRID_AVX2 1
#else
#define VOLSIG_GRID_AVX2 0
#endif

namespace volsig::render::detail {

// Table axis coordinate → continuous entry index f = x·scale + offset, clamped to
// [0, last] (tf::Table::lookup's centres at min + (i + ½)(max − min)/n).
struct AxisMap {
  float scale = 0, offset = 0, last = 0;
};

struct RayCounts {
  std::size_t rays = 0, samples = 0, skipped = 0;
};

struct GridRay {
  Index3 dims{0, 0, 0};
  Vec3 origin{0, 0, 0};
  std::array<double, 9> to_index{};
  // Classification: the baked table (full steps) and the TF itself (the partial step).
  const V4* baked = nullptr;
  std::array<std::size_t, 3> baked_stride{0, 0, 0};
  const tf::Rgba* table = nullptr;
  std::array<int, 3> table_size{1, 1, 1};
  std::array<AxisMap, 3> axis{};
  std::array<const float*, 3> axis_channel{nullptr, nullptr, nullptr};
  const V4* node = nullptr;  // (gx, gy, gz, value) per node; shading only
  // Shading: ambient and diffuse coefficients, the specular table (grid_tables.hpp).
  float ambient = 0, diffuse = 0;
  const float* specular = nullptr;
  double step = 1, reference = 1;  // Δs and Δs₀ in world units
  float termination = 1;
  bool avx2 = false;  // the CPU has AVX2 and FMA
  const std::uint8_t* empty = nullptr;  // per macro-cell, or null: no skipping
  std::array<std::int64_t, 3> macro_dims{0, 0, 0}, macro_first{0, 0, 0};  // a piece's macro-cells
  // A piece of a larger grid (render.hpp's GridPiece): `dims` stay the whole grid's, so the
  // rays, the sample positions and the cell clamp are the whole render's, while the nodes
  // are the piece's box (box_lo, box_dims) and only the samples whose midpoint lies on the
  // ray's span through the piece's own cells [own_lo, own_hi] are composited.
  bool piece = false;
  Index3 box_lo{0, 0, 0}, box_dims{0, 0, 0};
  std::array<double, 3> own_lo{0, 0, 0}, own_hi{0, 0, 0};

  static constexpr I4 lit_rgb_mask{-1, -1, -1, 0};
  // Set by finish() from dims (and the piece's box).
  std::size_t sy = 0, sz = 0, base_offset = 0;
  I4 last_cell4{0, 0, 0, 0};
  void finish() {
    const Index3 nodes = piece ? box_dims : dims;
    sy = static_cast<std::size_t>(nodes[0]);
    sz = sy * static_cast<std::size_t>(nodes[1]);
    base_offset = piece ? static_cast<std::size_t>(box_lo[0]) + sy * static_cast<std::size_t>(box_lo[1]) +
                              sz * static_cast<std::size_t>(box_lo[2])
                        : 0;
    for (int a = 0; a < 3; ++a) last_cell4[a] = static_cast<int>(dims[a] - 2);
  }

  // The trilinear cell of an index-space point: base node and fractions.
  struct Cell {
    std::size_t base = 0;
    std::array<int, 3> i{0, 0, 0};
    float fx = 0, fy = 0, fz = 0;
  };
  // Sample points lie in the box [0, n − 1]³ up to float rounding (≤ 1e-4 cell): a point
  // just below 0 truncates to cell 0 and one just above n − 1 is held in the last cell,
  // both with a fraction just outside [0, 1] (a negligible extrapolation). p = (x, y, z, 0);
  // the three axes are converted at once.
  [[gnu::always_inline]] Cell cell_at(V4 p) const {
    I4 i = __builtin_convertvector(p, I4);  // truncation
    i = i > last_cell4 ? last_cell4 : i;
    const V4 f = p - __builtin_convertvector(i, V4);
    Cell c;
    c.i = {i[0], i[1], i[2]};
    c.fx = f[0], c.fy = f[1], c.fz = f[2];
    c.base = static_cast<std::size_t>(i[0]) + sy * static_cast<std::size_t>(i[1]) +
             sz * static_cast<std::size_t>(i[2]) - base_offset;
    return c;
  }
  template <class T>
  [[gnu::always_inline]] T interp(const T* v, const Cell& c) const {
    const T* p = v + c.base;
    const T x00 = p[0] + (p[1] - p[0]) * c.fx;
    const T x10 = p[sy] + (p[sy + 1] - p[sy]) * c.fx;
    const T x01 = p[sz] + (p[sz + 1] - p[sz]) * c.fx;
    const T x11 = p[sz + sy] + (p[sz + sy + 1] - p[sz + sy]) * c.fx;
    const T y0 = x00 + (x10 - x00) * c.fy, y1 = x01 + (x11 - x01) * c.fy;
    return y0 + (y1 - y0) * c.fz;
  }

  // Entry coordinate of q on axis a: lower entry and weight of the upper one.
  [[gnu::always_inline]] float entry(float q, int a, int& i0) const {
    float f = q * axis[a].scale + axis[a].offset;
    f = f > 0.0f ? f : 0.0f;  // also NaN, as tf::Table::lookup
    f = f < axis[a].last ? f : axis[a].last;
    i0 = static_cast<int>(f);
    return f - static_cast<float>(i0);
  }

  // (α'·c, α') of the full step, multilinear in the baked table (padded: no upper clamp).
  template <int kDims>
  [[gnu::always_inline]] V4 classify(const float* q) const {
    std::size_t o = 0;
    float t[3] = {0, 0, 0};
    for (int a = 0; a < kDims; ++a) {
      int i = 0;
      t[a] = entry(q[a], a, i);
      o += a == 0 ? static_cast<std::size_t>(i) : static_cast<std::size_t>(i) * baked_stride[a];
    }
    const V4* e = baked + o;
    const auto row = [&](std::size_t r) { return e[r] + (e[r + 1] - e[r]) * t[0]; };
    if constexpr (kDims == 1) return row(0);
    const auto plane = [&](std::size_t p) {
      const V4 a = row(p), b = row(p + baked_stride[1]);
      return a + (b - a) * t[1];
    };
    if constexpr (kDims == 2) return plane(0);
    const V4 a = plane(0), b = plane(baked_stride[2]);
    return a + (b - a) * t[2];
  }

  // The TF itself (as tf::Table::lookup), for the partial step's own correction.
  template <int kDims>
  tf::Rgba lookup(const float* q) const {
    int i0[3] = {0, 0, 0}, i1[3] = {0, 0, 0};
    float t[3] = {0, 0, 0};
    for (int a = 0; a < kDims; ++a) {
      t[a] = entry(q[a], a, i0[a]);
      i1[a] = std::min(i0[a] + 1, table_size[a] - 1);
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

  // Blinn–Phong with the headlight (sampling.hpp's shade() on a premultiplied colour:
  // α'·min(1, c·(k_a + k_d·|n·l|) + k_s·|n·l|^s) = min(α', α'c·(…) + α'·k_s·|n·l|^s)).
  // A zero gradient leaves the colour unshaded.
  // Branch-free: a sample of α' = 0 is shaded too (and adds nothing), which is cheaper
  // than a mispredicted branch on the alternating α of a shell.
  [[gnu::always_inline]] V4 shade(V4 c, V4 g, V4 dir) const {
    const V4 gg = g * g, gd = g * dir;
    const float n2 = gg[0] + gg[1] + gg[2];
    float nl = std::abs(gd[0] + gd[1] + gd[2]) / std::sqrt(n2 > 0.0f ? n2 : 1.0f);
    nl = nl > 0.0f ? nl : 0.0f;  // NaN too
    nl = nl < 1.0f ? nl : 1.0f;
    const float f = nl * static_cast<float>(kSpecularIntervals);
    const int i = static_cast<int>(f);
    const float spec = specular[i] + (specular[i + 1] - specular[i]) * (f - static_cast<float>(i));
    const V4 a = V4{1, 1, 1, 1} * c[3];
    const V4 s = c * (ambient + diffuse * nl) + spec * a;
    const V4 lit = s < a ? s : a;
    const I4 use = n2 > 0.0f ? lit_rgb_mask : I4{0, 0, 0, 0};  // α' unchanged
    return use ? lit : c;
  }

  // A piece's sample rounded across its face is held in its nearest own macro-cell.
  [[gnu::always_inline]] bool is_empty(const Cell& c) const {
    std::int64_t at[3];
    for (int a = 0; a < 3; ++a)
      at[a] = std::clamp<std::int64_t>(c.i[a] >> kMacroShift, macro_first[a], macro_first[a] + macro_dims[a] - 1) -
              macro_first[a];
    return empty[static_cast<std::size_t>(at[0] + macro_dims[0] * (at[1] + macro_dims[1] * at[2]))] != 0;
  }

  // Sample and classify at p: (α'·c, α') shaded, or α' = 0. kValueLane: the table's first
  // axis is the value, read from the interleaved node data.
  template <int kDims, bool kShade, bool kValueLane, bool kPartial>
  [[gnu::always_inline]] V4 sample(const Cell& cell, V4 dir, double rest_ratio) const {
    float q[3] = {0, 0, 0};
    V4 g{0, 0, 0, 0};
    if constexpr (kShade) g = interp(node, cell);
    for (int a = 0; a < kDims; ++a) {
      if (kShade && kValueLane && a == 0) q[0] = g[3];
      else q[a] = interp(axis_channel[a], cell);
    }
    V4 c;
    if constexpr (kPartial) {
      const tf::Rgba r = lookup<kDims>(q);
      const float alpha = static_cast<float>(corrected_opacity(r.a, rest_ratio));
      c = V4{alpha * r.r, alpha * r.g, alpha * r.b, alpha};
    } else {
      c = classify<kDims>(q);
    }
    if constexpr (kShade) c = shade(c, g, dir);
    return c;
  }

  // Full steps k ∈ [k, end) at first + k·delta, composited into acc (α' = 0 adds
  // nothing: no branch); true once the ray is opaque enough to stop. k and acc stay in
  // registers here.
  template <int kDims, bool kShade, bool kValueLane>
  [[gnu::always_inline]] bool composite_body(std::int64_t& k_io, std::int64_t end, V4 first, V4 delta, V4 dir,
                                             V4& acc_io) const {
    V4 acc = acc_io;
    std::int64_t k = k_io;
    bool stop = false;
    for (; k < end;) {
      const V4 c = sample<kDims, kShade, kValueLane, false>(cell_at(first + static_cast<float>(k) * delta), dir, 0.0);
      acc += (1.0f - acc[3]) * c;
      ++k;
      if (acc[3] >= termination) {
        stop = true;
        break;
      }
    }
    acc_io = acc;
    k_io = k;
    return stop;
  }

  // The same loop for any x86-64 and, where the CPU has them (checked once per render),
  // with AVX2 and fused multiply–adds: the image depends on the CPU, not on the threads.
  template <int kDims, bool kShade, bool kValueLane>
  [[gnu::noinline]] bool composite_base(std::int64_t& k, std::int64_t end, V4 first, V4 delta, V4 dir,
                                        V4& acc) const {
    return composite_body<kDims, kShade, kValueLane>(k, end, first, delta, dir, acc);
  }
#if VOLSIG_GRID_AVX2
  template <int kDims, bool kShade, bool kValueLane>
  [[gnu::noinline, gnu::target("avx2,fma"), gnu::optimize("fp-contract=fast")]] bool composite_avx2(
      std::int64_t& k, std::int64_t end, V4 first, V4 delta, V4 dir, V4& acc) const {
    return composite_body<kDims, kShade, kValueLane>(k, end, first, delta, dir, acc);
  }
#endif

  // `jitter` in [0, 1): the full steps start that fraction of a step after the entry, the
  // stretch before them is a partial step of its own (grid_renderer.cpp).
  template <int kDims, bool kShade, bool kValueLane>
  std::array<float, 4> trace(const Ray& ray, double jitter, RayCounts& counts) const {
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
      const double h = static_cast<double>(dims[a] - 1);
      inv_d[a] = d[a] != 0 ? 1.0 / d[a] : std::numeric_limits<double>::infinity();
      if (d[a] == 0) {
        if (o[a] < 0 || o[a] > h) return {0, 0, 0, 0};
        continue;
      }
      double ta = -o[a] * inv_d[a], tb = (h - o[a]) * inv_d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (!(t1 > t0)) return {0, 0, 0, 0};
    // A piece's span of the ray [p0, p1), by the same slab arithmetic: a plane shared by two
    // pieces gives both the same crossing, so the pieces split the whole render's samples
    // (by their midpoints) without overlap or gap. On an axis the ray runs along, the piece
    // holds the ray on its lower face and, at the grid's last node only, on its upper one.
    double p0 = 0, p1 = std::numeric_limits<double>::infinity();
    if (piece) {
      for (int a = 0; a < 3; ++a) {
        if (d[a] == 0) {
          const bool last = own_hi[a] == static_cast<double>(dims[a] - 1);
          if (o[a] < own_lo[a] || o[a] > own_hi[a] || (o[a] == own_hi[a] && !last)) return {0, 0, 0, 0};
          continue;
        }
        double ta = (own_lo[a] - o[a]) * inv_d[a], tb = (own_hi[a] - o[a]) * inv_d[a];
        if (ta > tb) std::swap(ta, tb);
        p0 = std::max(p0, ta);
        p1 = std::min(p1, tb);
      }
      if (!(p1 > p0)) return {0, 0, 0, 0};
    }
    const auto mine = [&](double t) { return !piece || (t >= p0 && t < p1); };
    ++counts.rays;

    // The jitter's partial step, then the midpoints of N full steps from ts, then the last
    // partial step's midpoint (grid_renderer.cpp): full step k at first + k·delta (index
    // space).
    const double lead = std::min(jitter * step, t1 - t0), ts = t0 + lead;
    const double length = t1 - ts;
    const auto full = static_cast<std::int64_t>(std::floor(length / step));
    const double rest = length - static_cast<double>(full) * step;
    const V4 dir{static_cast<float>(ray.direction[0]), static_cast<float>(ray.direction[1]),
                 static_cast<float>(ray.direction[2]), 0.0f};
    V4 first{0, 0, 0, 0}, delta{0, 0, 0, 0};
    for (int a = 0; a < 3; ++a) {
      first[a] = static_cast<float>(o[a] + (ts + 0.5 * step) * d[a]);
      delta[a] = static_cast<float>(step * d[a]);
    }

    V4 acc{0, 0, 0, 0};
    std::size_t samples = 0, skipped = 0;
    // A partial step of length r at its midpoint t, α corrected for its own length r/Δs₀.
    const auto partial = [&](double t, double r) {
      if (!(r > 1e-6 * step) || !mine(t)) return false;
      const Cell cell = cell_at(V4{static_cast<float>(o[0] + t * d[0]), static_cast<float>(o[1] + t * d[1]),
                                   static_cast<float>(o[2] + t * d[2]), 0.0f});
      if (empty != nullptr && is_empty(cell)) {
        ++skipped;
        return false;
      }
      ++samples;
      const V4 c = sample<kDims, kShade, kValueLane, true>(cell, dir, r / reference);
      if (c[3] > 0) acc += (1.0f - acc[3]) * c;
      return acc[3] >= termination;
    };
    if (partial(t0 + 0.5 * lead, lead)) {
      counts.samples += samples;
      counts.skipped += skipped;
      return {acc[0], acc[1], acc[2], acc[3]};
    }
    std::int64_t k = 0;
    const auto run = [&](std::int64_t end) {
      const std::int64_t from = k;
#if VOLSIG_GRID_AVX2
      const bool stop = avx2 ? composite_avx2<kDims, kShade, kValueLane>(k, end, first, delta, dir, acc)
                             : composite_base<kDims, kShade, kValueLane>(k, end, first, delta, dir, acc);
#else
      const bool stop = composite_base<kDims, kShade, kValueLane>(k, end, first, delta, dir, acc);
#endif
      samples += static_cast<std::size_t>(k - from);
      return stop;
    };
    // The first full step whose midpoint ts + (k + ½)Δs is at or past t.
    const auto first_at = [&](double t) {
      const double f = std::ceil((t - ts) / step - 0.5);
      return f <= 0 ? std::int64_t{0} : f >= static_cast<double>(full) ? full : static_cast<std::int64_t>(f);
    };
    bool done = false;
    // The full steps this trace composites: all of them, or a piece's (the same first_at
    // at both ends of every piece).
    std::int64_t k_end = full;
    if (piece) {
      k = first_at(p0);
      k_end = first_at(p1);
    }
    if (empty == nullptr) {
      done = run(k_end);
    } else {
      // Macro-cells along the ray (a 3D DDA in index space, Amanatides–Woo): the samples of
      // an empty one are skipped, since α = 0 wherever its channel ranges map (a sample
      // rounded across a shared face takes values within float rounding of that face,
      // which classify_empty's one-entry margin covers). The same sample positions as
      // without skipping.
      // A piece walks its own macro-cells, from where its span of the ray begins.
      const double t_start = piece ? std::max(t0, p0) : t0, t_stop = piece ? std::min(t1, p1) : t1;
      std::int64_t m[3], move[3];
      double next[3], span[3];
      for (int a = 0; a < 3; ++a) {
        const double x = std::clamp(o[a] + t_start * d[a], piece ? own_lo[a] : 0.0,
                                    piece ? own_hi[a] : static_cast<double>(dims[a] - 1));
        m[a] = std::clamp(static_cast<std::int64_t>(x) >> kMacroShift, macro_first[a],
                          macro_first[a] + macro_dims[a] - 1);
        move[a] = d[a] > 0 ? 1 : -1;
        if (d[a] == 0) {
          next[a] = span[a] = std::numeric_limits<double>::infinity();
          continue;
        }
        const double bound = static_cast<double>((m[a] + (d[a] > 0 ? 1 : 0)) << kMacroShift);
        next[a] = (bound - o[a]) * inv_d[a];
        span[a] = std::abs(kMacroCells * inv_d[a]);
      }
      while (k < k_end) {
        const int a = next[0] < next[1] ? (next[0] < next[2] ? 0 : 2) : (next[1] < next[2] ? 1 : 2);
        const std::int64_t end = next[a] >= t_stop ? k_end : std::min(k_end, first_at(next[a]));
        const auto cell = static_cast<std::size_t>(
            (m[0] - macro_first[0]) +
            macro_dims[0] * ((m[1] - macro_first[1]) + macro_dims[1] * (m[2] - macro_first[2])));
        if (empty[cell] != 0) {
          if (end > k) ++skipped;
          k = std::max(k, end);
        } else if (run(end)) {
          done = true;
          break;
        }
        if (next[a] >= t_stop) break;
        // Rounding may put the last boundary just before t1: stay in the last macro-cell.
        const std::int64_t to = m[a] + move[a];
        if (to < macro_first[a] || to >= macro_first[a] + macro_dims[a]) {
          next[a] = std::numeric_limits<double>::infinity();
        } else {
          m[a] = to;
          next[a] += span[a];
        }
      }
    }
    // The last partial step.
    if (!done) partial(ts + static_cast<double>(full) * step + 0.5 * rest, rest);
    counts.samples += samples;
    counts.skipped += skipped;
    return {acc[0], acc[1], acc[2], acc[3]};
  }
};

}  // namespace volsig::render::detail
