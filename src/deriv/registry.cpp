// SPDX-License-Identifier: MIT
// The one registry of derivative estimator names (STYLE.md habit 5): the CLI's choices, the
// server's API and the docs all list from these two tables (METHODS.md §2).
#include <algorithm>
#include <array>

#include "volsig/derivatives.hpp"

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

constexpr bool rows_in_enum_order() {
  for (std::size_t i = 0; i < kGradients.size(); ++i)
    if (static_cast<std::size_t>(kGradients[i].id) != i) return false;
  for (std::size_t i = 0; i < kSeconds.size(); ++i)
    if (static_cast<std::size_t>(kSeconds[i].id) != i + 1) return false;
  return true;
}
static_assert(rows_in_enum_order(),
              "registry rows must follow the enum order (gradient_name "
              "indexes kGradients by enumerator)");

}  // namespace

std::span<const GradientInfo> gradient_registry() { return kGradients; }

std::optional<Gradient> parse_gradient(std::string_view name) {
  const auto it = std::find_if(kGradients.begin(), kGradients.end(),
                               [&](const GradientInfo& g) { return g.name == name; });
  if (it == kGradients.end()) return std::nullopt;
  return it->id;
}

std::string_view gradient_name(Gradient g) { return kGradients[static_cast<std::size_t>(g)].name; }

std::span<const SecondDerivativeInfo> second_derivative_registry() { return kSeconds; }

std::optional<SecondDerivative> parse_second_derivative(std::string_view name) {
  if (name == "none") return SecondDerivative::none;
  const auto it = std::find_if(kSeconds.begin(), kSeconds.end(),
                               [&](const SecondDerivativeInfo& s) { return s.name == name; });
  if (it == kSeconds.end()) return std::nullopt;
  return it->id;
}

}  // namespace volsig::deriv
