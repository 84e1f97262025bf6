// SPDX-License-Identifier: MIT
// f'' on grids (METHODS.md §2, "Second derivative"): the 27-point Laplacian, the gradient
// estimator applied twice, and the Hessian path f'' = gᵀHg/|g|². f'' = 0 where |∇f| = 0.
//
// Border rule shared by the Laplacian and the Hessian: a second difference along an axis
// with n ≥ 3 nodes is centred at clamp(i, 1, n−2) (at the border it is the neighbour's,
// which is still exact for quadratics); with n < 3 that second derivative is 0. A mixed
// first difference uses clamp(i, 1, n−2) ± 1 over 2h, or (f[1] − f[0]) / h when n = 2.
#include <algorithm>

#include "grid_stencils.hpp"
#include "volsig/huge_pages.hpp"

namespace volsig::deriv::detail {

namespace {

// Index rules of one axis (see the border rule above).
struct AxisRule {
  std::int64_t n;
  double h;

  bool has_second() const { return n >= 3; }
  std::int64_t centre(std::int64_t i) const { return std::clamp<std::int64_t>(i, 1, n - 2); }
  // First difference: f[hi] − f[lo] times inv.
  void first(std::int64_t i, std::int64_t& lo, std::int64_t& hi, double& inv) const {
    if (n >= 3) {
      lo = centre(i) - 1, hi = centre(i) + 1, inv = 1.0 / (2.0 * h);
    } else {
      lo = 0, hi = n - 1, inv = n == 2 ? 1.0 / h : 0.0;
    }
  }
};

// The isotropic 27-point Laplacian (Σ₂₆ f_n − 26 f_c)/(9h²) is exactly Σ_a S ∗ δ²_a f / h²:
// the second difference (1, −2, 1) along each axis a, smoothed over the two transverse
// axes by the 3×3 mask S = (2 5 2; 5 26 5; 2 5 2)/54 (sum 1). Check: a face neighbour gets
// 26/54 − 2·2·5/54 = 1/9, an edge neighbour 2·5/54 − 2·2/54 = 1/9, a corner 3·2/54 = 1/9,
// the centre −3·2·26/54 = −26/9. The anisotropic generalisation divides each axis's term
// by its own h_a². Each term is a normalised smoothing of a second difference that is exact
// (and constant) for quadratics, so the sum is exactly ∇²f for any quadratic and any spacing.
constexpr double kS[3] = {26.0 / 54.0, 5.0 / 54.0, 2.0 / 54.0};  // by number of nonzero offsets
double smoothing(int t1, int t2) { return kS[(t1 != 0) + (t2 != 0)]; }
double second_weight(int d) { return d == 0 ? -2.0 : 1.0; }

class Laplacian {
 public:
  Laplacian(const GridView& v, const Vec3& h)
      : v_(v), rule_{{{v.nx, h[0]}, {v.ny, h[1]}, {v.nz, h[2]}}} {
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const double w = second_weight(dx) * smoothing(dy, dz) / (h[0] * h[0]) +
                           second_weight(dy) * smoothing(dx, dz) / (h[1] * h[1]) +
                           second_weight(dz) * smoothing(dx, dy) / (h[2] * h[2]);
          taps_.push_back({static_cast<std::int8_t>(dx), static_cast<std::int8_t>(dy),
                           static_cast<std::int8_t>(dz), static_cast<float>(w), 0, 0});
        }
  }

  float operator()(std::int64_t i, std::int64_t j, std::int64_t k) const {
    const bool interior =
        i > 0 && i + 1 < v_.nx && j > 0 && j + 1 < v_.ny && k > 0 && k + 1 < v_.nz;
    if (!interior) return border(i, j, k);
    const float fc = v_.at(i, j, k);  // Σ w = 0: sum w·(f_n − f_c) for accuracy
    float sum = 0;
    for (const Tap& t : taps_) sum += t.cx * (v_.at(i + t.dx, j + t.dy, k + t.dz) - fc);
    return sum;
  }

 private:
  // Per-axis form with the border rule: transverse positions clamped, the axis's own
  // second difference re-centred.
  float border(std::int64_t i, std::int64_t j, std::int64_t k) const {
    const std::int64_t p[3] = {i, j, k};
    double sum = 0;
    for (int a = 0; a < 3; ++a) {
      const AxisRule& ra = rule_[a];
      if (!ra.has_second()) continue;
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      double term = 0;
      for (int t1 = -1; t1 <= 1; ++t1)
        for (int t2 = -1; t2 <= 1; ++t2) {
          std::int64_t q[3];
          q[a] = ra.centre(p[a]);
          q[b] = std::clamp<std::int64_t>(p[b] + t1, 0, rule_[b].n - 1);
          q[c] = std::clamp<std::int64_t>(p[c] + t2, 0, rule_[c].n - 1);
          double d2 = 0;
          for (int s = -1; s <= 1; ++s) {
            std::int64_t r[3] = {q[0], q[1], q[2]};
            r[a] += s;
            d2 += second_weight(s) * v_.at(r[0], r[1], r[2]);
          }
          term += smoothing(t1, t2) * d2;
        }
      sum += term / (ra.h * ra.h);
    }
    return static_cast<float>(sum);
  }

  GridView v_;
  std::array<AxisRule, 3> rule_;
  std::vector<Tap> taps_;  // interior: offset and weight (in cx)
};

// gᵀHg/|g|² with H from second differences (border rule above).
class HessianPath {
 public:
  HessianPath(const GridView& v, const Vec3& h)
      : v_(v), rule_{{{v.nx, h[0]}, {v.ny, h[1]}, {v.nz, h[2]}}} {}

  float operator()(std::int64_t i, std::int64_t j, std::int64_t k, float gx, float gy,
                   float gz) const {
    const double g[3] = {gx, gy, gz};
    const double g2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
    if (g2 == 0.0) return 0.0f;
    const std::int64_t p[3] = {i, j, k};
    double q = 0;
    for (int a = 0; a < 3; ++a) {
      q += g[a] * g[a] * pure(p, a);
      for (int b = a + 1; b < 3; ++b) q += 2.0 * g[a] * g[b] * mixed(p, a, b);
    }
    return static_cast<float>(q / g2);
  }

 private:
  float at(const std::int64_t (&p)[3]) const { return v_.at(p[0], p[1], p[2]); }

  double pure(const std::int64_t (&p)[3], int a) const {
    const AxisRule& r = rule_[a];
    if (!r.has_second()) return 0.0;
    std::int64_t q[3] = {p[0], p[1], p[2]};
    q[a] = r.centre(p[a]);
    const double fc = at(q);
    --q[a];
    const double fm = at(q);
    q[a] += 2;
    const double fp = at(q);
    return (fp - 2.0 * fc + fm) / (r.h * r.h);
  }

  double mixed(const std::int64_t (&p)[3], int a, int b) const {
    std::int64_t alo, ahi, blo, bhi;
    double ia, ib;
    rule_[a].first(p[a], alo, ahi, ia);
    rule_[b].first(p[b], blo, bhi, ib);
    if (ia == 0.0 || ib == 0.0) return 0.0;
    std::int64_t q[3] = {p[0], p[1], p[2]};
    const auto f = [&](std::int64_t qa, std::int64_t qb) {
      q[a] = qa;
      q[b] = qb;
      return static_cast<double>(at(q));
    };
    return ((f(ahi, bhi) - f(ahi, blo)) - (f(alo, bhi) - f(alo, blo))) * ia * ib;
  }

  GridView v_;
  std::array<AxisRule, 3> rule_;
};

// f'' = ∇|∇f| · ∇f / |∇f| with ∇|∇f| from the same stencil over the |∇f| array.
std::vector<float> twice(const GridView& v, const GradientStencil& st, const Derivatives& d) {
  std::vector<float> out;
  resize_on_huge_pages(out, d.gradmag.size());
  const GridView m{d.gradmag.data(), v.nx, v.ny, v.nz};
  for_each_slice(v.nz, [&](std::int64_t k) {
    RowScratch scratch(v.nx);
    std::vector<float> hx(static_cast<std::size_t>(v.nx)), hy(hx.size()), hz(hx.size());
    for (std::int64_t j = 0; j < v.ny; ++j) {
      gradient_row(m, st, j, k, scratch, hx.data(), hy.data(), hz.data());
      const std::size_t o = static_cast<std::size_t>(v.nx * (j + v.ny * k));
      for (std::size_t i = 0; i < hx.size(); ++i) {
        const float gm = d.gradmag[o + i];
        out[o + i] = gm == 0.0f
                         ? 0.0f
                         : (hx[i] * d.gx[o + i] + hy[i] * d.gy[o + i] + hz[i] * d.gz[o + i]) / gm;
      }
    }
  });
  return out;
}

}  // namespace

std::vector<float> grid_second_derivative(const GridGeometry& grid, const GridView& v,
                                          const GradientStencil& st, const Derivatives& d,
                                          SecondDerivative which) {
  if (which == SecondDerivative::twice) return twice(v, st, d);
  std::vector<float> out;
  resize_on_huge_pages(out, d.gradmag.size());
  // One loop per estimator, chosen here and not per node.
  const auto run = [&](const auto& estimate) {
    for_each_slice(v.nz, [&](std::int64_t k) {
      for (std::int64_t j = 0; j < v.ny; ++j)
        for (std::int64_t i = 0; i < v.nx; ++i) {
          const std::size_t n = grid.index(i, j, k);
          out[n] = d.gradmag[n] == 0.0f ? 0.0f : estimate(i, j, k, n);  // METHODS.md §2
        }
    });
  };
  if (which == SecondDerivative::laplacian) {
    const Laplacian lap(v, grid.spacing);
    run([&](std::int64_t i, std::int64_t j, std::int64_t k, std::size_t) { return lap(i, j, k); });
  } else {
    const HessianPath hes(v, grid.spacing);
    run([&](std::int64_t i, std::int64_t j, std::int64_t k, std::size_t n) {
      return hes(i, j, k, d.gx[n], d.gy[n], d.gz[n]);
    });
  }
  return out;
}

}  // namespace volsig::deriv::detail
