// SPDX-License-Identifier: MIT
#pragma once
// Internal to the mesh derivative files: the per-sample least-squares fits on the
// differences to a sample's neighbours (METHODS.md §2 "Unstructured grids"), shared by
// mesh_gradient.cpp (linear fit, ∇f) and mesh_second.cpp (f'': twice and Hessian).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "volsig/derivatives.hpp"

namespace volsig::deriv::mesh {

// A 3×3 (or 9×9) normal matrix whose smallest/largest eigenvalue ratio (3×3) or
// reciprocal condition estimate (9×9) falls below this is numerically singular: it is
// solved by pseudo-inverse, and eigenvalues below this fraction of the largest are dropped
// from it. Exactly coplanar or collinear neighbours reach ~1e-16 (rounding).
constexpr double kDegenerateRatio = 1e-10;

// The linear fit's 3×3 normal matrix, in offsets scaled by the mean neighbour distance, is
// ill-conditioned when its eigenvalue ratio falls below this: the neighbours spread at
// least 10 times less across one direction than along another. The sample's fits then
// move to the mesh's 1-ring, then 2-ring, wherever that is better conditioned
// (docs/DERIVATIVES.md, "Ill-conditioned fits", gives the measurements behind the value:
// every k-NN fit of the sphere meshes, Utah torso and Comb is above 3e-2). A 100:1
// boundary-layer cell's ring stays near 1e-4 and is solved as it is: its thin direction
// is the data's own.
constexpr double kIllConditionedRatio = 1e-2;

// The quadratic fit's 3 gradient terms and 6 distinct Hessian entries need at least 9
// neighbours.
constexpr std::size_t kQuadraticUnknowns = 9;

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

// The inputs of every fit: the sample positions and their neighbourhoods. A sample whose
// linear fit was ill-conditioned may use a wider neighbourhood for all its fits:
// wider[level[i] − 1] when level[i] > 0 (1: the mesh's 1-ring, 2: its 2-ring).
struct FitInput {
  const std::vector<Vec3>& points;
  const Neighbours& neighbours;
  std::array<const Neighbours*, 2> wider{nullptr, nullptr};
  std::span<const std::uint8_t> level{};

  std::span<const std::uint32_t> rows_of(std::size_t i) const {
    if (!level.empty() && level[i] > 0) return wider[level[i] - 1]->of(i);
    return neighbours.of(i);
  }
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

inline void gather(std::span<const Vec3> points, std::span<const std::uint32_t> rows,
                   std::span<const float> values, std::size_t i, Neighbourhood& nb) {
  nb.ux.clear(), nb.uy.clear(), nb.uz.clear(), nb.y.clear(), nb.d.clear();
  nb.scale = 1.0, nb.dc = 1.0;
  const Vec3& p0 = points[i];
  const double f0 = values[i];
  double sum = 0.0, closest = 0.0;
  for (std::uint32_t j : rows) {
    const double x = points[j][0] - p0[0], y = points[j][1] - p0[1],
                 z = points[j][2] - p0[2];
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

inline void gather(const FitInput& in, std::span<const float> values, std::size_t i,
                   Neighbourhood& nb) {
  gather(in.points, in.rows_of(i), values, i, nb);
}

// The plane fit of one gathered neighbourhood, in its scaled units (divide by nb.scale for
// world units); `ratio` receives the normal matrix's eigenvalue ratio. False where the fit
// was degenerate (fewer than 3 usable neighbours, or solved by pseudo-inverse).
bool plane_fit(Gradient gradient, const Neighbourhood& nb, Vec3& g, double& ratio);

// Per-sample linear LS / WLS gradient of `values` (METHODS.md §2) written to gx, gy, gz
// (sized by the caller); flags[i] |= 1 where sample i was solved by pseudo-inverse.
// `gradient` must be a mesh estimator (knn_ls, knn_wls, knn_wls_dc). When `conditioning`
// is not empty it receives each fit's eigenvalue ratio (0 for fewer than 3 neighbours);
// when `only` is not empty, only those samples are fitted.
void linear_fit(Gradient gradient, const FitInput& in, std::span<const float> values,
                std::span<float> gx, std::span<float> gy, std::span<float> gz,
                std::span<std::uint8_t> flags, std::span<float> conditioning = {},
                std::span<const std::uint32_t> only = {});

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
