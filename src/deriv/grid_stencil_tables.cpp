// SPDX-License-Identifier: MIT
// The coefficients of the grid gradient estimators (METHODS.md §2), computed once per
// request from the real (anisotropic) spacing: fixed masks for central, Prewitt and Sobel;
// for the least-squares family the solution of the 3×3 normal equations for every border
// case (64: per axis, which of the ±1 neighbours exist), the interior case included.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "grid_stencils.hpp"
#include "volsig/error.hpp"

namespace volsig::deriv::detail {

namespace {

enum class Weighting { uniform, inverse_distance, closest_over_distance };

struct LsFamily {
  bool axis_only;  // the 6 axis neighbours (ls6) instead of all 26
  Weighting weighting;
};

// Least squares for one border case: with x_n the real offset of neighbour n and
// y_n = f_n − f_c, ∇f = M⁻¹ Σ w_n x_n y_n, M = Σ w_n x_n x_nᵀ. The coefficient of y_n is
// c_n = w_n M⁻¹ x_n. An axis without any neighbour (a grid one node thick) has no
// information: its row of M is replaced by the identity, so its component is 0.
std::vector<Tap> solve_case(int state, const LsFamily& fam, const Vec3& h) {
  struct Neighbour {
    int d[3];
    Eigen::Vector3d x;
    double dist;
  };
  std::vector<Neighbour> nb;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int d[3] = {dx, dy, dz};
        int nonzero = 0;
        bool exists = true;
        for (int a = 0; a < 3; ++a) {
          const int s = (state >> (2 * a)) & 3;
          nonzero += d[a] != 0;
          exists = exists && (d[a] != -1 || (s & 1)) && (d[a] != 1 || (s & 2));
        }
        if (nonzero == 0 || !exists || (fam.axis_only && nonzero != 1)) continue;
        const Eigen::Vector3d x(dx * h[0], dy * h[1], dz * h[2]);
        nb.push_back({{dx, dy, dz}, x, x.norm()});
      }
  double closest = INFINITY;
  for (const auto& n : nb) closest = std::min(closest, n.dist);
  const auto weight = [&](const Neighbour& n) {
    switch (fam.weighting) {
      case Weighting::inverse_distance:
        return 1.0 / n.dist;
      case Weighting::closest_over_distance:
        return closest / n.dist;
      case Weighting::uniform:
        break;
    }
    return 1.0;
  };
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (const auto& n : nb) m += weight(n) * n.x * n.x.transpose();
  for (int a = 0; a < 3; ++a)
    if (m(a, a) == 0.0) m(a, a) = 1.0;  // no neighbour along a: component 0 (see above)
  const Eigen::Matrix3d inv = m.inverse();
  std::vector<Tap> taps;
  for (const auto& n : nb) {
    const Eigen::Vector3d c = weight(n) * (inv * n.x);
    taps.push_back({static_cast<std::int8_t>(n.d[0]), static_cast<std::int8_t>(n.d[1]),
                    static_cast<std::int8_t>(n.d[2]), static_cast<float>(c[0]),
                    static_cast<float>(c[1]), static_cast<float>(c[2])});
  }
  return taps;
}

// The interior mask of component a read off the interior case's taps: the coefficient of
// the +1 neighbour at each transverse position (the −1 side is its negative by symmetry).
CrossMask interior_mask(const std::vector<Tap>& taps, int a) {
  CrossMask m{0, 0, 0, 0};
  for (const Tap& t : taps) {
    const int d[3] = {t.dx, t.dy, t.dz};
    const float c[3] = {t.cx, t.cy, t.cz};
    if (d[a] != 1) continue;
    const int u = a == 0 ? d[1] : d[0];  // first transverse axis
    const int w = a == 2 ? d[1] : d[2];  // second transverse axis
    float& slot = u == 0 ? (w == 0 ? m.centre : m.second) : (w == 0 ? m.first : m.corner);
    slot = c[a];  // the four symmetric positions carry the same value
  }
  return m;
}

// The coefficient of the +1 neighbour along axis a in a case's taps.
float axis_coefficient(const std::vector<Tap>& taps, int a) {
  for (const Tap& t : taps) {
    const int d[3] = {t.dx, t.dy, t.dz};
    const float c[3] = {t.cx, t.cy, t.cz};
    if (d[a] == 1 && d[(a + 1) % 3] == 0 && d[(a + 2) % 3] == 0) return c[a];
  }
  return 0.0f;
}

GradientStencil least_squares(Gradient id, const LsFamily& fam, const Vec3& h) {
  GradientStencil st;
  st.id = id;
  for (int c = 0; c < kBorderCases; ++c) st.taps[c] = solve_case(c, fam, h);
  const auto& interior = st.taps[kBorderCases - 1];  // all six states "both neighbours"
  if (fam.axis_only) {
    // LS over the 6 axis neighbours has a diagonal normal matrix in every border case
    // (the axis offsets are orthogonal), so each component is the 1D LS slope over the
    // neighbours that exist on its own axis: c·(f[i+1] − f[i−1]) inside and c'·(f[1] − f[0])
    // at a border, 0 without neighbours. That is the clamped centre-only kernel with the
    // solved c and c' (read from the interior case and from "only +1 along a").
    st.full = false;
    st.clamped = true;
    for (int a = 0; a < 3; ++a) {
      st.mask[a] = {1, 0, 0, 0};
      st.scale[a] = axis_coefficient(interior, a);
      st.border_scale[a] = axis_coefficient(st.taps[kBorderCases - 1 - (1 << (2 * a))], a);
    }
    return st;
  }
  st.full = true;
  st.clamped = false;
  for (int a = 0; a < 3; ++a) {
    st.mask[a] = interior_mask(interior, a);
    st.scale[a] = st.border_scale[a] = 1.0f;  // the solve already normalised the mask
  }
  return st;
}

// Central, Prewitt and Sobel: the mask over the cross-section and 1/(mask sum · 2h).
GradientStencil fixed_stencil(Gradient id, const CrossMask& m, bool full, const Vec3& h) {
  GradientStencil st;
  st.id = id;
  st.full = full;
  st.clamped = true;
  const double sum = full ? m.centre + 2.0 * m.first + 2.0 * m.second + 4.0 * m.corner : 1.0;
  for (int a = 0; a < 3; ++a) {
    st.mask[a] = m;
    st.scale[a] = static_cast<float>(1.0 / (sum * 2.0 * h[a]));
    // Central goes one-sided at the borders, (f[1] − f[0]) / h: the clamped difference
    // there spans one spacing, not two. The 27-point stencils keep their clamped form.
    st.border_scale[a] = id == Gradient::central ? static_cast<float>(1.0 / h[a]) : st.scale[a];
  }
  return st;
}

}  // namespace

GradientStencil make_gradient_stencil(Gradient g, const Vec3& h) {
  for (int a = 0; a < 3; ++a)
    if (!(h[a] > 0.0) || !std::isfinite(h[a]))
      throw Error("", "spacing", "grid spacing must be finite and positive");
  switch (g) {
    case Gradient::central:
      return fixed_stencil(g, {1, 0, 0, 0}, false, h);
    case Gradient::prewitt:
      return fixed_stencil(g, {1, 1, 1, 1}, true, h);
    case Gradient::sobel:
      return fixed_stencil(g, {4, 2, 2, 1}, true, h);
    case Gradient::ls6:
      return least_squares(g, {true, Weighting::uniform}, h);
    case Gradient::ls26:
      return least_squares(g, {false, Weighting::uniform}, h);
    case Gradient::wls:
      return least_squares(g, {false, Weighting::inverse_distance}, h);
    case Gradient::wls_dc:
      return least_squares(g, {false, Weighting::closest_over_distance}, h);
    default:
      break;
  }
  throw Error("", "gradient",
              std::string(gradient_name(g)) + " is a mesh estimator; grids take " +
                  gradient_names(true));
}

}  // namespace volsig::deriv::detail
