// SPDX-License-Identifier: MIT
// f'' on meshes (METHODS.md §2 "Second derivative f''"): the gradient estimator applied
// twice (f'' = ∇|∇f| · ∇f/|∇f|), or a quadratic LS fit on the differences,
// y_j ≈ g·x_j + ½ x_jᵀ H x_j (9 unknowns), with f'' = ĝᵀHĝ. f'' = 0 where |∇f| = 0.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

// Eigen's rcond estimator reads old_sign_vector only after its first iteration has set
// it; GCC 12 cannot see that (a false -Wmaybe-uninitialized inside Eigen's header).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Dense>
#pragma GCC diagnostic pop

#include "deriv/mesh_fit.hpp"
#include "volsig/error.hpp"

namespace volsig::deriv::mesh {
namespace {

using Matrix9 = Eigen::Matrix<double, 9, 9>;
using Vector9 = Eigen::Matrix<double, 9, 1>;


// Solves the 9×9 normal equations; false (degenerate) when LDLT fails or its reciprocal
// condition estimate is below kDegenerateRatio, in which case the pseudo-inverse from a
// full eigendecomposition is used (dropping eigenvalues below the same ratio).
bool solve9(const Matrix9& a, const Vector9& b, Vector9& x) {
  const Eigen::LDLT<Matrix9> ldlt(a);
  if (ldlt.info() == Eigen::Success && ldlt.isPositive() && ldlt.rcond() > kDegenerateRatio) {
    x = ldlt.solve(b);
    return true;
  }
  x.setZero();
  const Eigen::SelfAdjointEigenSolver<Matrix9> eig(a);
  const double lmax = eig.eigenvalues()(8);
  if (!(lmax > 0.0)) return false;
  for (int k = 0; k < 9; ++k) {
    const double l = eig.eigenvalues()(k);
    if (l > kDegenerateRatio * lmax) {
      const Vector9 v = eig.eigenvectors().col(k);
      x += v * (v.dot(b) / l);
    }
  }
  return false;
}

// ĝᵀHĝ for a direction g (any length) and the Hessian packed as the fit's unknowns
// 3..8 = Hxx, Hyy, Hzz, Hxy, Hxz, Hyz; 0 for a zero direction.
double along(const Eigen::Vector3d& g, const Vector9& t) {
  const double g2 = g.squaredNorm();
  if (!(g2 > 0.0)) return 0.0;
  const double q = t(3) * g(0) * g(0) + t(4) * g(1) * g(1) + t(5) * g(2) * g(2) +
                   2.0 * (t(6) * g(0) * g(1) + t(7) * g(0) * g(2) + t(8) * g(1) * g(2));
  return q / g2;
}

template <class Weight>
void hessian_fit_with(const FitInput& in, std::span<const float> values, Derivatives& d,
                      std::span<std::uint8_t> flags, HessianDirection direction) {
  const std::size_t n = in.points.size();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256), [&](const auto& r) {
    Neighbourhood nb;
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      gather(in, values, i, nb);
      Matrix9 a = Matrix9::Zero();
      Vector9 b = Vector9::Zero();
      for (std::size_t j = 0; j < nb.size(); ++j) {
        const double u = nb.ux[j], v = nb.uy[j], w = nb.uz[j];
        Vector9 phi;
        phi << u, v, w, 0.5 * u * u, 0.5 * v * v, 0.5 * w * w, u * v, u * w, v * w;
        const double wt = Weight::weight(nb.d[j], nb.dc);
        a.selfadjointView<Eigen::Lower>().rankUpdate(phi, wt);
        b += (wt * nb.y[j]) * phi;
      }
      // Only the lower triangle is filled: LDLT and the eigensolver read only that one.
      Vector9 t = Vector9::Zero();
      const bool ok =
          nb.size() > 0 && solve9(a, b, t) && nb.size() >= kQuadraticUnknowns;
      if (!ok) flags[i] |= 1;
      if (!(d.gradmag[i] > 0.0f)) {
        d.d2[i] = 0.0f;
        continue;
      }
      // Scaled units: H = H_u / s²; the direction is scale-free.
      const Eigen::Vector3d g = direction == HessianDirection::quadratic_fit
                                    ? Eigen::Vector3d(t(0), t(1), t(2))
                                    : Eigen::Vector3d(d.gx[i], d.gy[i], d.gz[i]);
      d.d2[i] = static_cast<float>(along(g, t) / (nb.scale * nb.scale));
    }
  });
}

void hessian_fit(Gradient gradient, const FitInput& in, std::span<const float> values,
                 Derivatives& d, std::span<std::uint8_t> flags, HessianDirection direction) {
  switch (gradient) {
    case Gradient::knn_ls:
      return hessian_fit_with<UnitWeight>(in, values, d, flags, direction);
    case Gradient::knn_wls:
      return hessian_fit_with<InverseDistanceWeight>(in, values, d, flags, direction);
    case Gradient::knn_wls_dc:
      return hessian_fit_with<ClosestOverDistanceWeight>(in, values, d, flags, direction);
    default:
      throw Error("the Hessian fit on meshes needs " + gradient_names(false));
  }
}

// METHODS.md §2 f'' item 2: the same estimator on |∇f|, projected on ∇f/|∇f|.
void twice(Gradient gradient, const FitInput& in, Derivatives& d,
           std::span<std::uint8_t> flags) {
  const std::size_t n = in.points.size();
  std::vector<float> hx(n), hy(n), hz(n);
  linear_fit(gradient, in, d.gradmag, hx, hy, hz, flags);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const double m = d.gradmag[i];
      d.d2[i] = m > 0.0 ? static_cast<float>((static_cast<double>(hx[i]) * d.gx[i] +
                                              static_cast<double>(hy[i]) * d.gy[i] +
                                              static_cast<double>(hz[i]) * d.gz[i]) /
                                             m)
                        : 0.0f;
    }
  });
}

}  // namespace

void second_derivative(Gradient gradient, SecondDerivative second, const FitInput& in,
                       std::span<const float> values, Derivatives& d,
                       std::span<std::uint8_t> flags, HessianDirection direction) {
  d.d2.assign(in.points.size(), 0.0f);
  switch (second) {
    case SecondDerivative::none:
      d.d2.clear();
      return;
    case SecondDerivative::laplacian:
      throw Error("laplacian f'' needs a grid; use twice or hessian");
    case SecondDerivative::twice:
      return twice(gradient, in, d, flags);
    case SecondDerivative::hessian:
      return hessian_fit(gradient, in, values, d, flags, direction);
  }
}

}  // namespace volsig::deriv::mesh
