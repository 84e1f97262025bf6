// SPDX-License-Identifier: MIT
// Grid gradients (METHODS.md §2): the row kernel shared by every grid path, the LS border
// evaluation, and grid_derivatives.
#include <algorithm>
#include <cmath>
#include <string>

#include <tbb/parallel_invoke.h>

#include "grid_stencils.hpp"
#include "volsig/error.hpp"
#include "volsig/huge_pages.hpp"

namespace volsig::deriv::detail {

RowScratch::RowScratch(std::int64_t nx)
    : s(static_cast<std::size_t>(nx + 2)), p0(s.size()), p1(s.size()), q0(s.size()), q1(s.size()) {}

namespace {

// The 9 rows of the 3×3 (j, k) neighbourhood, r[3·(dk+1) + (dj+1)], indices clamped.
using Rows = std::array<const float*, 9>;

Rows neighbourhood(const GridView& v, std::int64_t j, std::int64_t k) {
  Rows r{};
  for (int dk = -1; dk <= 1; ++dk)
    for (int dj = -1; dj <= 1; ++dj)
      r[static_cast<std::size_t>(3 * (dk + 1) + dj + 1)] =
          v.row(std::clamp<std::int64_t>(j + dj, 0, v.ny - 1),
                std::clamp<std::int64_t>(k + dk, 0, v.nz - 1));
  return r;
}

void pad(std::vector<float>& b, std::int64_t nx) {  // clamp to edge in x
  b[0] = b[1];
  b[static_cast<std::size_t>(nx + 1)] = b[static_cast<std::size_t>(nx)];
}

// GCC vectorises the two passes only once it knows that the row buffers, the outputs and
// the input rows do not overlap: restrict-qualified parameters (a GNU extension that every
// compiler volsig supports; on locals GCC ignores it).
#define VOLSIG_RESTRICT __restrict__

// The 9 input rows: first index dk, second dj (m = −1, z = 0, p = +1).
template <bool kFull>
void columns(std::int64_t nx, const CrossMask mx, const float* VOLSIG_RESTRICT mm,
             const float* VOLSIG_RESTRICT mz, const float* VOLSIG_RESTRICT mp,
             const float* VOLSIG_RESTRICT zm, const float* VOLSIG_RESTRICT zz,
             const float* VOLSIG_RESTRICT zp, const float* VOLSIG_RESTRICT pm,
             const float* VOLSIG_RESTRICT pz, const float* VOLSIG_RESTRICT pp,
             float* VOLSIG_RESTRICT s, float* VOLSIG_RESTRICT p0, float* VOLSIG_RESTRICT p1,
             float* VOLSIG_RESTRICT q0, float* VOLSIG_RESTRICT q1) {
  for (std::int64_t i = 0; i < nx; ++i) {
    p0[i] = zp[i] - zm[i];
    q0[i] = pz[i] - mz[i];
    if constexpr (kFull) {
      s[i] = mx.centre * zz[i] + mx.first * (zm[i] + zp[i]) + mx.second * (mz[i] + pz[i]) +
             mx.corner * ((mm[i] + mp[i]) + (pm[i] + pp[i]));
      p1[i] = (mp[i] - mm[i]) + (pp[i] - pm[i]);
      q1[i] = (pm[i] - mm[i]) + (pp[i] - mp[i]);
    } else {
      s[i] = zz[i];
    }
  }
}

// Buffers indexed from −1 (clamped copies at −1 and nx).
template <bool kFull>
void combine(std::int64_t nx, const CrossMask my, const CrossMask mz, float sx, float sy, float sz,
             const float* VOLSIG_RESTRICT s, const float* VOLSIG_RESTRICT p0,
             const float* VOLSIG_RESTRICT p1, const float* VOLSIG_RESTRICT q0,
             const float* VOLSIG_RESTRICT q1, float* VOLSIG_RESTRICT gx, float* VOLSIG_RESTRICT gy,
             float* VOLSIG_RESTRICT gz) {
  for (std::int64_t i = 0; i < nx; ++i) {
    gx[i] = sx * (s[i + 1] - s[i - 1]);
    if constexpr (kFull) {
      gy[i] = sy * (my.centre * p0[i] + my.second * p1[i] + my.first * (p0[i - 1] + p0[i + 1]) +
                    my.corner * (p1[i - 1] + p1[i + 1]));
      gz[i] = sz * (mz.centre * q0[i] + mz.second * q1[i] + mz.first * (q0[i - 1] + q0[i + 1]) +
                    mz.corner * (q1[i - 1] + q1[i + 1]));
    } else {
      gy[i] = sy * p0[i];
      gz[i] = sz * q0[i];
    }
  }
}
#undef VOLSIG_RESTRICT

// Pass 1 over the row: per column i, the 3×3 sums the three components need.
//   s  = x mask over (dj, dk)         → gx(i) = sx · (s(i+1) − s(i−1))
//   p0 = f(j+1) − f(j−1) at dk = 0,  p1 = the same summed over dk = ±1      (for gy)
//   q0 = f(k+1) − f(k−1) at dj = 0,  q1 = the same summed over dj = ±1      (for gz)
// Pass 2 combines neighbouring columns with the y and z masks. Outputs for [i0, i1) need
// the columns of [i0 − 1, i1 + 1) (clamped copies beyond the row's ends); every value
// depends only on its own column(s), so a sub-range gives the same bits as the full row.
template <bool kFull>
void kernel(const Rows& r, std::int64_t nx, std::int64_t i0, std::int64_t i1,
            const GradientStencil& st, const std::array<float, 3>& sc, RowScratch& b, float* gx,
            float* gy, float* gz) {
  float *s = b.s.data() + 1, *p0 = b.p0.data() + 1, *p1 = b.p1.data() + 1, *q0 = b.q0.data() + 1,
        *q1 = b.q1.data() + 1;
  const std::int64_t c0 = std::max<std::int64_t>(i0 - 1, 0), c1 = std::min(i1 + 1, nx);
  columns<kFull>(c1 - c0, st.mask[0], r[0] + c0, r[1] + c0, r[2] + c0, r[3] + c0, r[4] + c0,
                 r[5] + c0, r[6] + c0, r[7] + c0, r[8] + c0, s + c0, p0 + c0, p1 + c0, q0 + c0,
                 q1 + c0);
  pad(b.s, nx);  // only the ends that were computed matter; the others are never read
  pad(b.p0, nx);
  pad(b.q0, nx);
  if constexpr (kFull) {
    pad(b.p1, nx);
    pad(b.q1, nx);
  }
  combine<kFull>(i1 - i0, st.mask[1], st.mask[2], sc[0], sc[1], sc[2], s + i0, p0 + i0, p1 + i0,
                 q0 + i0, q1 + i0, gx + i0, gy + i0, gz + i0);
  // x borders: central's one-sided difference has its own normalisation (fixed_stencil).
  if (i0 == 0) gx[0] = st.border_scale[0] * (s[1] - s[-1]);
  if (i1 == nx) gx[nx - 1] = st.border_scale[0] * (s[nx] - s[nx - 2]);
}

// LS at a border node: only the neighbours that exist, ∇f = Σ c_n (f_n − f_c).
void least_squares_node(const GridView& v, const GradientStencil& st, std::int64_t i,
                        std::int64_t j, std::int64_t k, float& gx, float& gy, float& gz) {
  const int cs = axis_state(i, v.nx) + 4 * axis_state(j, v.ny) + 16 * axis_state(k, v.nz);
  const float fc = v.at(i, j, k);
  float x = 0, y = 0, z = 0;
  for (const Tap& t : st.taps[static_cast<std::size_t>(cs)]) {
    const float d = v.at(i + t.dx, j + t.dy, k + t.dz) - fc;
    x += t.cx * d;
    y += t.cy * d;
    z += t.cz * d;
  }
  gx = x;
  gy = y;
  gz = z;
}

}  // namespace

void magnitudes(std::size_t n, const float* gx, const float* gy, const float* gz, float* out) {
  for (std::size_t i = 0; i < n; ++i)
    out[i] = std::sqrt(gx[i] * gx[i] + gy[i] * gy[i] + gz[i] * gz[i]);
}

void gradient_row(const GridView& v, const GradientStencil& st, std::int64_t j, std::int64_t k,
                  RowScratch& scratch, float* gx, float* gy, float* gz) {
  gradient_row_part(v, st, j, k, 0, v.nx, scratch, gx, gy, gz);
}

void gradient_row_part(const GridView& v, const GradientStencil& st, std::int64_t j, std::int64_t k,
                       std::int64_t i0, std::int64_t i1, RowScratch& scratch, float* gx, float* gy,
                       float* gz) {
  if (i0 >= i1) return;
  const bool interior_row = j > 0 && j + 1 < v.ny && k > 0 && k + 1 < v.nz;
  if (!st.clamped && !interior_row) {
    for (std::int64_t i = i0; i < i1; ++i) least_squares_node(v, st, i, j, k, gx[i], gy[i], gz[i]);
    return;
  }
  std::array<float, 3> sc = st.scale;
  if (j == 0 || j + 1 == v.ny) sc[1] = st.border_scale[1];
  if (k == 0 || k + 1 == v.nz) sc[2] = st.border_scale[2];
  const Rows r = neighbourhood(v, j, k);
  if (st.full)
    kernel<true>(r, v.nx, i0, i1, st, sc, scratch, gx, gy, gz);
  else
    kernel<false>(r, v.nx, i0, i1, st, sc, scratch, gx, gy, gz);
  if (!st.clamped) {  // LS: the x-border nodes of an interior row use the existing neighbours
    if (i0 == 0) least_squares_node(v, st, 0, j, k, gx[0], gy[0], gz[0]);
    if (i1 == v.nx)
      least_squares_node(v, st, v.nx - 1, j, k, gx[v.nx - 1], gy[v.nx - 1], gz[v.nx - 1]);
  }
}

// Gradients are computed along the grid axes; a rotated grid (orthonormal direction
// matrix, columns = axes) turns them into world coordinates with g_world = D g_axes.
// |∇f| and f'' are invariant under that rotation. Sheared grids are not supported.
void check_grid(const GridGeometry& grid, std::size_t values) {
  for (int a = 0; a < 3; ++a)
    if (grid.dims[a] < 1) throw Error("", "dims", "grid dimensions must be positive");
  if (values != grid.node_count())
    throw Error("", "values",
                "grid has " + std::to_string(grid.node_count()) + " nodes but " +
                    std::to_string(values) + " values were given");
  if (grid.axis_aligned()) return;
  const auto& d = grid.direction;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      double dot = 0;
      for (int r = 0; r < 3; ++r) dot += d[3 * r + a] * d[3 * r + b];
      if (std::abs(dot - (a == b ? 1.0 : 0.0)) > 1e-6)
        throw Error("", "direction", "grid derivatives need an orthonormal direction matrix");
    }
}

}  // namespace volsig::deriv::detail

namespace volsig::deriv {

namespace {

void rotate_to_world(const GridGeometry& grid, Derivatives& d) {
  if (grid.axis_aligned()) return;
  const auto& m = grid.direction;
  for (std::size_t n = 0; n < d.gx.size(); ++n) {
    const double a = d.gx[n], b = d.gy[n], c = d.gz[n];
    d.gx[n] = static_cast<float>(m[0] * a + m[1] * b + m[2] * c);
    d.gy[n] = static_cast<float>(m[3] * a + m[4] * b + m[5] * c);
    d.gz[n] = static_cast<float>(m[6] * a + m[7] * b + m[8] * c);
  }
}

}  // namespace

Derivatives grid_derivatives(const GridGeometry& grid, std::span<const float> values,
                             const GridDerivativeOptions& options) {
  detail::check_grid(grid, values.size());
  const detail::GradientStencil st = detail::make_gradient_stencil(options.gradient, grid.spacing);
  const detail::GridView v{values.data(), grid.dims[0], grid.dims[1], grid.dims[2]};
  Derivatives d;
  const std::size_t n = grid.node_count();
  // On huge pages, the four sized side by side: first touching them cost more than the
  // stencils (volsig/huge_pages.hpp).
  tbb::parallel_invoke([&] { resize_on_huge_pages(d.gx, n); }, [&] { resize_on_huge_pages(d.gy, n); },
                       [&] { resize_on_huge_pages(d.gz, n); }, [&] { resize_on_huge_pages(d.gradmag, n); });
  detail::for_each_slice(v.nz, [&](std::int64_t k) {
    detail::RowScratch scratch(v.nx);
    for (std::int64_t j = 0; j < v.ny; ++j) {
      const std::size_t o = grid.index(0, j, k);
      detail::gradient_row(v, st, j, k, scratch, &d.gx[o], &d.gy[o], &d.gz[o]);
      detail::magnitudes(static_cast<std::size_t>(v.nx), &d.gx[o], &d.gy[o], &d.gz[o],
                         &d.gradmag[o]);
    }
  });
  if (options.second != SecondDerivative::none)
    d.d2 = detail::grid_second_derivative(grid, v, st, d, options.second);
  rotate_to_world(grid, d);
  return d;
}

}  // namespace volsig::deriv
