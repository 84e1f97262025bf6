// SPDX-License-Identifier: MIT
// The deriv layer's tables of names: derivative estimators (METHODS.md §2), mesh
// neighbourhoods (§2) and smoothing kernels (§3). The CLI's choices, the server's API and
// the docs all list from these tables, through volsig/registry.hpp.
#include <algorithm>
#include <array>
#include <string>

#include "volsig/derivatives.hpp"
#include "volsig/neighbours.hpp"
#include "volsig/smoothing.hpp"

namespace volsig::deriv {

namespace {

constexpr std::array<GradientInfo, 10> kGradients{{
    {Gradient::central, "central", true, "central differences, one-sided at the borders"},
    {Gradient::prewitt, "prewitt", true, "3D Prewitt, 27 points (edge-replicated borders)"},
    {Gradient::sobel, "sobel", true, "3D Sobel, 27 points, (1 2 1)x(1 2 1) smoothing"},
    {Gradient::ls6, "ls6", true, "least squares over the 6 axis neighbours"},
    {Gradient::ls26, "ls26", true, "least squares over the 26 neighbours"},
    {Gradient::wls, "wls", true, "weighted least squares over the 26 neighbours, w = 1/d"},
    {Gradient::wls_dc, "wls-dc", true, "weighted least squares over the 26 neighbours, w = d_c/d"},
    {Gradient::knn_ls, "knn-ls", false, "least squares over the k nearest neighbours (meshes)"},
    {Gradient::knn_wls, "knn-wls", false, "weighted least squares, w = 1/d, k nearest (meshes)"},
    {Gradient::knn_wls_dc, "knn-wls-dc", false,
     "weighted least squares, w = d_c/d, k nearest (meshes)"},
}};
static_assert(kGradients.size() == static_cast<std::size_t>(Gradient::knn_wls_dc) + 1,
              "every Gradient enumerator needs exactly one row in kGradients");

constexpr std::array<SecondDerivativeInfo, 3> kSeconds{{
    {SecondDerivative::laplacian, "laplacian", true, false,
     "27-point Laplacian (grids; an f'' estimate by METHODS.md's decision)"},
    {SecondDerivative::twice, "twice", true, true,
     "the gradient estimator applied twice: grad|grad f| . grad f/|grad f|"},
    {SecondDerivative::hessian, "hessian", true, true,
     "g^T H g/|g|^2 from second-difference stencils (grids) or a quadratic LS fit (meshes)"},
}};
static_assert(kSeconds.size() == static_cast<std::size_t>(SecondDerivative::hessian),
              "every SecondDerivative enumerator but `none` needs exactly one row in kSeconds");

constexpr std::array<NeighbourhoodInfo, 3> kNeighbourhoods{{
    {NeighbourhoodKind::knn, "knn", "the k nearest neighbours (k-d tree), the sample itself excluded"},
    {NeighbourhoodKind::ring1, "ring1", "the points sharing a tet edge with the sample (the 1-ring)"},
    {NeighbourhoodKind::ring2, "ring2", "the 1-ring and the 1-rings of its points (the 2-ring)"},
}};
static_assert(kNeighbourhoods.size() == static_cast<std::size_t>(NeighbourhoodKind::ring2) + 1,
              "every NeighbourhoodKind enumerator needs exactly one row in kNeighbourhoods");

constexpr std::array<SmoothingInfo, 2> kSmoothing{{
    {GridKernel::gaussian, "gaussian", true,
     "separable Gaussian (grids, in samples); Gaussian-weighted mean over the neighbours "
     "(meshes, in mean edge lengths)"},
    {GridKernel::small3, "small3", false, "3x3x3 binomial, (1 2 1)/4 per axis"},
}};
static_assert(kSmoothing.size() == static_cast<std::size_t>(GridKernel::small3) + 1,
              "every GridKernel enumerator needs exactly one row in kSmoothing");

constexpr bool rows_in_enum_order() {
  for (std::size_t i = 0; i < kGradients.size(); ++i)
    if (static_cast<std::size_t>(kGradients[i].id) != i) return false;
  for (std::size_t i = 0; i < kSeconds.size(); ++i)
    if (static_cast<std::size_t>(kSeconds[i].id) != i + 1) return false;
  for (std::size_t i = 0; i < kNeighbourhoods.size(); ++i)
    if (static_cast<std::size_t>(kNeighbourhoods[i].id) != i) return false;
  for (std::size_t i = 0; i < kSmoothing.size(); ++i)
    if (static_cast<std::size_t>(kSmoothing[i].id) != i) return false;
  return true;
}
static_assert(rows_in_enum_order(),
              "registry rows must follow the enum order (gradient_name "
              "indexes kGradients by enumerator)");

// The row whose name is `name`, or nullptr.
template <typename Row, std::size_t N>
const Row* find_row(const std::array<Row, N>& rows, std::string_view name) {
  const auto it = std::find_if(rows.begin(), rows.end(), [&](const Row& r) { return r.name == name; });
  return it == rows.end() ? nullptr : &*it;
}

constexpr std::string_view kNoSecondDerivative = "none";

}  // namespace

std::span<const GradientInfo> gradient_registry() { return kGradients; }

std::optional<Gradient> parse_gradient(std::string_view name) {
  if (const auto* row = find_row(kGradients, name)) return row->id;
  return std::nullopt;
}

std::string_view gradient_name(Gradient g) { return kGradients[static_cast<std::size_t>(g)].name; }

std::span<const SecondDerivativeInfo> second_derivative_registry() { return kSeconds; }

std::optional<SecondDerivative> parse_second_derivative(std::string_view name) {
  if (name == kNoSecondDerivative) return SecondDerivative::none;
  if (const auto* row = find_row(kSeconds, name)) return row->id;
  return std::nullopt;
}

std::string_view second_derivative_name(SecondDerivative s) {
  if (s == SecondDerivative::none) return kNoSecondDerivative;
  return kSeconds[static_cast<std::size_t>(s) - 1].name;
}

std::string gradient_names(bool for_grids, std::string_view separator) {
  std::string out;
  for (const GradientInfo& g : kGradients) {
    if (g.for_grids != for_grids) continue;
    if (!out.empty()) out += separator;
    out += g.name;
  }
  return out;
}

std::span<const NeighbourhoodInfo> neighbourhood_registry() { return kNeighbourhoods; }

std::optional<NeighbourhoodKind> parse_neighbourhood(std::string_view name) {
  if (const auto* row = find_row(kNeighbourhoods, name)) return row->id;
  return std::nullopt;
}

std::string_view neighbourhood_name(NeighbourhoodKind kind) {
  return kNeighbourhoods[static_cast<std::size_t>(kind)].name;
}

std::span<const SmoothingInfo> smoothing_registry() { return kSmoothing; }

std::optional<GridKernel> parse_smoothing(std::string_view name) {
  if (const auto* row = find_row(kSmoothing, name)) return row->id;
  return std::nullopt;
}

std::string_view smoothing_name(GridKernel kernel) {
  return kSmoothing[static_cast<std::size_t>(kernel)].name;
}

}  // namespace volsig::deriv
