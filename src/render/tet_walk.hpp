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
  std::size_t rays = 0, samples = 0, reentries = 0, degenerate = 0, steps = 0;  // I-TEMP steps
};

// Everything the kernel reads, resolved once per render (STYLE.md habit 2).
// Per tet, what the walk must know beyond its record.
enum TetKind : std::uint8_t {
  kRegular = 0,
  kFlat = 1,      // |volume| ≈ 0: counted in RenderStats::degenerate, walked like any other
  kRepeated = 2,  // a vertex appears twice: no apex to walk to, the walk stops there
};

struct MeshKernel {
  const TetRecord* tets = nullptr;
  const std::vector<Vec3>* points = nullptr;
  const std::uint8_t* kind = nullptr;  // per tet: TetKind
  const BoundaryBvh* bvh = nullptr;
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
inline float corrected(float alpha, double ratio) {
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

inline int exit_face(const double x[3]) {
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

// One ray's walk as a resumable state machine: advance() does one boundary query or one
// tet and returns. A walk step is a chain of dependent loads and arithmetic (tet → apex →
// sides → exit face → neighbour) that leaves most of the core idle, so trace_pixels
// below interleaves the steps of several independent rays; each ray's arithmetic is the
// same as alone, so the image does not depend on how rays are grouped.
template <int kDims, bool kShade>
class RayWalk {
 public:
  static constexpr int kK = kDims + (kShade ? 3 : 0);

  // False when the ray misses the mesh's box: nothing to walk, transparent.
  bool start(const MeshKernel& k, const Ray& ray) {
    frame_ = RayFrame(ray.origin, ray.direction);
    acc_ = Accumulator{};
    inside_ = entered_ = false;
    t_min_ = 0;
    skip_ = -1;
    same_t_entries_ = 0;
    last_entry_t_ = -INFINITY;
    steps_ = 0;
    if (!k.bvh->hits_bounds(frame_)) return false;
    ++counts.rays;
    return true;
  }
  // One step; false once the ray is finished (opaque, out of boundary faces, or out of
  // steps).
  bool advance(const MeshKernel& k) { return inside_ ? walk_tet(k) : enter(k); }
  std::array<float, 4> colour() const { return {acc_.r, acc_.g, acc_.b, acc_.a}; }

  WalkCounts counts;

 private:
  using Corner = walk::Corner<kK>;

  void load(const MeshKernel& k, std::uint32_t id, Corner& c) const {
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
    if (entered_) ++counts.reentries;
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
    ++counts.steps;  // I-TEMP
    const TetRecord& T = k.tets[tet_];
    if (k.kind[tet_] != kRegular) [[unlikely]] {
      ++counts.degenerate;
      if (k.kind[tet_] == kRepeated) return leave();  // nothing to walk through
    }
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
    if (next < 0) return leave();  // left the mesh: look for the next boundary face
    if (stall_ > walk::kMaxStall) [[unlikely]] {
      ++counts.degenerate;
      return leave();
    }
    tet_ = next;
    return true;
  }

  // The segment [t0, t1] with channels c0_ → c1 (linear), in sub-steps no longer than Δs,
  // each sampled at its midpoint; true once the ray is opaque.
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
      const float u = (static_cast<float>(i) + 0.5f) * du;
      float c[kK];
      for (int j = 0; j < kK; ++j) c[j] = c0_[j] + u * (c1[j] - c0_[j]);
      ++counts.samples;
      tf::Rgba rgba = k.lookup.at<kDims>(c);
      if (!(rgba.a > 0)) continue;
      const float alpha = walk::corrected(rgba.a, ratio);
      if constexpr (kShade)
        rgba = shade(rgba, c[kDims], c[kDims + 1], c[kDims + 2], frame_.dir, k.lighting);
      acc_.add(rgba, alpha);
      if (acc_.a >= k.termination) return true;
    }
    return false;
  }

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

// Rays per thread walked in lockstep (see RayWalk); a finished lane takes the next pixel.
inline constexpr int kLanes = 2;

// Traces pixels[i] = (x, y) into out[i] (premultiplied RGBA), kLanes rays at a time.
template <int kDims, bool kShade, class RayOf>
void trace_pixels(const MeshKernel& k, const RayOf& ray_of, const std::array<int, 2>* pixels, int n,
                  std::array<float, 4>* out, WalkCounts& counts) {
  RayWalk<kDims, kShade> lane[kLanes];
  int who[kLanes];
  int next = 0, active = 0;
  const auto refill = [&](int l) {
    while (next < n) {
      const int i = next++;
      if (lane[l].start(k, ray_of(pixels[i][0], pixels[i][1]))) {
        who[l] = i;
        return true;
      }
      out[i] = {0, 0, 0, 0};
    }
    who[l] = -1;
    return false;
  };
  for (int l = 0; l < kLanes; ++l) active += refill(l) ? 1 : 0;
  while (active > 0)
    for (int l = 0; l < kLanes; ++l) {
      if (who[l] < 0 || lane[l].advance(k)) continue;
      out[who[l]] = lane[l].colour();
      if (!refill(l)) --active;
    }
  for (const auto& w : lane) {
    counts.rays += w.counts.rays;
    counts.samples += w.counts.samples;
    counts.reentries += w.counts.reentries;
    counts.degenerate += w.counts.degenerate;
    counts.steps += w.counts.steps;  // I-TEMP
  }
}

}  // namespace volsig::render::detail
