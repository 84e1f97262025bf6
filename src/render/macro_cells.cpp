// SPDX-License-Identifier: MIT
// Macro-cells for empty-space skipping (macro_cells.hpp, METHODS.md §8).
#include "macro_cells.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace volsig::render::detail {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Where the channels' nodes lie: the whole grid's dims, and the box of it they hold.
struct NodeBox {
  Index3 whole, lo, dims;
};

// Min/max of one channel over the nodes of every macro-cell in z-slab kz (within the box).
void reduce_slab(const NodeBox& n, const MacroGrid& m, const FloatBuffer& v,
                 std::int64_t kz, std::vector<float>& lo, std::vector<float>& hi) {
  std::array<std::int64_t, 3> from{}, to{};
  const auto range = [&](int a, std::int64_t cell) {
    const std::int64_t first = (m.first[a] + cell) << kMacroShift;
    from[a] = std::max(first, n.lo[a]) - n.lo[a];
    to[a] = std::min({first + kMacroCells, n.whole[a] - 1, n.lo[a] + n.dims[a] - 1}) - n.lo[a];
  };
  range(2, kz);
  for (std::int64_t jy = 0; jy < m.dims[1]; ++jy)
    for (std::int64_t ix = 0; ix < m.dims[0]; ++ix) {
      float mn = kInf, mx = -kInf;
      range(0, ix);
      range(1, jy);
      for (std::int64_t k = from[2]; k <= to[2]; ++k)
        for (std::int64_t j = from[1]; j <= to[1]; ++j) {
          const float* row = v.data() + static_cast<std::size_t>(n.dims[0] * (j + n.dims[1] * k));
          for (std::int64_t i = from[0]; i <= to[0]; ++i) {
            const float x = row[i];
            if (x != x) mn = -kInf;  // NaN: looked up as the first entry
            mn = std::min(mn, x);
            mx = std::max(mx, x);
          }
        }
      const std::size_t c = static_cast<std::size_t>(ix + m.dims[0] * (jy + m.dims[1] * kz));
      lo[c] = mn;
      hi[c] = mx;
    }
}

// Entry index range [first, last] of one table axis that lookups of values in [lo, hi]
// can touch: Table::lookup interpolates between floor(f) and floor(f) + 1 with
// f = (x − min)/(max − min)·n − ½ clamped to [0, n − 1]; widened by one entry each side.
std::array<int, 2> entry_range(const tf::SpaceAxis& a, float lo, float hi) {
  const int n = a.bins;
  const double span = a.max - a.min;
  if (span == 0) return {0, std::min(1, n - 1)};  // lookup uses f = 0 throughout
  const auto f = [&](double x) {
    const double v = (x - a.min) / span * n - 0.5;
    return std::clamp(std::isnan(v) ? 0.0 : v, 0.0, double(n - 1));
  };
  const double f0 = std::min(f(lo), f(hi)), f1 = std::max(f(lo), f(hi));
  return {std::max(0, static_cast<int>(std::floor(f0)) - 1),
          std::min(n - 1, static_cast<int>(std::floor(f1)) + 2)};
}

}  // namespace

namespace {

void reduce(const NodeBox& n, const SampleChannels& ch, MacroGrid& m) {
  const FloatBuffer* src[4] = {&ch.value, &ch.gradmag, &ch.d2, &ch.cov};
  for (int q = 0; q < 4; ++q) {
    if (src[q]->empty()) continue;
    m.lo[q].resize(m.count());
    m.hi[q].resize(m.count());
    tbb::parallel_for(std::int64_t{0}, m.dims[2], [&](std::int64_t kz) {
      reduce_slab(n, m, *src[q], kz, m.lo[q], m.hi[q]);
    });
  }
}

}  // namespace

MacroGrid build_macro_grid(const Index3& n, const SampleChannels& ch) {
  MacroGrid m;
  for (int a = 0; a < 3; ++a) m.dims[a] = (n[a] - 2) / kMacroCells + 1;  // n − 1 cells
  reduce({n, {0, 0, 0}, n}, ch, m);
  return m;
}

MacroGrid build_macro_grid(const GridPiece& piece, const Index3& box_dims, const SampleChannels& ch) {
  MacroGrid m;
  for (int a = 0; a < 3; ++a) {
    // The macro-cells of the own cells own_lo … own_hi − 1 (at least one).
    const std::int64_t last_cell = std::max(piece.own_lo[a], piece.own_hi[a] - 1);
    m.first[a] = piece.own_lo[a] >> kMacroShift;
    m.dims[a] = (last_cell >> kMacroShift) - m.first[a] + 1;
  }
  reduce({piece.whole.dims, piece.box_lo, box_dims}, ch, m);
  return m;
}

std::vector<std::uint8_t> classify_empty(const MacroGrid& m, const tf::Table& table) {
  const int dims = static_cast<int>(table.axes.size());
  const int n0 = table.size(0), n1 = table.size(1), n2 = table.size(2);
  // Summed-area table of (α > 0): any box of entries is tested in O(1), which keeps the
  // classification cheap for 2D/3D tables whose boxes span thousands of entries.
  const std::size_t s0 = std::size_t(n0) + 1, s1 = std::size_t(n1) + 1;
  std::vector<std::uint32_t> sum(s0 * s1 * (std::size_t(n2) + 1), 0);
  const auto at = [&](int i, int j, int k) -> std::uint32_t& {
    return sum[std::size_t(i) + s0 * (std::size_t(j) + s1 * std::size_t(k))];
  };
  for (int k = 1; k <= n2; ++k)
    for (int j = 1; j <= n1; ++j)
      for (int i = 1; i <= n0; ++i)
        at(i, j, k) = (table.at(i - 1, j - 1, k - 1).a > 0 ? 1u : 0u) + at(i - 1, j, k) +
                      at(i, j - 1, k) + at(i, j, k - 1) - at(i - 1, j - 1, k) -
                      at(i - 1, j, k - 1) - at(i, j - 1, k - 1) + at(i - 1, j - 1, k - 1);
  std::vector<std::uint8_t> empty(m.count(), 0);
  tbb::parallel_for(std::size_t{0}, m.count(), [&](std::size_t c) {
    std::array<int, 3> first{0, 0, 0}, last{0, 0, 0};
    for (int a = 0; a < dims; ++a) {
      const int q = static_cast<int>(table.axes[std::size_t(a)].quantity);
      const auto r = entry_range(table.axes[std::size_t(a)], m.lo[q][c], m.hi[q][c]);
      first[a] = r[0];
      last[a] = r[1];
    }
    // Inclusion–exclusion over the box [first, last] in the summed-area table.
    const int i0 = first[0], i1 = last[0] + 1, j0 = first[1], j1 = last[1] + 1;
    const int k0 = first[2], k1 = last[2] + 1;
    const std::int64_t count = std::int64_t(at(i1, j1, k1)) - at(i0, j1, k1) - at(i1, j0, k1) -
                               at(i1, j1, k0) + at(i0, j0, k1) + at(i0, j1, k0) +
                               at(i1, j0, k0) - at(i0, j0, k0);
    empty[c] = count == 0 ? 1 : 0;
  });
  return empty;
}

}  // namespace volsig::render::detail
