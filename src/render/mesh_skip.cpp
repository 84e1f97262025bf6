// SPDX-License-Identifier: MIT
// Empty-space skipping for the tetrahedral caster (mesh_skip.hpp, METHODS.md §8).
#include "mesh_skip.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace volsig::render::detail {

namespace {

// Counts of table entries with α > 0 in every box [0, i] × [0, j] × [0, k] (a summed-area
// table), so "any entry with α > 0 in a box" costs 8 reads whatever the box.
class Occupancy {
 public:
  Occupancy(const tf::Table& t, int dims) {
    for (int a = 0; a < 3; ++a) n_[a] = a < dims ? t.size(a) : 1;
    sum_.assign(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2], 0);
    for (int k = 0; k < n_[2]; ++k)
      for (int j = 0; j < n_[1]; ++j)
        for (int i = 0; i < n_[0]; ++i) {
          const std::size_t at = index(i, j, k);
          std::int64_t v = t.rgba[at].a > 0 ? 1 : 0;
          v += get(i - 1, j, k) + get(i, j - 1, k) + get(i, j, k - 1) - get(i - 1, j - 1, k) -
               get(i - 1, j, k - 1) - get(i, j - 1, k - 1) + get(i - 1, j - 1, k - 1);
          sum_[at] = v;
        }
  }
  int size(int a) const { return n_[a]; }
  // Whether any entry in [lo, hi] (inclusive, clamped to the table) has α > 0.
  bool any(std::array<int, 3> lo, std::array<int, 3> hi) const {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::clamp(lo[a], 0, n_[a] - 1);
      hi[a] = std::clamp(hi[a], 0, n_[a] - 1);
    }
    const int i0 = lo[0] - 1, j0 = lo[1] - 1, k0 = lo[2] - 1, i1 = hi[0], j1 = hi[1], k1 = hi[2];
    const std::int64_t c = get(i1, j1, k1) - get(i0, j1, k1) - get(i1, j0, k1) - get(i1, j1, k0) +
                           get(i0, j0, k1) + get(i0, j1, k0) + get(i1, j0, k0) - get(i0, j0, k0);
    return c > 0;
  }

 private:
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(n_[0]) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(n_[1]) * static_cast<std::size_t>(k));
  }
  std::int64_t get(int i, int j, int k) const { return i < 0 || j < 0 || k < 0 ? 0 : sum_[index(i, j, k)]; }
  int n_[3]{1, 1, 1};
  std::vector<std::int64_t> sum_;
};

// Skipping is worth it below this share of non-empty tets.
constexpr double kMaxActiveShare = 0.9;
// … and while the region's boundary has fewer faces than this share of the tets.
constexpr double kMaxFaceShare = 0.25;
// Tets per chunk of the parallel loops: fixed, so the face order (and the BVH, and which
// face wins a tie) does not depend on the thread count.
constexpr std::size_t kChunk = 1 << 14;

}  // namespace

BoundaryFace inward_face(const std::vector<Vec3>& points, const TetRecord& t, std::uint32_t tet, int f) {
  BoundaryFace face{};
  int m = 0;
  for (int i = 0; i < 4; ++i)
    if (i != f) face.v[m++] = t.v[i];
  face.tet = tet;
  const Vec3 &a = points[face.v[0]], &b = points[face.v[1]], &c = points[face.v[2]], &p = points[t.v[f]];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
  if (n[0] * (p[0] - a[0]) + n[1] * (p[1] - a[1]) + n[2] * (p[2] - a[2]) < 0) std::swap(face.v[1], face.v[2]);
  return face;
}

SkipRegion skip_region(const std::vector<Vec3>& points, const std::vector<TetRecord>& tets,
                       const std::vector<std::uint8_t>& kind, const TableLookup& lookup,
                       const tf::Table& table, int dims, const float* packed, int stride) {
  SkipRegion out;
  const std::size_t nt = tets.size();
  out.kind.resize(nt);
  const Occupancy occ(table, dims);
  const std::size_t chunks = (nt + kChunk - 1) / kChunk;
  std::vector<std::size_t> active(chunks, 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t c = r.begin(); c != r.end(); ++c)
      for (std::size_t t = c * kChunk; t < std::min(nt, (c + 1) * kChunk); ++t) {
        std::array<int, 3> lo{0, 0, 0}, hi{0, 0, 0};
        for (int a = 0; a < dims; ++a) {
          float fmin = INFINITY, fmax = -INFINITY;
          for (std::uint32_t v : tets[t].v) {
            const float f = lookup.coordinate(a, packed[static_cast<std::size_t>(v) * static_cast<std::size_t>(stride) + static_cast<std::size_t>(a)]);
            fmin = std::min(fmin, f);
            fmax = std::max(fmax, f);
          }
          // A sample at coordinate f reads entries ⌊f⌋ and ⌊f⌋ + 1; one more on each side
          // covers the rounding of the interpolated channels.
          lo[a] = static_cast<int>(fmin) - 1;
          hi[a] = static_cast<int>(fmax) + 2;
        }
        const bool empty = !occ.any(lo, hi);
        out.kind[t] = static_cast<std::uint8_t>(kind[t] | (empty ? kEmpty : 0));
        active[c] += empty ? 0 : 1;
      }
  });
  std::size_t n_active = 0;
  for (std::size_t a : active) n_active += a;
  if (static_cast<double>(n_active) > kMaxActiveShare * static_cast<double>(nt)) {
    out.all = true;
    return out;
  }
  std::vector<std::vector<BoundaryFace>> faces(chunks);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t c = r.begin(); c != r.end(); ++c)
      for (std::size_t t = c * kChunk; t < std::min(nt, (c + 1) * kChunk); ++t) {
        if (out.kind[t] & kEmpty) continue;
        for (int f = 0; f < 4; ++f) {
          const std::int32_t nb = tets[t].nb[f];
          if (nb >= 0 && !(out.kind[static_cast<std::size_t>(nb)] & kEmpty)) continue;
          faces[c].push_back(inward_face(points, tets[t], static_cast<std::uint32_t>(t), f));
          faces[c].back().outer = nb < 0;
        }
      }
  });
  std::size_t n_faces = 0;
  for (const auto& f : faces) n_faces += f.size();
  if (static_cast<double>(n_faces) > kMaxFaceShare * static_cast<double>(nt)) {
    out.all = true;
    return out;
  }
  std::vector<BoundaryFace> all_faces;
  all_faces.reserve(n_faces);
  for (const auto& f : faces) all_faces.insert(all_faces.end(), f.begin(), f.end());
  out.bvh = BoundaryBvh(points, std::move(all_faces));
  return out;
}

}  // namespace volsig::render::detail
