// SPDX-License-Identifier: MIT
#pragma once
// The per-ray kernel of the tetrahedral ray caster (METHODS.md §8): entry through a
// boundary face (BVH), then tet to tet through face adjacency. In a tet entered through
// face (a, b, c), the exit face is one of the three faces through the apex e, chosen by
// the signs of side(a,e), side(b,e), side(c,e) alone (Marmitt & Slusallek 2006), and the
// exit point's barycentric weights are the sides of the exit face's edges, so the exit t
// and the channels there come out exactly, without planes or divisions by face normals.
// The tet's own orientation and volume never enter: inverted tets walk the same way and a
// flat tet is a segment of length 0. Each segment is integrated in sub-steps no longer
// than Δs, each sampled at its midpoint with the channels linear along the segment and α
// corrected for the sub-step's own length: α' = 1 − (1 − α)^(Δs_i/Δs₀).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "boundary_bvh.hpp"
#include "sampling.hpp"
#include "table_lookup.hpp"

namespace volsig::render::detail {

// A tet's vertices and the tets across its faces (face f is opposite vertex f; −1: none).
struct TetRecord {
  std::uint32_t v[4];
  std::int32_t nb[4];
};

struct WalkCounts {
  std::size_t rays = 0, samples = 0, reentries = 0, degenerate = 0;
};

// Everything the kernel reads, resolved once per render (STYLE.md habit 2).
struct MeshKernel {
  const TetRecord* tets = nullptr;
  const std::vector<Vec3>* points = nullptr;
  const std::uint8_t* flat = nullptr;  // per tet: |volume| ≈ 0 (counted, not special-cased)
  const BoundaryBvh* bvh = nullptr;
  const float* channels = nullptr;  // per vertex: the table axes' channels, then gx, gy, gz
  TableLookup lookup;
  Lighting lighting;
  double step = 1;        // Δs, world units
  double reference = 1;   // Δs₀, world units
  float termination = 0.99f;
  std::size_t max_steps = 0;  // tets visited per ray, all entries together

  template <int kDims, bool kShade>
  std::array<float, 4> trace(const Ray& ray, WalkCounts& counts) const;
};

namespace walk {

// Consecutive steps without progress in t after which the walk gives up on a tet chain
// (a ray running exactly through a vertex shared by many tets) and re-enters through the
// boundary beyond t; walking round an edge takes at most the edge's ring of tets.
constexpr int kMaxStall = 512;
// Re-entries at the same t (faces meeting at a crease the ray passes exactly) before
// the re-entry query demands t to grow.
constexpr int kMaxSameTEntries = 4;

// α' = 1 − (1 − α)^ratio. In double, 1 − α is exact for a float α and the cancellation
// in 1 − exp(·) costs ~1e-16 absolute, so small α keep their precision; glibc's double
// exp and log are much faster than its float log1p and expm1.
inline float corrected(float alpha, double ratio) {
  if (alpha >= 1.0f) return 1.0f;
  return static_cast<float>(1.0 - std::exp(ratio * std::log(1.0 - static_cast<double>(alpha))));
}

template <int kK>
struct Corner {
  RayVertex v;
  float c[kK];
};

}  // namespace walk

template <int kDims, bool kShade>
std::array<float, 4> MeshKernel::trace(const Ray& ray, WalkCounts& counts) const {
  constexpr int kK = kDims + (kShade ? 3 : 0);
  using Corner = walk::Corner<kK>;
  const RayFrame frame{ray.origin, ray.direction};
  Accumulator acc;
  if (!bvh->hits_bounds(frame)) return {0, 0, 0, 0};
  ++counts.rays;

  const std::vector<Vec3>& pts = *points;
  const auto load = [&](std::uint32_t id, Corner& k) {
    k.v = frame.see(id, pts[id]);
    const float* src = channels + static_cast<std::size_t>(id) * kK;
    for (int j = 0; j < kK; ++j) k.c[j] = src[j];
  };
  const double inv_step = 1 / step, inv_reference = 1 / reference;
  // One segment [t0, t1] with channels c0 → c1 (linear): true once the ray is opaque.
  const auto integrate = [&](double t0, const float* c0, double t1, const float* c1) {
    const double length = t1 - t0;
    if (!(length > 0)) return false;
    const double n_real = std::ceil(length * inv_step);
    const int n = n_real < 1 ? 1 : (n_real > 1e6 ? 1000000 : static_cast<int>(n_real));
    const double ratio = length / n * inv_reference;
    const float du = 1.0f / static_cast<float>(n);
    for (int i = 0; i < n; ++i) {
      const float u = (static_cast<float>(i) + 0.5f) * du;
      float c[kK];
      for (int j = 0; j < kK; ++j) c[j] = c0[j] + u * (c1[j] - c0[j]);
      ++counts.samples;
      tf::Rgba rgba = lookup.at<kDims>(c);
      if (!(rgba.a > 0)) continue;
      const float alpha = walk::corrected(rgba.a, ratio);
      if constexpr (kShade)
        rgba = shade(rgba, c[kDims], c[kDims + 1], c[kDims + 2], ray.direction, lighting);
      acc.add(rgba, alpha);
      if (acc.a >= termination) return true;
    }
    return false;
  };

  double t_min = 0;
  std::int64_t skip = -1;
  int same_t_entries = 0;
  double last_entry_t = -INFINITY;
  bool entered = false;
  std::size_t steps = 0;
  BoundaryHit hit;
  // Four corner slots: the entry face's three (fi, in cyclic order with sides ≥ 0) and
  // the apex's; leaving drops one face corner, whose slot takes the next apex.
  Corner slot[4];
  while (steps < max_steps &&
         bvh->first_entry(frame, pts, t_min, same_t_entries >= walk::kMaxSameTEntries, skip, hit)) {
    if (entered) ++counts.reentries;
    entered = true;
    same_t_entries = hit.t == last_entry_t ? same_t_entries + 1 : 0;
    last_entry_t = hit.t;
    skip = hit.face;

    int fi[3] = {0, 1, 2}, free_slot = 3;
    double sd[3] = {hit.side[0], hit.side[1], hit.side[2]};  // side(f0,f1), (f1,f2), (f2,f0)
    for (int k = 0; k < 3; ++k) {
      slot[k].v = hit.v[k];
      const float* src = channels + static_cast<std::size_t>(hit.v[k].id) * kK;
      for (int j = 0; j < kK; ++j) slot[k].c[j] = src[j];
    }
    double t0 = hit.t;
    float c0[kK];
    {
      const double inv = 1 / (sd[0] + sd[1] + sd[2]);
      const double w0 = sd[1] * inv, w1 = sd[2] * inv, w2 = sd[0] * inv;
      for (int j = 0; j < kK; ++j)
        c0[j] = static_cast<float>(w0 * slot[0].c[j] + w1 * slot[1].c[j] + w2 * slot[2].c[j]);
    }
    std::int64_t tet = bvh->face(hit.face).tet;
    int stall = 0;
    while (true) {
      if (++steps > max_steps) break;
      const TetRecord& T = tets[tet];
      if (flat[tet]) ++counts.degenerate;
      const std::uint32_t a = slot[fi[0]].v.id, b = slot[fi[1]].v.id, c = slot[fi[2]].v.id;
      int apex = -1;
      for (int j = 0; j < 4 && apex < 0; ++j)
        if (T.v[j] != a && T.v[j] != b && T.v[j] != c) apex = j;
      if (apex < 0) {  // a tet with a repeated vertex: nothing to walk through
        ++counts.degenerate;
        break;
      }
      Corner& e = slot[free_slot];
      load(T.v[apex], e);
      const double x[3] = {side(frame, slot[fi[0]].v, e.v), side(frame, slot[fi[1]].v, e.v),
                           side(frame, slot[fi[2]].v, e.v)};
      // Exit through (f[k], f[k+1], e) when x[k] ≤ 0 ≤ x[k+1].
      int k = -1;
      for (int i = 0; i < 3 && k < 0; ++i)
        if (x[i] <= 0 && x[(i + 1) % 3] >= 0) k = i;
      if (k < 0) {
        // All three signs equal: impossible in exact arithmetic (the projections of the
        // faces through e cover the entry point), so rounding in a nearly flat tet. Take
        // the face that violates its condition least.
        ++counts.degenerate;
        double best = INFINITY;
        for (int i = 0; i < 3; ++i) {
          const double v = std::max(x[i], 0.0) + std::max(-x[(i + 1) % 3], 0.0);
          if (v < best) best = v, k = i;
        }
      }
      const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
      const int g[3] = {fi[k], fi[k1], free_slot};
      const double gs[3] = {sd[k], std::max(x[k1], 0.0), std::max(-x[k], 0.0)};
      // Exit point weights: each corner's is the side of the opposite edge.
      const double sum = gs[0] + gs[1] + gs[2];
      double t1 = t0;
      float c1[kK];
      if (sum > 0) {
        const double inv = 1 / sum;
        const double w0 = gs[1] * inv, w1 = gs[2] * inv, w2 = gs[0] * inv;
        const Corner &g0 = slot[g[0]], &g1 = slot[g[1]], &g2 = slot[g[2]];
        t1 = std::max(t0, w0 * g0.v.s + w1 * g1.v.s + w2 * g2.v.s);
        for (int j = 0; j < kK; ++j)
          c1[j] = static_cast<float>(w0 * g0.c[j] + w1 * g1.c[j] + w2 * g2.c[j]);
      } else {
        std::copy(c0, c0 + kK, c1);
      }
      const bool opaque = integrate(t0, c0, t1, c1);
      stall = t1 > t0 ? 0 : stall + 1;
      // The neighbour across the exit face: the face opposite the dropped corner.
      const std::uint32_t dropped = slot[fi[k2]].v.id;
      int opposite = 0;
      while (opposite < 3 && T.v[opposite] != dropped) ++opposite;
      const std::int32_t next = T.nb[opposite];
      free_slot = fi[k2];
      for (int i = 0; i < 3; ++i) fi[i] = g[i], sd[i] = gs[i];
      t0 = t1;
      std::copy(c1, c1 + kK, c0);
      if (opaque) return {acc.r, acc.g, acc.b, acc.a};
      if (next < 0) break;  // left the mesh: look for the next boundary face
      if (stall > walk::kMaxStall) {
        ++counts.degenerate;
        break;
      }
      tet = next;
    }
    t_min = t0;
  }
  return {acc.r, acc.g, acc.b, acc.a};
}

}  // namespace volsig::render::detail
