// SPDX-License-Identifier: MIT
// The fused histogram's background bookkeeping (fused_background.hpp): value ranges, the
// constant stretches at the ends of each row, and which nodes of a row skip the stencil.
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <utility>

#include "fused_background.hpp"

namespace volsig::deriv::detail {

// GCC does not vectorise a float min reduction without -ffast-math, so the unmasked loop
// is written with SSE2 (every x86-64); |x| ≤ FLT_MAX is the finiteness test.
void Range::add(const float* x, const std::uint8_t* m, std::int64_t n) {
  constexpr float kBig = std::numeric_limits<float>::max(),
                  kInf = std::numeric_limits<float>::infinity();
  std::int64_t i = 0;
#ifdef __SSE2__
  if (m == nullptr && n >= 4) {
    const __m128 big = _mm_set1_ps(kBig), inf = _mm_set1_ps(kInf), ninf = _mm_set1_ps(-kInf);
    const __m128 abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
    __m128 a = inf, b = ninf;
    for (; i + 4 <= n; i += 4) {
      const __m128 v = _mm_loadu_ps(x + i);
      const __m128 ok = _mm_cmple_ps(_mm_and_ps(v, abs_mask), big);  // finite (false for NaN)
      a = _mm_min_ps(a, _mm_or_ps(_mm_and_ps(ok, v), _mm_andnot_ps(ok, inf)));
      b = _mm_max_ps(b, _mm_or_ps(_mm_and_ps(ok, v), _mm_andnot_ps(ok, ninf)));
    }
    alignas(16) float la[4], lb[4];
    _mm_store_ps(la, a);
    _mm_store_ps(lb, b);
    for (int l = 0; l < 4; ++l) lo = std::min(lo, la[l]), hi = std::max(hi, lb[l]);
  }
#endif
  for (; i < n; ++i)
    if (std::abs(x[i]) <= kBig && (m == nullptr || m[i] == 0))
      lo = std::min(lo, x[i]), hi = std::max(hi, x[i]);
}

void Range::merge(const Range& o) { lo = std::min(lo, o.lo), hi = std::max(hi, o.hi); }

hist::Axis Range::axis(Quantity quantity, int bins) const {
  const float ends[2] = {lo <= hi ? lo : 0.0f, lo <= hi ? hi : 0.0f};
  return hist::make_axis(quantity, bins, {}, ends);
}

namespace {

// Length of the prefix of f[0..n) equal to c, four at a time where SSE2 is there.
std::int64_t equal_prefix(const float* f, std::int64_t n, float c) {
  std::int64_t a = 0;
#ifdef __SSE2__
  const __m128 cv = _mm_set1_ps(c);
  while (a + 4 <= n && _mm_movemask_ps(_mm_cmpeq_ps(_mm_loadu_ps(f + a), cv)) == 0xF) a += 4;
#endif
  while (a < n && f[a] == c) ++a;  // NaN never equals: never constant
  return a;
}

std::int64_t equal_suffix(const float* f, std::int64_t n, float c) {
  std::int64_t b = n;
#ifdef __SSE2__
  const __m128 cv = _mm_set1_ps(c);
  while (b >= 4 && _mm_movemask_ps(_mm_cmpeq_ps(_mm_loadu_ps(f + b - 4), cv)) == 0xF) b -= 4;
#endif
  while (b > 0 && f[b - 1] == c) --b;
  return n - b;
}

}  // namespace

RowEnds row_ends(const float* f, std::int64_t nx) {
  return {f[0], f[nx - 1], static_cast<std::int32_t>(equal_prefix(f, nx, f[0])),
          static_cast<std::int32_t>(nx - 1 - equal_suffix(f, nx, f[nx - 1]))};
}

Split split(const GridView& v, const EndsView& e, std::int64_t j, std::int64_t k) {
  const RowEnds& c = e.at(j, k);
  std::int64_t min_a = v.nx, max_b = -1;
  bool same_left = std::isfinite(c.left), same_right = std::isfinite(c.right);
  for (int dk = -1; dk <= 1; ++dk)
    for (int dj = -1; dj <= 1; ++dj) {
      const RowEnds& n = e.at(std::clamp<std::int64_t>(j + dj, 0, v.ny - 1),
                              std::clamp<std::int64_t>(k + dk, 0, v.nz - 1));
      same_left = same_left && n.left == c.left;
      same_right = same_right && n.right == c.right;
      min_a = std::min<std::int64_t>(min_a, n.a);
      max_b = std::max<std::int64_t>(max_b, n.b);
    }
  // Node i's x-neighbourhood is [i−1, i+1]: constant on the left while i + 1 < min_a.
  const std::int64_t lo = same_left ? std::clamp<std::int64_t>(min_a - 1, 0, v.nx) : 0;
  const std::int64_t hi = same_right ? std::clamp<std::int64_t>(max_b + 2, 0, v.nx) : v.nx;
  return {lo, std::max(lo, hi), c.left, c.right};
}

Background::Background(const GridView& v, const std::uint8_t* mask, bool want_range, const Region& region)
    : v_(v), mask_(mask), region_(region), want_range_(want_range), ends_(static_cast<std::size_t>(v.ny * v.nz)) {}

void Background::record(std::int64_t k0, std::int64_t k1, Range& range) {
  const std::int64_t i0 = region_.lo[0], n = region_.hi[0] - region_.lo[0];
  for (std::int64_t k = k0; k < k1; ++k)
    for (std::int64_t j = 0; j < v_.ny; ++j) {
      const std::size_t r = static_cast<std::size_t>(j + v_.ny * k);
      ends_[r] = row_ends(v_.row(j, k), v_.nx);
      if (want_range_ && region_.row(j, k))
        range.add(v_.row(j, k) + i0, mask_ == nullptr ? nullptr : mask_ + r * v_.nx + i0, n);
    }
}

void Background::finish(const tbb::enumerable_thread_specific<Range>& parts) {
  for (const auto& p : parts) values_.merge(p);
  ready_ = true;
}

// The pass of its own, for when no stencil pass precedes the one that needs the range.
void Background::fill() {
  tbb::enumerable_thread_specific<Range> parts;
  detail::for_each_slice(v_.nz, [&](std::int64_t k) { record(k, k + 1, parts.local()); });
  finish(parts);
}

}  // namespace volsig::deriv::detail
