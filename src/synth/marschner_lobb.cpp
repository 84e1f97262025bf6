// SPDX-License-Identifier: MIT
// The Marschner & Lobb (1994) test signal ("An evaluation of reconstruction filters for
// volume rendering", IEEE Visualization '94), on [−1,1]³:
//   ρ(x,y,z) = (1 − sin(πz/2) + α (1 + ρ_r(√(x²+y²)))) / (2 (1 + α)),
//   ρ_r(r)   = cos(2π f_M cos(πr/2)),   f_M = 6, α = 0.25.
// Its range is [0, 1]: the numerator runs from 1 − 1 + 0 = 0 to 1 + 1 + 2α = 2(1 + α).
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "volsig/error.hpp"
#include "volsig/synth.hpp"

namespace volsig::synth {

namespace {
constexpr double kFM = 6.0;
constexpr double kAlpha = 0.25;
}  // namespace

double marschner_lobb(const Vec3& p) {
  constexpr double pi = std::numbers::pi;
  const double r = std::sqrt(p[0] * p[0] + p[1] * p[1]);
  const double rho_r = std::cos(2.0 * pi * kFM * std::cos(pi * r / 2.0));
  return (1.0 - std::sin(pi * p[2] / 2.0) + kAlpha * (1.0 + rho_r)) / (2.0 * (1.0 + kAlpha));
}

Dataset marschner_lobb_grid(std::int64_t n) {
  if (n < 2) throw Error("", "n", "expected a grid size ≥ 2, got " + std::to_string(n));
  const GridGeometry g = cube_grid(n, -1.0, 1.0);

  ScalarField field;
  field.name = "marschner_lobb";
  field.original_type = ScalarType::f32;
  std::vector<float>& out = field.values.own();
  out.resize(g.node_count());
  for (std::int64_t k = 0; k < n; ++k)
    for (std::int64_t j = 0; j < n; ++j)
      for (std::int64_t i = 0; i < n; ++i)
        out[g.index(i, j, k)] = static_cast<float>(marschner_lobb(g.position(i, j, k)));
  update_stats(field);

  Dataset d;
  d.geometry = g;
  d.steps.push_back(std::move(field));
  d.source = "synthetic Marschner-Lobb (f_M=6, alpha=0.25, " + std::to_string(n) + "^3)";
  return d;
}

}  // namespace volsig::synth
