// SPDX-License-Identifier: MIT
#pragma once
// Internal to volsig_deriv: the grid gradient stencils (METHODS.md §2), shared by
// grid_derivatives, the f'' estimators and the fused histogram so that all of them compute
// bit-identical ∇f and |∇f| (they call the same row function).
//
// Every grid gradient estimator is, at interior nodes, an antisymmetric 27-point filter:
// the x component is Σ_{dj,dk} m(dj,dk) · (f[i+1,j+dj,k+dk] − f[i−1,j+dj,k+dk]) with a
// 3×3 cross-section mask m symmetric in ±dj and ±dk (central: centre only; Prewitt: all
// ones; Sobel: (1 2 1)⊗(1 2 1); LS/WLS over the 26 neighbours: what the normal equations
// give, see grid_stencil_tables.cpp). So one row kernel computes all of them: it forms
// per-column 3×3 sums once per row and reuses them across x (each sum serves i−1 and i+1).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "volsig/derivatives.hpp"

namespace volsig::deriv::detail {

// A scalar grid as the stencils see it: x fastest, no spacing (that is in the stencil).
struct GridView {
  const float* f;
  std::int64_t nx, ny, nz;

  const float* row(std::int64_t j, std::int64_t k) const { return f + nx * (j + ny * k); }
  float at(std::int64_t i, std::int64_t j, std::int64_t k) const { return row(j, k)[i]; }
};

// Weights of one component's 3×3 cross-section mask: the centre, the ±1 offsets along the
// first and the second transverse axis, and the four corners. Transverse axes: x → (y, z),
// y → (x, z), z → (x, y).
struct CrossMask {
  float centre, first, second, corner;
};

// One neighbour of a border node for the least-squares estimators: its offset and the
// coefficients of (f_n − f_c) in the three gradient components.
struct Tap {
  std::int8_t dx, dy, dz;
  float cx, cy, cz;
};

// Border case of a node: per axis a 2-bit state (bit 0: the −1 neighbour exists, bit 1:
// the +1 neighbour exists), packed x + 4·y + 16·z.
constexpr int kBorderCases = 64;
inline int axis_state(std::int64_t i, std::int64_t n) {
  return (i > 0 ? 1 : 0) | (i + 1 < n ? 2 : 0);
}

struct GradientStencil {
  Gradient id = Gradient::prewitt;
  bool full = true;     // the cross-section masks are used (false: centre only)
  bool clamped = true;  // borders by clamped indices (central, stencils); false: LS taps
  std::array<CrossMask, 3> mask{};
  std::array<float, 3> scale{};         // interior normalisation per component
  std::array<float, 3> border_scale{};  // at that axis's border (central: 1/h, one-sided)
  std::array<std::vector<Tap>, kBorderCases> taps;  // LS only: existing neighbours
};
// Resolved once per request. Throws volsig::Error for mesh estimators.
GradientStencil make_gradient_stencil(Gradient g, const Vec3& spacing);

// Row buffers of one task, padded by one entry at both ends for the clamped x borders.
struct RowScratch {
  std::vector<float> s, p0, p1, q0, q1;
  explicit RowScratch(std::int64_t nx);
};

// ∇f (axis frame) at the nx nodes of row (j, k).
void gradient_row(const GridView& v, const GradientStencil& st, std::int64_t j, std::int64_t k,
                  RowScratch& scratch, float* gx, float* gy, float* gz);
// The same for the nodes i0 ≤ i < i1 only (written at gx[i]...): bit-identical to the
// full row there.
void gradient_row_part(const GridView& v, const GradientStencil& st, std::int64_t j, std::int64_t k,
                       std::int64_t i0, std::int64_t i1, RowScratch& scratch, float* gx, float* gy,
                       float* gz);

// |∇f| = sqrt(gx² + gy² + gz²) for n nodes, as every grid path computes it: one
// definition, so the fused histogram agrees bit for bit with grid_derivatives (sqrt is
// correctly rounded, vectorised or not). out may alias gx.
void magnitudes(std::size_t n, const float* gx, const float* gy, const float* gz, float* out);

// Runs body(k) for every z-slice k in parallel. Each node's result depends only on its own
// stencil, never on the split, so outputs are identical for any thread count.
template <class Body>
void for_each_slice(std::int64_t nz, Body&& body) {
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, nz), [&](const auto& r) {
    for (std::int64_t k = r.begin(); k != r.end(); ++k) body(k);
  });
}

// Throws volsig::Error for non-positive dims, a value count that is not the node count, or
// a direction matrix that is not orthonormal (grid_gradient.cpp).
void check_grid(const GridGeometry& grid, std::size_t values);

// f'' (METHODS.md §2) on a grid from the values and the gradient already computed with `st`
// (axis frame). grid_second.cpp.
std::vector<float> grid_second_derivative(const GridGeometry& grid, const GridView& v,
                                          const GradientStencil& st, const Derivatives& d,
                                          SecondDerivative which);

}  // namespace volsig::deriv::detail
