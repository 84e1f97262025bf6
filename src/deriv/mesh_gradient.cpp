// SPDX-License-Identifier: MIT
// Mesh gradients (METHODS.md §2 "Unstructured grids"): per sample, the LS / WLS plane
// through the differences to its neighbours, (XᵀWX) β = XᵀW y, and the entry point
// mesh_derivatives that adds f'' (mesh_second.cpp).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "deriv/mesh_fit.hpp"
#include "volsig/error.hpp"
#include "volsig/huge_pages.hpp"

namespace volsig::deriv {
namespace mesh {
namespace {

// Solves the 3×3 system in scaled units; `ratio` receives λmin/λmax. Returns false
// (degenerate) when the ratio is below kDegenerateRatio, and then solves by pseudo-inverse
// instead, so that coplanar, collinear or too few neighbours give the minimum-norm
// gradient, never NaN.
bool solve3(const Eigen::Matrix3d& a, const Eigen::Vector3d& b, Eigen::Vector3d& x, double& ratio) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(a, Eigen::EigenvaluesOnly);  // closed form: cheap enough per sample
  const double lmax = eig.eigenvalues()(2), lmin = eig.eigenvalues()(0);
  ratio = lmax > 0.0 ? std::max(lmin, 0.0) / lmax : 0.0;
  if (lmax > 0.0 && lmin > kDegenerateRatio * lmax) {
    x = a.llt().solve(b);
    return true;
  }
  x.setZero();
  if (!(lmax > 0.0)) return false;
  eig.compute(a);  // iterative: accurate eigenvectors for the near-singular case
  const double lmax_full = eig.eigenvalues()(2);
  ratio = std::max(eig.eigenvalues()(0), 0.0) / lmax_full;
  for (int k = 0; k < 3; ++k) {
    const double l = eig.eigenvalues()(k);
    if (l > kDegenerateRatio * lmax_full) {
      const Eigen::Vector3d v = eig.eigenvectors().col(k);
      x += v * (v.dot(b) / l);
    }
  }
  return false;
}

template <class Weight>
bool plane_fit_with(const Neighbourhood& nb, Eigen::Vector3d& g, double& ratio) {
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (std::size_t j = 0; j < nb.size(); ++j) {
    const double w = Weight::weight(nb.d[j], nb.dc);
    const Eigen::Vector3d u(nb.ux[j], nb.uy[j], nb.uz[j]);
    a.noalias() += (w * u) * u.transpose();
    b += (w * nb.y[j]) * u;
  }
  // Fewer than 3 usable neighbours cannot fix a 3D gradient: always degenerate.
  g.setZero();
  ratio = 0.0;
  return nb.size() > 0 && solve3(a, b, g, ratio) && nb.size() >= 3;
}

// The fit for one weight choice, resolved once per call.
template <class Weight>
void linear_fit_with(const FitInput& in, std::span<const float> values, std::span<float> gx,
                     std::span<float> gy, std::span<float> gz, std::span<std::uint8_t> flags,
                     std::span<float> conditioning, std::span<const std::uint32_t> only) {
  const std::size_t n = only.empty() ? in.points.size() : only.size();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 512), [&](const auto& r) {
    Neighbourhood nb;
    for (std::size_t s = r.begin(); s != r.end(); ++s) {
      const std::size_t i = only.empty() ? s : only[s];
      gather(in, values, i, nb);
      Eigen::Vector3d g;
      double ratio = 0.0;
      const bool ok = plane_fit_with<Weight>(nb, g, ratio);
      if (!ok) flags[i] |= 1;
      if (!conditioning.empty()) conditioning[i] = static_cast<float>(nb.size() >= 3 ? ratio : 0.0);
      // Back from scaled offsets u = x/s: ∂f/∂x = (∂f/∂u)/s.
      gx[i] = static_cast<float>(g(0) / nb.scale);
      gy[i] = static_cast<float>(g(1) / nb.scale);
      gz[i] = static_cast<float>(g(2) / nb.scale);
    }
  });
}

// The wider neighbourhoods of the samples whose linear fit was ill-conditioned, and which
// one each sample uses (FitInput::level); they must outlive the fits that read them.
struct Widening {
  Neighbours ring[2];
  std::vector<std::uint8_t> level;
  std::size_t widened = 0;
};

// Refits each ill-conditioned sample on the mesh's 1-ring, then 2-ring (from the caller's
// neighbourhood kind on), and keeps a wider fit where it is better conditioned
// (docs/DERIVATIVES.md, "Ill-conditioned fits"). Stretched cells make a point's k nearest
// neighbours nearly collinear (Blunt Fin's boundary layer); its ring still holds the
// neighbours across the cells. A mesh without tets has no ring to widen to.
void widen(const TetMesh& mesh, Gradient gradient, std::span<const float> values, FitInput& in,
           Derivatives& d, std::span<std::uint8_t> flags, std::span<float> conditioning, Widening& wide) {
  const std::size_t n = mesh.points.size();
  std::vector<std::uint32_t> ill;
  for (std::size_t i = 0; i < n; ++i)
    if (conditioning[i] < kIllConditionedRatio) ill.push_back(static_cast<std::uint32_t>(i));
  if (ill.empty() || mesh.tets.empty() || in.neighbours.kind == NeighbourhoodKind::ring2) return;
  wide.level.assign(n, 0);
  in.level = wide.level;
  const int first = in.neighbours.kind == NeighbourhoodKind::knn ? 1 : 2;
  for (int rings = first; rings <= 2 && !ill.empty(); ++rings) {
    wide.ring[rings - 1] = ring_neighbours(mesh, rings);
    in.wider[static_cast<std::size_t>(rings - 1)] = &wide.ring[rings - 1];
    struct Before {
      float gx, gy, gz, conditioning;
      std::uint8_t flag, level;
    };
    std::vector<Before> before(ill.size());
    for (std::size_t s = 0; s < ill.size(); ++s) {
      const std::uint32_t i = ill[s];
      before[s] = {d.gx[i], d.gy[i], d.gz[i], conditioning[i], flags[i], wide.level[i]};
      flags[i] = 0;
      wide.level[i] = static_cast<std::uint8_t>(rings);
    }
    linear_fit(gradient, in, values, d.gx, d.gy, d.gz, flags, conditioning, ill);
    std::vector<std::uint32_t> still;
    for (std::size_t s = 0; s < ill.size(); ++s) {
      const std::uint32_t i = ill[s];
      if (!(conditioning[i] > before[s].conditioning)) {  // no better: the earlier fit stays
        d.gx[i] = before[s].gx, d.gy[i] = before[s].gy, d.gz[i] = before[s].gz;
        conditioning[i] = before[s].conditioning;
        flags[i] = before[s].flag;
        wide.level[i] = before[s].level;
      }
      if (conditioning[i] < kIllConditionedRatio) still.push_back(i);
    }
    ill = std::move(still);
  }
  wide.widened = static_cast<std::size_t>(
      std::count_if(wide.level.begin(), wide.level.end(), [](std::uint8_t l) { return l > 0; }));
}

// The quadratic fit needs 9 neighbours: a widened sample whose 1-ring is smaller (an even
// node of grid_to_tets has only its 6 axis neighbours) fits f'' on its 2-ring. Its
// gradient stays the 1-ring's.
void widen_for_quadratic(const TetMesh& mesh, FitInput& in, Widening& wide) {
  if (wide.level.empty() || in.wider[0] == nullptr) return;
  std::vector<std::uint32_t> small;
  for (std::size_t i = 0; i < wide.level.size(); ++i)
    if (wide.level[i] == 1 && in.wider[0]->of(i).size() < kQuadraticUnknowns)
      small.push_back(static_cast<std::uint32_t>(i));
  if (small.empty()) return;
  if (in.wider[1] == nullptr) {
    wide.ring[1] = ring_neighbours(mesh, 2);
    in.wider[1] = &wide.ring[1];
  }
  for (const std::uint32_t i : small) wide.level[i] = 2;
}

std::string grid_only_message() {
  return "this gradient estimator needs a grid; use " + gradient_names(false) + " on meshes";
}

}  // namespace

bool plane_fit(Gradient gradient, const Neighbourhood& nb, Vec3& g, double& ratio) {
  Eigen::Vector3d x;
  bool ok = false;
  switch (gradient) {
    case Gradient::knn_ls: ok = plane_fit_with<UnitWeight>(nb, x, ratio); break;
    case Gradient::knn_wls: ok = plane_fit_with<InverseDistanceWeight>(nb, x, ratio); break;
    case Gradient::knn_wls_dc: ok = plane_fit_with<ClosestOverDistanceWeight>(nb, x, ratio); break;
    default: throw Error(grid_only_message());
  }
  g = {x(0), x(1), x(2)};
  return ok;
}

void linear_fit(Gradient gradient, const FitInput& in, std::span<const float> values,
                std::span<float> gx, std::span<float> gy, std::span<float> gz,
                std::span<std::uint8_t> flags, std::span<float> conditioning,
                std::span<const std::uint32_t> only) {
  switch (gradient) {
    case Gradient::knn_ls:
      return linear_fit_with<UnitWeight>(in, values, gx, gy, gz, flags, conditioning, only);
    case Gradient::knn_wls:
      return linear_fit_with<InverseDistanceWeight>(in, values, gx, gy, gz, flags, conditioning, only);
    case Gradient::knn_wls_dc:
      return linear_fit_with<ClosestOverDistanceWeight>(in, values, gx, gy, gz, flags, conditioning, only);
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
  resize_on_huge_pages(d.gx, n), resize_on_huge_pages(d.gy, n), resize_on_huge_pages(d.gz, n),
      resize_on_huge_pages(d.gradmag, n);
  std::vector<std::uint8_t> flags(n, 0);
  FitInput in{mesh.points, neighbours};
  std::vector<float> conditioning(n);
  linear_fit(options.gradient, in, values, d.gx, d.gy, d.gz, flags, conditioning);
  Widening wide;
  widen(mesh, options.gradient, values, in, d, flags, conditioning, wide);
  d.widened = wide.widened;
  if (options.second == SecondDerivative::hessian) widen_for_quadratic(mesh, in, wide);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i)
      d.gradmag[i] = std::sqrt(d.gx[i] * d.gx[i] + d.gy[i] * d.gy[i] + d.gz[i] * d.gz[i]);
  });
  if (options.second != SecondDerivative::none)
    second_derivative(options.gradient, options.second, in, values, d, flags, direction);
  // A sample counts once however many of its fits needed the pseudo-inverse.
  d.degenerate = static_cast<std::size_t>(
      std::count_if(flags.begin(), flags.end(), [](std::uint8_t f) { return f != 0; }));
  if (!options.counted.empty()) {
    d.degenerate = d.widened = 0;
    for (const std::uint32_t i : options.counted) {
      d.degenerate += flags.at(i) != 0 ? 1 : 0;
      d.widened += !wide.level.empty() && wide.level[i] > 0 ? 1 : 0;
    }
  }
  return d;
}

}  // namespace mesh

Derivatives mesh_derivatives(const TetMesh& mesh, std::span<const float> values,
                             const Neighbours& neighbours, const MeshDerivativeOptions& options) {
  return mesh::derivatives(mesh, values, neighbours, options, mesh::kDefaultHessianDirection);
}

}  // namespace volsig::deriv
