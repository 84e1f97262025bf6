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

// Everything the kernel reads, resolved once per render.
// Per tet, what the walk must know beyond its record.
enum TetKind : std::uint8_t {
  kRegular = 0,
  kFlat = 1,      // |volume| ≈ 0: counted in RenderStats::degenerate, walked like any other
  kRepeated = 2,  // a vertex appears twice: no apex to walk to, the walk stops there
  kEmpty = 4,     // flag, per render: adds nothing under the table (mesh_skip.hpp)
};

struct MeshKernel {
  const TetRecord* tets = nullptr;
  const std::vector<Vec3>* points = nullptr;
  const std::uint8_t* kind = nullptr;  // per tet: TetKind
  const BoundaryBvh* bvh = nullptr;       // where rays enter: the mesh's or the skip region's
  const BoundaryBvh* mesh_bvh = nullptr;  // the mesh's (RenderStats::rays)
  const float* channels = nullptr;  // per vertex: the table axes' channels, then gx, gy, gz
  TableLookup lookup;
  Lighting lighting;
  double step = 1;        // Δs, world units
  double reference = 1;   // Δs₀, world units
  float termination = 0.99f;
  std::size_t max_steps = 0;  // tets visited per ray, all entries together
};

namespace walk {

// Consecutive steps without progress in t after which the walk gives up on a tet chain
// (a ray running exactly through a vertex shared by many tets) and re-enters through the
// boundary beyond t; walking round an edge takes at most the edge's ring of tets.
constexpr int kMaxStall = 512;
// Re-entries at the same t (faces meeting at a crease the ray passes exactly) before
// the re-entry query demands t to grow.
constexpr int kMaxSameTEntries = 4;

// α' = 1 − (1 − α)^ratio = −expm1(ratio · ln(1 − α)), in double without libm for the
// usual case (α < ¼, α' < 0.12: segments no longer than Δs of a TF that is not nearly
// opaque per Δs₀): ln(1 − α) = −2 atanh(s) with s = α/(2 − α) ≤ 1/7, whose series to s⁹
// leaves < 4e-10 relative, and −expm1(x) by Taylor to x⁶ for x > −⅛, < 1e-9 relative.
// No cancellation for small α (the old 1 − exp(log(·)) lost everything below 1e-16), so
// the result is within float rounding of the exact value; glibc's exp/log per sample were
// 20 % of the walk.
[[gnu::always_inline]] inline float corrected(float alpha, double ratio) {
  if (alpha >= 1.0f) return 1.0f;
  const double a = alpha;
  double x;  // ratio · ln(1 − α) ≤ 0
  if (a < 0.25) {
    const double s = a / (2 - a), s2 = s * s;
    x = -2 * ratio * s * (1 + s2 * (1.0 / 3 + s2 * (1.0 / 5 + s2 * (1.0 / 7 + s2 * (1.0 / 9)))));
  } else {
    x = ratio * std::log(1 - a);
  }
  if (x > -0.125)
    return static_cast<float>(
        -x * (1 + x * (1.0 / 2 + x * (1.0 / 6 + x * (1.0 / 24 + x * (1.0 / 120 + x * (1.0 / 720)))))));
  return static_cast<float>(1 - std::exp(x));
}

// The exit face from the signs of the apex sides x[i] = side(f_i, e): the first k with
// x[k] ≤ 0 ≤ x[k+1], indexed by (x > 0) bits 0–2 and (x < 0) bits 3–5; −1 when no face
// qualifies (all signs equal). A table rather than a loop: the signs are a coin toss per
// step, so branching on them mispredicts.
struct ExitTable {
  std::int8_t k[64];
  constexpr ExitTable() : k{} {
    for (int m = 0; m < 64; ++m) {
      k[m] = -1;
      for (int i = 2; i >= 0; --i) {
        const int j = (i + 1) % 3;
        const bool not_positive = ((m >> i) & 1) == 0, not_negative = ((m >> (3 + j)) & 1) == 0;
        if (not_positive && not_negative) k[m] = static_cast<std::int8_t>(i);
      }
    }
  }
};
inline constexpr ExitTable kExit{};

[[gnu::always_inline]] inline int exit_face(const double x[3]) {
  const int m = (x[0] > 0) | (x[1] > 0) << 1 | (x[2] > 0) << 2 | (x[0] < 0) << 3 | (x[1] < 0) << 4 |
                (x[2] < 0) << 5;
  return kExit.k[m];
}

template <int kK>
struct Corner {
  RayVertex v;
  float c[kK];
};

}  // namespace walk

// One ray's walk: advance() does one boundary query or one tet step. A step is a chain of
// dependent loads and arithmetic (tet → apex → sides → exit face → neighbour); the
// samples it takes are queued and classified and composited in batches (flush), so their
// lookups and opacity corrections overlap each other instead of lengthening that chain.
template <int kDims, bool kShade>
class RayWalk {
 public:
  static constexpr int kK = kDims + (kShade ? 3 : 0);

  // False when the ray misses the mesh's box: nothing to walk, transparent.
  bool start(const MeshKernel& k, const Ray& ray) {
    frame_ = RayFrame(ray.origin, ray.direction);
    acc_ = Accumulator{};
    queued_ = 0;
    inside_ = entered_ = false;
    t_min_ = 0;
    skip_ = -1;
    same_t_entries_ = 0;
    last_entry_t_ = -INFINITY;
    steps_ = 0;
    if (!k.mesh_bvh->hits_bounds(frame_)) return false;
    ++counts.rays;
    return k.bvh == k.mesh_bvh || k.bvh->hits_bounds(frame_);
  }
  // One step; false once the ray is finished (opaque, out of boundary faces, or out of
  // steps).
  bool advance(const MeshKernel& k) {
    if (inside_ ? walk_tet(k) : enter(k)) return true;
    flush(k);  // finished: composite what is still queued
    return false;
  }
  std::array<float, 4> colour() const { return {acc_.r, acc_.g, acc_.b, acc_.a}; }

  WalkCounts counts;

 private:
  using Corner = walk::Corner<kK>;

  [[gnu::always_inline]] void load(const MeshKernel& k, std::uint32_t id, Corner& c) const {
    c.v = frame_.see(id, (*k.points)[id]);
    const float* src = k.channels + static_cast<std::size_t>(id) * kK;
    for (int j = 0; j < kK; ++j) c.c[j] = src[j];
  }

  // The next boundary face along the ray (METHODS.md §8: non-convex and disconnected
  // meshes are re-entered); false when there is none.
  bool enter(const MeshKernel& k) {
    BoundaryHit hit;
    if (steps_ >= k.max_steps ||
        !k.bvh->first_entry(frame_, *k.points, t_min_, same_t_entries_ >= walk::kMaxSameTEntries, skip_, hit))
      return false;
    // Re-entries through the mesh's own boundary, not through the skipped region's.
    if (entered_ && k.bvh->face(hit.face).outer) ++counts.reentries;
    entered_ = true;
    same_t_entries_ = hit.t == last_entry_t_ ? same_t_entries_ + 1 : 0;
    last_entry_t_ = hit.t;
    skip_ = hit.face;
    // Four corner slots: the entry face's three (fi, in cyclic order with sides ≥ 0) and
    // the apex's; leaving drops one face corner, whose slot takes the next apex.
    fi_[0] = 0, fi_[1] = 1, fi_[2] = 2, free_slot_ = 3;
    for (int i = 0; i < 3; ++i) sd_[i] = hit.side[i];  // side(f0,f1), (f1,f2), (f2,f0)
    for (int i = 0; i < 3; ++i) {
      slot_[i].v = hit.v[i];
      const float* src = k.channels + static_cast<std::size_t>(hit.v[i].id) * kK;
      for (int j = 0; j < kK; ++j) slot_[i].c[j] = src[j];
    }
    t0_ = hit.t;
    const double inv = 1 / (sd_[0] + sd_[1] + sd_[2]);
    const double w0 = sd_[1] * inv, w1 = sd_[2] * inv, w2 = sd_[0] * inv;
    for (int j = 0; j < kK; ++j)
      c0_[j] = static_cast<float>(w0 * slot_[0].c[j] + w1 * slot_[1].c[j] + w2 * slot_[2].c[j]);
    tet_ = k.bvh->face(hit.face).tet;
    stall_ = 0;
    inside_ = true;
    return true;
  }

  // Leaves the mesh at t0: the next advance() looks for the next boundary face.
  bool leave() {
    t_min_ = t0_;
    inside_ = false;
    return true;
  }

  // Crosses tet_ from its entry face to its exit face and integrates the segment.
  bool walk_tet(const MeshKernel& k) {
    if (++steps_ > k.max_steps) return leave();  // enter() then stops the ray
    const TetRecord& T = k.tets[tet_];
    if (k.kind[tet_] != kRegular) [[unlikely]] {
      ++counts.degenerate;
      if (k.kind[tet_] == kRepeated) return leave();  // nothing to walk through
    }
    // The walk is a chain of dependent loads (tet → apex → neighbour): fetch the records of
    // the tets across all faces now, while this step's arithmetic runs (one is the tet we
    // came from, one the next).
    for (int f = 0; f < 4; ++f) __builtin_prefetch(k.tets + (T.nb[f] < 0 ? 0 : T.nb[f]));
    int fi[3] = {fi_[0], fi_[1], fi_[2]};
    const int free_slot = free_slot_;
    const std::uint32_t a = slot_[fi[0]].v.id, b = slot_[fi[1]].v.id, c = slot_[fi[2]].v.id;
    // The entry face's vertices are three of the tet's four distinct ones (the face is
    // shared by construction), so the apex is what XOR leaves of the four.
    const std::uint32_t apex = T.v[0] ^ T.v[1] ^ T.v[2] ^ T.v[3] ^ a ^ b ^ c;
    Corner& e = slot_[free_slot];
    load(k, apex, e);
    const double x[3] = {side(frame_, slot_[fi[0]].v, e.v), side(frame_, slot_[fi[1]].v, e.v),
                         side(frame_, slot_[fi[2]].v, e.v)};
    // Exit through (f[k], f[k+1], e) when x[k] ≤ 0 ≤ x[k+1].
    int q = walk::exit_face(x);
    if (q < 0) [[unlikely]] {
      // All three signs equal: impossible in exact arithmetic (the projections of the
      // faces through e cover the entry point), so rounding in a nearly flat tet. Take
      // the face that violates its condition least.
      ++counts.degenerate;
      double best = INFINITY;
      for (int i = 0; i < 3; ++i) {
        const double v = std::max(x[i], 0.0) + std::max(-x[(i + 1) % 3], 0.0);
        if (v < best) best = v, q = i;
      }
    }
    const int q1 = (q + 1) % 3, q2 = (q + 2) % 3;
    const int g[3] = {fi[q], fi[q1], free_slot};
    const double gs[3] = {sd_[q], std::max(x[q1], 0.0), std::max(-x[q], 0.0)};
    // Exit point weights: each corner's is the side of the opposite edge.
    const double sum = gs[0] + gs[1] + gs[2];
    const double t0 = t0_;
    double t1 = t0;
    float c1[kK];
    if (sum > 0) [[likely]] {
      const double inv = 1 / sum;
      const double w0 = gs[1] * inv, w1 = gs[2] * inv, w2 = gs[0] * inv;
      const Corner &g0 = slot_[g[0]], &g1 = slot_[g[1]], &g2 = slot_[g[2]];
      t1 = std::max(t0, w0 * g0.v.s + w1 * g1.v.s + w2 * g2.v.s);
      for (int j = 0; j < kK; ++j) c1[j] = static_cast<float>(w0 * g0.c[j] + w1 * g1.c[j] + w2 * g2.c[j]);
    } else {
      std::copy(c0_, c0_ + kK, c1);
    }
    const bool opaque = integrate(k, t0, t1, c1);
    stall_ = t1 > t0 ? 0 : stall_ + 1;
    // The neighbour across the exit face: the face opposite the dropped corner.
    const std::uint32_t dropped = slot_[fi[q2]].v.id;
    const int opposite = (T.v[1] == dropped) | (T.v[2] == dropped) << 1 | (T.v[3] == dropped) * 3;
    const std::int32_t next = T.nb[opposite];
    free_slot_ = fi[q2];
    for (int i = 0; i < 3; ++i) fi_[i] = g[i], sd_[i] = gs[i];
    t0_ = t1;
    std::copy(c1, c1 + kK, c0_);
    if (opaque) return false;
    // Left the mesh, or the region worth walking: look for the next boundary face.
    if (next < 0 || (k.kind[next] & kEmpty)) return leave();
    if (stall_ > walk::kMaxStall) [[unlikely]] {
      ++counts.degenerate;
      return leave();
    }
    tet_ = next;
    return true;
  }

  // The segment [t0, t1] with channels c0_ → c1 (linear), in sub-steps no longer than Δs,
  // each sampled at its midpoint, queued for flush(); true once the ray is opaque.
  bool integrate(const MeshKernel& k, double t0, double t1, const float* c1) {
    const double length = t1 - t0;
    if (!(length > 0)) return false;
    const double inv_reference = 1 / k.reference;
    int n = 1;
    if (length > k.step) [[unlikely]] {  // most segments take one sample
      const double n_real = std::ceil(length / k.step);
      n = n_real > 1e6 ? 1000000 : static_cast<int>(n_real);
    }
    const double ratio = (n == 1 ? length : length / n) * inv_reference;
    const float du = 1.0f / static_cast<float>(n);
    for (int i = 0; i < n; ++i) {
      if (queued_ == kQueue && flush(k)) return true;
      const float u = (static_cast<float>(i) + 0.5f) * du;
      Sample& q = queue_[queued_++];
      for (int j = 0; j < kK; ++j) q.c[j] = c0_[j] + u * (c1[j] - c0_[j]);
      q.ratio = ratio;
    }
    return false;
  }

  // Classifies and composites the queued samples in order; true once the ray is opaque
  // (the rest of the queue is dropped, so the ray stops at the same sample as one that
  // composited each sample as it was taken). Classification first, for all samples: the
  // lookup and the opacity correction of different samples are independent, so they
  // overlap instead of forming one long chain per tet with the walk.
  bool flush(const MeshKernel& k) {
    tf::Rgba rgba[kQueue];
    float alpha[kQueue];
    const int n = queued_;
    queued_ = 0;
    for (int i = 0; i < n; ++i) {
      const Sample& q = queue_[i];
      rgba[i] = k.lookup.at<kDims>(q.c);
      alpha[i] = rgba[i].a > 0 ? walk::corrected(rgba[i].a, q.ratio) : 0.0f;
      if constexpr (kShade)
        rgba[i] = shade(rgba[i], q.c[kDims], q.c[kDims + 1], q.c[kDims + 2], frame_.dir, k.lighting);
    }
    for (int i = 0; i < n; ++i) {
      ++counts.samples;
      if (!(alpha[i] > 0)) continue;
      acc_.add(rgba[i], alpha[i]);
      if (acc_.a >= k.termination) return true;
    }
    return false;
  }

  // Samples taken but not yet composited (flush()).
  static constexpr int kQueue = 16;
  struct Sample {
    float c[kK];
    double ratio;  // sub-step length / Δs₀
  };
  Sample queue_[kQueue];
  int queued_ = 0;

  RayFrame frame_;
  Accumulator acc_;
  bool inside_ = false, entered_ = false;
  double t_min_ = 0, last_entry_t_ = 0;
  std::int64_t skip_ = -1, tet_ = 0;
  int same_t_entries_ = 0, stall_ = 0;
  std::size_t steps_ = 0;
  Corner slot_[4];
  int fi_[3] = {0, 1, 2}, free_slot_ = 3;
  double sd_[3]{};
  double t0_ = 0;
  float c0_[kK]{};
};

// Traces pixels[i] = (x, y) into out[i] (premultiplied RGBA), one ray after another.
// (Walking several rays in lockstep, to overlap their dependent loads, measured slower:
// their states no longer fit the registers and the core's window.)
template <int kDims, bool kShade, class RayOf>
void trace_pixels(const MeshKernel& k, const RayOf& ray_of, const std::array<int, 2>* pixels, int n,
                  std::array<float, 4>* out, WalkCounts& counts) {
  RayWalk<kDims, kShade> walk;
  for (int i = 0; i < n; ++i) {
    out[i] = {0, 0, 0, 0};
    if (!walk.start(k, ray_of(pixels[i][0], pixels[i][1]))) continue;
    while (walk.advance(k)) {
    }
    out[i] = walk.colour();
  }
  counts.rays += walk.counts.rays;
  counts.samples += walk.counts.samples;
  counts.reentries += walk.counts.reentries;
  counts.degenerate += walk.counts.degenerate;
}

}  // namespace volsig::render::detail
