// SPDX-License-Identifier: MIT
// Grid gradients (METHODS.md §2): the row kernel shared by every grid path, the LS border
// evaluation, and grid_derivatives.
#include <algorithm>
#include <cmath>
#include <string>

#include "grid_stencils.hpp"
#include "volsig/error.hpp"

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
          v.row(std::clamp<std::int64_t>(j + dj, 0, v.ny - 1), std::clamp<std::int64_t>(k + dk, 0, v.nz - 1));
  return r;
}

void pad(std::vector<float>& b, std::int64_t nx) {  // clamp to edge in x
  b[0] = b[1];
  b[static_cast<std::size_t>(nx + 1)] = b[static_cast<std::size_t>(nx)];
}

// Pass 1 over the row: per column i, the 3×3 sums the three components need.
//   s  = x mask over (dj, dk)         → gx(i) = sx · (s(i+1) − s(i−1))
//   p0 = f(j+1) − f(j−1) at dk = 0,  p1 = the same summed over dk = ±1      (for gy)
//   q0 = f(k+1) − f(k−1) at dj = 0,  q1 = the same summed over dj = ±1      (for gz)
// Pass 2 combines neighbouring columns with the y and z masks. Buffers are indexed i + 1.
template <bool kFull>
void kernel(const Rows& r, std::int64_t nx, const GradientStencil& st, const std::array<float, 3>& sc,
            RowScratch& b, float* gx, float* gy, float* gz) {
  const float *mm = r[0], *m0 = r[1], *mp = r[2], *zm = r[3], *c = r[4], *zp = r[5], *pm = r[6],
              *p0r = r[7], *pp = r[8];  // first letter: dk, second: dj (m = −1, z/0 = 0, p = +1)
  float *s = b.s.data() + 1, *p0 = b.p0.data() + 1, *p1 = b.p1.data() + 1, *q0 = b.q0.data() + 1,
        *q1 = b.q1.data() + 1;
  const CrossMask mx = st.mask[0], my = st.mask[1], mz = st.mask[2];
  for (std::int64_t i = 0; i < nx; ++i) {
    p0[i] = zp[i] - zm[i];
    q0[i] = p0r[i] - m0[i];
    if constexpr (kFull) {
      s[i] = mx.centre * c[i] + mx.first * (zm[i] + zp[i]) + mx.second * (m0[i] + p0r[i]) +
             mx.corner * ((mm[i] + mp[i]) + (pm[i] + pp[i]));
      p1[i] = (mp[i] - mm[i]) + (pp[i] - pm[i]);
      q1[i] = (pm[i] - mm[i]) + (pp[i] - mp[i]);
    } else {
      s[i] = c[i];
    }
  }
  pad(b.s, nx);
  pad(b.p0, nx);
  pad(b.q0, nx);
  if constexpr (kFull) {
    pad(b.p1, nx);
    pad(b.q1, nx);
  }
  for (std::int64_t i = 0; i < nx; ++i) {
    gx[i] = sc[0] * (s[i + 1] - s[i - 1]);
    if constexpr (kFull) {
      gy[i] = sc[1] * (my.centre * p0[i] + my.second * p1[i] + my.first * (p0[i - 1] + p0[i + 1]) +
                       my.corner * (p1[i - 1] + p1[i + 1]));
      gz[i] = sc[2] * (mz.centre * q0[i] + mz.second * q1[i] + mz.first * (q0[i - 1] + q0[i + 1]) +
                       mz.corner * (q1[i - 1] + q1[i + 1]));
    } else {
      gy[i] = sc[1] * p0[i];
      gz[i] = sc[2] * q0[i];
    }
  }
  // x borders: central's one-sided difference has its own normalisation (see make_).
  gx[0] = st.border_scale[0] * (s[1] - s[-1]);
  gx[nx - 1] = st.border_scale[0] * (s[nx] - s[nx - 2]);
}

// LS at a border node: only the neighbours that exist, ∇f = Σ c_n (f_n − f_c).
void least_squares_node(const GridView& v, const GradientStencil& st, std::int64_t i, std::int64_t j,
                        std::int64_t k, float& gx, float& gy, float& gz) {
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

void gradient_row(const GridView& v, const GradientStencil& st, std::int64_t j, std::int64_t k,
                  RowScratch& scratch, float* gx, float* gy, float* gz) {
  const bool interior_row = j > 0 && j + 1 < v.ny && k > 0 && k + 1 < v.nz;
  if (!st.clamped && !interior_row) {
    for (std::int64_t i = 0; i < v.nx; ++i) least_squares_node(v, st, i, j, k, gx[i], gy[i], gz[i]);
    return;
  }
  std::array<float, 3> sc = st.scale;
  if (j == 0 || j + 1 == v.ny) sc[1] = st.border_scale[1];
  if (k == 0 || k + 1 == v.nz) sc[2] = st.border_scale[2];
  const Rows r = neighbourhood(v, j, k);
  if (st.full)
    kernel<true>(r, v.nx, st, sc, scratch, gx, gy, gz);
  else
    kernel<false>(r, v.nx, st, sc, scratch, gx, gy, gz);
  if (!st.clamped) {  // LS: the x-border nodes of an interior row use the existing neighbours
    least_squares_node(v, st, 0, j, k, gx[0], gy[0], gz[0]);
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
    throw Error("", "values", "grid has " + std::to_string(grid.node_count()) + " nodes but " +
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
  d.gx.resize(n);
  d.gy.resize(n);
  d.gz.resize(n);
  d.gradmag.resize(n);
  detail::for_each_slice(v.nz, [&](std::int64_t k) {
    detail::RowScratch scratch(v.nx);
    for (std::int64_t j = 0; j < v.ny; ++j) {
      const std::size_t o = grid.index(0, j, k);
      detail::gradient_row(v, st, j, k, scratch, &d.gx[o], &d.gy[o], &d.gz[o]);
      for (std::size_t i = o; i < o + static_cast<std::size_t>(v.nx); ++i)
        d.gradmag[i] = detail::magnitude(d.gx[i], d.gy[i], d.gz[i]);
    }
  });
  if (options.second != SecondDerivative::none)
    d.d2 = detail::grid_second_derivative(grid, v, st, d, options.second);
  rotate_to_world(grid, d);
  return d;
}

}  // namespace volsig::deriv
