// SPDX-License-Identifier: MIT
// Marschner & Lobb (1994) test signal against values worked out by hand, and its grid.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "volsig/error.hpp"
#include "volsig/synth.hpp"

namespace {

using volsig::synth::marschner_lobb;

// ρ = (1 − sin(πz/2) + α(1 + ρ_r(r))) / (2(1 + α)), ρ_r(r) = cos(2π·6·cos(πr/2)),
// α = ¼, so the denominator is 2.5. Rounding of π-multiples leaves ~1e-15.
TEST(MarschnerLobb, ValuesWorkedOutByHand) {
  // (0,0,0): r = 0, cos(0) = 1, ρ_r = cos(12π) = 1; sin(0) = 0 → (1 + ¼·2) / 2.5 = 0.6.
  EXPECT_NEAR(marschner_lobb({0, 0, 0}), 0.6, 1e-14);
  // (0,0,1): sin(π/2) = 1, ρ_r = 1 → (1 − 1 + ½) / 2.5 = 0.2.
  EXPECT_NEAR(marschner_lobb({0, 0, 1}), 0.2, 1e-14);
  // (0,0,−1): sin(−π/2) = −1 → (2 + ½) / 2.5 = 1, the maximum.
  EXPECT_NEAR(marschner_lobb({0, 0, -1}), 1.0, 1e-14);
  // (1,0,0): r = 1, cos(π/2) = 0, ρ_r = cos(0) = 1; z = 0 → 1.5 / 2.5 = 0.6.
  EXPECT_NEAR(marschner_lobb({1, 0, 0}), 0.6, 1e-14);
  // (0, ⅔, ⅓): cos(π/3) = ½, ρ_r = cos(6π) = 1; sin(π/6) = ½ → (½ + ½) / 2.5 = 0.4.
  EXPECT_NEAR(marschner_lobb({0, 2.0 / 3.0, 1.0 / 3.0}), 0.4, 1e-14);
  // r with cos(πr/2) = 1/12: ρ_r = cos(π) = −1, so the α term vanishes; z = 0 → 1/2.5.
  const double r = 2.0 / std::numbers::pi * std::acos(1.0 / 12.0);
  EXPECT_NEAR(marschner_lobb({r / std::sqrt(2.0), r / std::sqrt(2.0), 0}), 0.4, 1e-13);
  // z = 1 and ρ_r = −1 together: the minimum, 0.
  EXPECT_NEAR(marschner_lobb({r, 0, 1}), 0.0, 1e-13);
  // Rotational symmetry about the z axis.
  EXPECT_NEAR(marschner_lobb({0.3, 0.4, 0.2}), marschner_lobb({0.5, 0, 0.2}), 1e-15);
}

TEST(MarschnerLobb, GridSpansMinusOneToOneWithinRange) {
  const volsig::Dataset d = volsig::synth::marschner_lobb_grid(41);
  d.validate();
  const volsig::GridGeometry& g = d.grid();
  EXPECT_EQ(g.dims, (volsig::Index3{41, 41, 41}));
  EXPECT_EQ(g.origin, (volsig::Vec3{-1, -1, -1}));
  EXPECT_DOUBLE_EQ(g.spacing[2], 0.05);
  for (double c : g.position(40, 40, 40)) EXPECT_NEAR(c, 1.0, 1e-14);
  ASSERT_EQ(d.steps.size(), 1u);
  const volsig::ScalarField& f = d.steps[0];
  EXPECT_EQ(f.name, "marschner_lobb");
  ASSERT_EQ(f.values.size(), g.node_count());
  EXPECT_NEAR(f.values[g.index(20, 20, 20)], 0.6f, 1e-7);  // the origin node
  EXPECT_NEAR(f.values[g.index(20, 20, 40)], 0.2f, 1e-7);  // (0,0,1)
  EXPECT_NEAR(f.values[g.index(20, 20, 0)], 1.0f, 1e-7);   // (0,0,−1)
  for (std::int64_t k = 0; k < 41; k += 5)
    for (std::int64_t j = 0; j < 41; j += 3)
      for (std::int64_t i = 0; i < 41; i += 7)
        ASSERT_EQ(f.values[g.index(i, j, k)],
                  static_cast<float>(marschner_lobb(g.position(i, j, k))));
  EXPECT_GE(f.stats.min, 0.0);
  EXPECT_LE(f.stats.max, 1.0);
  EXPECT_EQ(f.stats.finite, g.node_count());
  EXPECT_THROW(volsig::synth::marschner_lobb_grid(1), volsig::Error);
}

}  // namespace
