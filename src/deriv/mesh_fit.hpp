// SPDX-License-Identifier: MIT
#pragma once
// Internal to the mesh derivative files: the per-sample least-squares fits on the
// differences to a sample's neighbours (METHODS.md §2 "Unstructured grids"), shared by
// mesh_gradient.cpp (linear fit, ∇f) and mesh_second.cpp (f'': twice and Hessian).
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
