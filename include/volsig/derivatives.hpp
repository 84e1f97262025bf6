// SPDX-License-Identifier: MIT
#pragma once
// Derivative estimators (METHODS.md §2): per sample ∇f, |∇f| and f'' (the second
// directional derivative along ∇f), on regular grids and on tetrahedral meshes.
// All multi-threaded (oneTBB) and deterministic for any thread count.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "volsig/geometry.hpp"
#include "volsig/neighbours.hpp"

namespace volsig::deriv {

// Gradient estimators. Grids: central differences (one-sided at borders), 3D Prewitt and
// Sobel (27 points), least squares over the 6 and the 26 neighbours, weighted LS over the
// 26 with w = 1/d (wls) and w = d_c/d (wls_dc). Meshes: LS / WLS over a neighbourhood.
enum class Gradient { central, prewitt, sobel, ls6, ls26, wls, wls_dc, knn_ls, knn_wls, knn_wls_dc };
// f'' estimators: 27-point Laplacian (grids), the gradient estimator applied twice
// (f'' = ∇|∇f| · ∇f/|∇f|), and the Hessian path (f'' = gᵀHg/|g|²; grids: second-difference
// stencils; meshes: quadratic LS fit). f'' = 0 where |∇f| = 0.
enum class SecondDerivative { none, laplacian, twice, hessian };

// The one registry of names (CLI choices, docs, server API all list from it).
struct GradientInfo {
  Gradient id;
  std::string_view name;  // "central", "prewitt", ..., "knn-wls-dc"
  bool for_grids;         // false: meshes only
  std::string_view summary;
};
std::span<const GradientInfo> gradient_registry();
std::optional<Gradient> parse_gradient(std::string_view name);
std::string_view gradient_name(Gradient g);
struct SecondDerivativeInfo {
  SecondDerivative id;
  std::string_view name;  // "laplacian", "twice", "hessian"
  bool for_grids, for_meshes;
  std::string_view summary;
};
std::span<const SecondDerivativeInfo> second_derivative_registry();
// Also takes "none" (no f''), which has no row in the registry.
std::optional<SecondDerivative> parse_second_derivative(std::string_view name);
std::string_view second_derivative_name(SecondDerivative s);  // "none" for none
// The registry's names of the gradient estimators for grids (for_grids) or for meshes,
// joined by `separator`: for error messages that list the alternatives.
std::string gradient_names(bool for_grids, std::string_view separator = ", ");

struct Derivatives {
  std::vector<float> gx, gy, gz;  // ∇f per sample
  std::vector<float> gradmag;     // |∇f|
  std::vector<float> d2;          // f'' (empty when SecondDerivative::none)
  std::size_t degenerate = 0;     // mesh neighbourhoods solved by pseudo-inverse
  std::size_t widened = 0;        // mesh samples fitted on their 1- or 2-ring instead
                                  // (their k-NN fit was ill-conditioned)
};

struct GridDerivativeOptions {
  Gradient gradient = Gradient::prewitt;
  SecondDerivative second = SecondDerivative::hessian;
};
// Derivatives are taken along the grid axes with the real spacing and ∇f is returned in
// world coordinates (rotated by the direction matrix). Borders and the anisotropic
// Laplacian: docs/DERIVATIVES.md. Throws volsig::Error for a mesh-only estimator, a size
// mismatch, non-positive spacing or a direction matrix that is not orthonormal.
Derivatives grid_derivatives(const GridGeometry& grid, std::span<const float> values,
                             const GridDerivativeOptions& options);

struct MeshDerivativeOptions {
  Gradient gradient = Gradient::knn_wls;
  SecondDerivative second = SecondDerivative::hessian;
  // Not empty: Derivatives::degenerate and widened count these samples only (a distributed
  // block's own points among its ghosts).
  std::span<const std::uint32_t> counted{};
};
// `neighbours` come from knn_neighbours / ring_neighbours over mesh.points.
Derivatives mesh_derivatives(const TetMesh& mesh, std::span<const float> values,
                             const Neighbours& neighbours, const MeshDerivativeOptions& options);

}  // namespace volsig::deriv
