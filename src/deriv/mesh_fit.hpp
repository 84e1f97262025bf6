// SPDX-License-Identifier: MIT
#pragma once
// Internal to the mesh derivative files: the per-sample least-squares fits on the
// differences to a sample's neighbours (METHODS.md §2 "Unstructured grids"), shared by
// mesh_gradient.cpp (linear fit, ∇f) and mesh_second.cpp (f'': twice and Hessian).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "volsig/derivatives.hpp"

namespace volsig::deriv::mesh {

// A 3×3 (or 9×9) normal matrix whose smallest/largest eigenvalue ratio (3×3) or
// reciprocal condition estimate (9×9) falls below this is solved by pseudo-inverse, and
// eigenvalues below this fraction of the largest are dropped from it. Offsets are scaled
// by the mean neighbour distance first, so a healthy neighbourhood sits near 1e-2 – 1e-4
// for the linear fit and far from this threshold; exactly coplanar or collinear
// neighbours reach ~1e-16 (rounding).
constexpr double kDegenerateRatio = 1e-10;

// Neighbour weights (METHODS.md §2), as functions of the neighbour's distance d and the
// closest non-zero neighbour distance dc, both divided by the mean neighbour distance.
// Zero-distance neighbours (duplicate points) never reach these: they carry no
// information about the gradient and would make 1/d infinite, so the fits skip them.
struct UnitWeight {
  static double weight(double, double) { return 1.0; }
};
struct InverseDistanceWeight {
  static double weight(double d, double) { return 1.0 / d; }
};
struct ClosestOverDistanceWeight {
  static double weight(double d, double dc) { return dc / d; }
};

// The inputs of every fit: the sample positions and their neighbourhoods.
struct FitInput {
  const std::vector<Vec3>& points;
  const Neighbours& neighbours;
};

// One sample's usable neighbourhood: offsets u_j = (p_j − p_i)/s and differences
// y_j = f_j − f_i, with s the mean distance of the non-duplicate neighbours (scaling keeps
// the normal matrices near unit size whatever the mesh's units, METHODS.md §2), the
// scaled distances and the scaled closest distance dc.
struct Neighbourhood {
  std::vector<double> ux, uy, uz, y, d;
  double scale = 1.0;
  double dc = 1.0;
  std::size_t size() const { return y.size(); }
};

inline void gather(const FitInput& in, std::span<const float> values, std::size_t i,
                   Neighbourhood& nb) {
  nb.ux.clear(), nb.uy.clear(), nb.uz.clear(), nb.y.clear(), nb.d.clear();
  nb.scale = 1.0, nb.dc = 1.0;
  const Vec3& p0 = in.points[i];
  const double f0 = values[i];
  double sum = 0.0, closest = 0.0;
  for (std::uint32_t j : in.neighbours.of(i)) {
    const double x = in.points[j][0] - p0[0], y = in.points[j][1] - p0[1],
                 z = in.points[j][2] - p0[2];
    const double dist = std::sqrt(x * x + y * y + z * z);
    if (dist == 0.0) continue;  // a duplicate point: skipped (see the weights above)
    nb.ux.push_back(x), nb.uy.push_back(y), nb.uz.push_back(z);
    nb.y.push_back(static_cast<double>(values[j]) - f0);
    nb.d.push_back(dist);
    sum += dist;
    closest = nb.d.size() == 1 ? dist : std::min(closest, dist);
  }
  if (nb.d.empty()) return;
  nb.scale = sum / static_cast<double>(nb.d.size());
  const double inv = 1.0 / nb.scale;
  for (std::size_t a = 0; a < nb.d.size(); ++a) {
    nb.ux[a] *= inv, nb.uy[a] *= inv, nb.uz[a] *= inv, nb.d[a] *= inv;
  }
  nb.dc = closest * inv;
}

// Per-sample linear LS / WLS gradient of `values` (METHODS.md §2) written to gx, gy, gz
// (sized by the caller); flags[i] |= 1 where sample i was solved by pseudo-inverse.
// `gradient` must be a mesh estimator (knn_ls, knn_wls, knn_wls_dc).
void linear_fit(Gradient gradient, const FitInput& in, std::span<const float> values,
                std::span<float> gx, std::span<float> gy, std::span<float> gz,
                std::span<std::uint8_t> flags);

// Where f'' = ĝᵀHĝ takes its direction ĝ from (METHODS.md §2, f'' item 3): the linear
// fit's gradient (the one reported as ∇f) or the quadratic fit's own gradient term.
// docs/DERIVATIVES.md "## Meshes" gives the measurement behind the default.
enum class HessianDirection { linear_fit, quadratic_fit };
constexpr HessianDirection kDefaultHessianDirection = HessianDirection::quadratic_fit;

// f'' per sample into d2 (sized by the caller), from the gradient already in d.
void second_derivative(Gradient gradient, SecondDerivative second, const FitInput& in,
                       std::span<const float> values, Derivatives& d,
                       std::span<std::uint8_t> flags,
                       HessianDirection direction = kDefaultHessianDirection);

// Same as mesh_derivatives, with the Hessian direction chosen explicitly (tests compare
// both choices on the sphere).
Derivatives derivatives(const TetMesh& mesh, std::span<const float> values,
                        const Neighbours& neighbours, const MeshDerivativeOptions& options,
                        HessianDirection direction);

}  // namespace volsig::deriv::mesh
