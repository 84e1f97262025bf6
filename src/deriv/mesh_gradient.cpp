// SPDX-License-Identifier: MIT
// Mesh gradients (METHODS.md §2 "Unstructured grids"): per sample, the LS / WLS plane
// through the differences to its neighbours, (XᵀWX) β = XᵀW y, and the entry point
// mesh_derivatives that adds f'' (mesh_second.cpp).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Dense>
#include <algorithm>
#include <string>

#include "deriv/mesh_fit.hpp"
#include "volsig/error.hpp"

namespace volsig::deriv {
namespace mesh {
namespace {

// Solves the 3×3 system in scaled units. Returns false (degenerate) when the eigenvalue
// ratio is below kDegenerateRatio, and then solves by pseudo-inverse instead, so that
// coplanar, collinear or too few neighbours give the minimum-norm gradient, never NaN.
bool solve3(const Eigen::Matrix3d& a, const Eigen::Vector3d& b, Eigen::Vector3d& x) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(a, Eigen::EigenvaluesOnly);  // closed form: cheap enough per sample
  const double lmax = eig.eigenvalues()(2), lmin = eig.eigenvalues()(0);
  if (lmax > 0.0 && lmin > kDegenerateRatio * lmax) {
    x = a.llt().solve(b);
    return true;
  }
  x.setZero();
  if (!(lmax > 0.0)) return false;
  eig.compute(a);  // iterative: accurate eigenvectors for the near-singular case
  const double lmax_full = eig.eigenvalues()(2);
  for (int k = 0; k < 3; ++k) {
    const double l = eig.eigenvalues()(k);
    if (l > kDegenerateRatio * lmax_full) {
      const Eigen::Vector3d v = eig.eigenvectors().col(k);
      x += v * (v.dot(b) / l);
    }
  }
  return false;
}

// The fit for one weight choice, resolved once per call.
template <class Weight>
void linear_fit_with(const FitInput& in, std::span<const float> values, std::span<float> gx,
                     std::span<float> gy, std::span<float> gz,
                     std::span<std::uint8_t> flags) {
  const std::size_t n = in.points.size();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 512), [&](const auto& r) {
    Neighbourhood nb;
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      gather(in, values, i, nb);
      Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
      Eigen::Vector3d b = Eigen::Vector3d::Zero();
      for (std::size_t j = 0; j < nb.size(); ++j) {
        const double w = Weight::weight(nb.d[j], nb.dc);
        const Eigen::Vector3d u(nb.ux[j], nb.uy[j], nb.uz[j]);
        a.noalias() += (w * u) * u.transpose();
        b += (w * nb.y[j]) * u;
      }
      // Fewer than 3 usable neighbours cannot fix a 3D gradient: always degenerate.
      Eigen::Vector3d g = Eigen::Vector3d::Zero();
      const bool ok = nb.size() > 0 && solve3(a, b, g) && nb.size() >= 3;
      if (!ok) flags[i] |= 1;
      // Back from scaled offsets u = x/s: ∂f/∂x = (∂f/∂u)/s.
      gx[i] = static_cast<float>(g(0) / nb.scale);
      gy[i] = static_cast<float>(g(1) / nb.scale);
      gz[i] = static_cast<float>(g(2) / nb.scale);
    }
  });
}

std::string grid_only_message() {
  return "this gradient estimator needs a grid; use " + gradient_names(false) + " on meshes";
}

}  // namespace

void linear_fit(Gradient gradient, const FitInput& in, std::span<const float> values,
                std::span<float> gx, std::span<float> gy, std::span<float> gz,
                std::span<std::uint8_t> flags) {
  switch (gradient) {
    case Gradient::knn_ls:
      return linear_fit_with<UnitWeight>(in, values, gx, gy, gz, flags);
    case Gradient::knn_wls:
      return linear_fit_with<InverseDistanceWeight>(in, values, gx, gy, gz, flags);
    case Gradient::knn_wls_dc:
      return linear_fit_with<ClosestOverDistanceWeight>(in, values, gx, gy, gz, flags);
    default:
      throw Error(grid_only_message());
  }
}

Derivatives derivatives(const TetMesh& mesh, std::span<const float> values,
                        const Neighbours& neighbours, const MeshDerivativeOptions& options,
                        HessianDirection direction) {
  const std::size_t n = mesh.points.size();
  if (values.size() != n)
    throw Error("mesh derivatives: " + std::to_string(values.size()) + " values for " +
                std::to_string(n) + " points");
  if (neighbours.size() != n)
    throw Error("mesh derivatives: neighbourhoods for " + std::to_string(neighbours.size()) +
                " points, the mesh has " + std::to_string(n));
  if (options.gradient != Gradient::knn_ls && options.gradient != Gradient::knn_wls &&
      options.gradient != Gradient::knn_wls_dc)
    throw Error(grid_only_message());
  if (options.second == SecondDerivative::laplacian)
    throw Error("laplacian f'' needs a grid; use twice or hessian");

  Derivatives d;
  d.gx.resize(n), d.gy.resize(n), d.gz.resize(n), d.gradmag.resize(n);
  std::vector<std::uint8_t> flags(n, 0);
  const FitInput in{mesh.points, neighbours};
  linear_fit(options.gradient, in, values, d.gx, d.gy, d.gz, flags);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i)
      d.gradmag[i] = std::sqrt(d.gx[i] * d.gx[i] + d.gy[i] * d.gy[i] + d.gz[i] * d.gz[i]);
  });
  if (options.second != SecondDerivative::none)
    second_derivative(options.gradient, options.second, in, values, d, flags, direction);
  // A sample counts once however many of its fits needed the pseudo-inverse.
  d.degenerate = static_cast<std::size_t>(
      std::count_if(flags.begin(), flags.end(), [](std::uint8_t f) { return f != 0; }));
  return d;
}

}  // namespace mesh

Derivatives mesh_derivatives(const TetMesh& mesh, std::span<const float> values,
                             const Neighbours& neighbours, const MeshDerivativeOptions& options) {
  return mesh::derivatives(mesh, values, neighbours, options, mesh::kDefaultHessianDirection);
}

}  // namespace volsig::deriv
