// SPDX-License-Identifier: MIT
// Grid gradient estimators (METHODS.md §2): polynomials they must reproduce, identities
// between them, the blurred sphere against its analytic gradient (§9, §10), determinism.
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "deriv/grid_fields.hpp"
#include "support/test_support.hpp"
#include "volsig/derivatives.hpp"
#include "volsig/error.hpp"
#include "volsig/synth.hpp"

namespace volsig::test {
namespace {

using deriv::Gradient;
using deriv::SecondDerivative;

const Vec3 kAniso{0.5, 1.0, 2.0};

deriv::Derivatives gradient_of(const GridGeometry& g, std::span<const float> v, Gradient e) {
  return deriv::grid_derivatives(g, v, {.gradient = e, .second = SecondDerivative::none});
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

TEST(GridGradientRegistry, NamesRoundTripAndGridFlags) {
  for (const auto& info : deriv::gradient_registry()) {
    EXPECT_EQ(deriv::parse_gradient(info.name), info.id) << info.name;
    EXPECT_EQ(deriv::gradient_name(info.id), info.name);
    EXPECT_EQ(info.for_grids, info.name.substr(0, 4) != "knn-") << info.name;
  }
  EXPECT_EQ(grid_gradients().size(), 7u);
  EXPECT_FALSE(deriv::parse_gradient("Prewitt"));
  for (const auto& s : deriv::second_derivative_registry())
    EXPECT_EQ(deriv::parse_second_derivative(s.name), s.id);
  EXPECT_EQ(deriv::parse_second_derivative("hessian"), SecondDerivative::hessian);
  EXPECT_FALSE(deriv::parse_second_derivative("bogus"));
}

// Every estimator is exact for f = c + a·x on any spacing at interior nodes: all of them
// are antisymmetric filters normalised so that Σ w_n x_n = e_axis. Central and the LS
// family are exact at the borders too (one-sided / LS over the neighbours that exist);
// Prewitt and Sobel replicate the edge, which halves the normal component there.
TEST(GridGradient, LinearFieldsExactOnAnisotropicGrid) {
  const auto g = make_grid({9, 8, 7}, kAniso, {-1.0, 0.5, -3.0});
  const Vec3 a{1.5, -2.0, 0.75};
  const auto v =
      sample(g, [&](const Vec3& p) { return 0.3 + a[0] * p[0] + a[1] * p[1] + a[2] * p[2]; });
  const double tol = 2e-5;  // |f| ≲ 10 in float: ~1e-6 per value, over spacings ≥ 0.5
  for (const Gradient e : grid_gradients()) {
    const bool exact_borders = e != Gradient::prewitt && e != Gradient::sobel;
    const auto d = gradient_of(g, v, e);
    for (std::int64_t k = 0; k < 7; ++k)
      for (std::int64_t j = 0; j < 8; ++j)
        for (std::int64_t i = 0; i < 9; ++i) {
          if (!exact_borders && !interior(g, i, j, k)) continue;
          const std::size_t n = g.index(i, j, k);
          ASSERT_NEAR(d.gx[n], a[0], tol)
              << deriv::gradient_name(e) << " " << i << "," << j << "," << k;
          ASSERT_NEAR(d.gy[n], a[1], tol) << deriv::gradient_name(e);
          ASSERT_NEAR(d.gz[n], a[2], tol) << deriv::gradient_name(e);
        }
  }
  // The documented Prewitt border: f[−1] := f[0] turns (f[1] − f[−1])/2h into (f[1] − f[0])/2h.
  const auto p = gradient_of(g, v, Gradient::prewitt);
  EXPECT_NEAR(p.gx[g.index(0, 3, 3)], a[0] / 2, tol);
  EXPECT_NEAR(p.gy[g.index(0, 3, 3)], a[1], tol);
}

// Quadratics, f = c + a·x + ½ xᵀHx, at interior nodes: every grid estimator is
// g = Σ_n c_n (f_n − f_c) with c_{−n} = −c_n (an antisymmetric stencil on a symmetric
// neighbourhood). The quadratic part ½ x_nᵀHx_n is even in n, so it cancels pairwise, and
// the linear part is reproduced as above: central differences (and LS6, which is the same
// filter) are exact for quadratics; so are the 27-point ones (Prewitt, Sobel, LS/WLS over
// the 26 neighbours), whose symmetric cross-section averages of the exact, linear ∂f/∂x
// return its centre value.
TEST(GridGradient, QuadraticsExactAtInteriorNodes) {
  const auto g = make_grid({8, 9, 10}, kAniso, {-2.0, -4.0, -9.0});
  const auto f = [](const Vec3& p) {
    const double x = p[0], y = p[1], z = p[2];
    return 0.5 + x - 0.5 * y + 0.25 * z + 0.3 * x * x - 0.2 * y * y + 0.05 * z * z + 0.4 * x * y -
           0.1 * x * z + 0.15 * y * z;
  };
  const auto grad = [](const Vec3& p) {
    const double x = p[0], y = p[1], z = p[2];
    return Vec3{1 + 0.6 * x + 0.4 * y - 0.1 * z, -0.5 - 0.4 * y + 0.4 * x + 0.15 * z,
                0.25 + 0.1 * z - 0.1 * x + 0.15 * y};
  };
  const auto v = sample(g, f);
  for (const Gradient e : grid_gradients()) {
    const auto d = gradient_of(g, v, e);
    for (std::int64_t k = 1; k < 9; ++k)
      for (std::int64_t j = 1; j < 8; ++j)
        for (std::int64_t i = 1; i < 7; ++i) {
          const Vec3 a = grad(g.position(i, j, k));
          const std::size_t n = g.index(i, j, k);
          ASSERT_NEAR(d.gx[n], a[0], 3e-5) << deriv::gradient_name(e);
          ASSERT_NEAR(d.gy[n], a[1], 3e-5) << deriv::gradient_name(e);
          ASSERT_NEAR(d.gz[n], a[2], 3e-5) << deriv::gradient_name(e);
        }
  }
}

// METHODS.md §2: LS over the 6 axis neighbours equals central differences. Its normal
// matrix is diagonal (the axis offsets are orthogonal), so each component is the 1D LS
// slope: (f[i+1] − f[i−1])/2h inside, (f[1] − f[0])/h where only one neighbour exists.
// With power-of-two spacings both come out bit for bit; otherwise within float rounding.
TEST(GridGradient, Ls6EqualsCentralEverywhere) {
  for (const Vec3 h : {kAniso, Vec3{0.3, 0.7, 1.1}}) {
    const auto g = make_grid({7, 6, 5}, h);
    const auto v = white_noise(g.node_count(), 11);
    const auto c = gradient_of(g, v, Gradient::central), l = gradient_of(g, v, Gradient::ls6);
    for (std::size_t n = 0; n < v.size(); ++n) {
      if (h == kAniso) {
        ASSERT_EQ(c.gx[n], l.gx[n]);
        ASSERT_EQ(c.gy[n], l.gy[n]);
        ASSERT_EQ(c.gz[n], l.gz[n]);
      } else {
        ASSERT_FLOAT_EQ(c.gx[n], l.gx[n]);
        ASSERT_FLOAT_EQ(c.gy[n], l.gy[n]);
        ASSERT_FLOAT_EQ(c.gz[n], l.gz[n]);
      }
    }
  }
}

// On the full 26-neighbourhood the LS normal matrix is diagonal with M_xx = 18 h_x², and
// each of the 9 neighbours at i+1 gets h_x/M_xx = 1/(18 h_x): ordinary LS over the 26
// neighbours *is* 3D Prewitt at interior nodes, whatever the spacing.
TEST(GridGradient, Ls26IsPrewittAtInteriorNodes) {
  const auto g = make_grid({7, 6, 5}, kAniso);
  const auto v = white_noise(g.node_count(), 12);
  const auto p = gradient_of(g, v, Gradient::prewitt), l = gradient_of(g, v, Gradient::ls26);
  for (std::int64_t k = 1; k < 4; ++k)
    for (std::int64_t j = 1; j < 5; ++j)
      for (std::int64_t i = 1; i < 6; ++i) {
        const std::size_t n = g.index(i, j, k);
        ASSERT_NEAR(p.gx[n], l.gx[n], 1e-5);
        ASSERT_NEAR(p.gy[n], l.gy[n], 1e-5);
        ASSERT_NEAR(p.gz[n], l.gz[n], 1e-5);
      }
}

// WLS is invariant to a common factor in the weights, and w = d_c/d is w = 1/d times the
// node's constant d_c: wls and wls-dc are the same estimator up to float rounding. The
// three 26-neighbour LS variants coincide on linear fields at every node (all exact), but
// differ on general data (different weights).
TEST(GridGradient, LeastSquaresVariantsCoincideOnLinearFields) {
  const auto g = make_grid({6, 7, 5}, kAniso);
  const auto lin = sample(g, [](const Vec3& p) { return 2.0 - p[0] + 0.5 * p[1] + 0.25 * p[2]; });
  const auto noise = white_noise(g.node_count(), 13);
  const auto a = gradient_of(g, lin, Gradient::ls26), b = gradient_of(g, lin, Gradient::wls),
             c = gradient_of(g, lin, Gradient::wls_dc);
  for (std::size_t n = 0; n < lin.size(); ++n) {
    ASSERT_NEAR(a.gx[n], b.gx[n], 1e-5);
    ASSERT_NEAR(b.gx[n], c.gx[n], 1e-5);
    ASSERT_NEAR(a.gz[n], c.gz[n], 1e-5);
  }
  const auto nb = gradient_of(g, noise, Gradient::wls),
             nc = gradient_of(g, noise, Gradient::wls_dc),
             na = gradient_of(g, noise, Gradient::ls26);
  double differs = 0;
  for (std::size_t n = 0; n < noise.size(); ++n) {
    ASSERT_NEAR(nb.gradmag[n], nc.gradmag[n], 2e-5 * (1 + nb.gradmag[n]));
    differs = std::max(differs, std::abs(double(na.gradmag[n]) - nb.gradmag[n]));
  }
  EXPECT_GT(differs, 1e-3) << "w = 1/d should weigh the 26 neighbours differently from LS";
}

// A grid one or two nodes thick: no NaN, the missing axis's component is 0.
TEST(GridGradient, ThinGridsStayFinite) {
  const auto g = make_grid({5, 1, 2}, kAniso);
  const auto v = sample(g, [](const Vec3& p) { return p[0] + 3 * p[2]; });
  for (const Gradient e : grid_gradients()) {
    const auto d = gradient_of(g, v, e);
    for (std::size_t n = 0; n < v.size(); ++n) {
      ASSERT_TRUE(std::isfinite(d.gradmag[n])) << deriv::gradient_name(e);
      ASSERT_EQ(d.gy[n], 0.0f) << deriv::gradient_name(e);
    }
  }
  const auto c = gradient_of(g, v, Gradient::central);
  EXPECT_NEAR(c.gz[g.index(2, 0, 0)], 3.0, 1e-5);  // one-sided over the 2 z nodes
}

// METHODS.md §9/§10 on the 128³ sphere. Where the analytic |∇f| is at least 10 % of its
// peak (|t| ≤ 1.5), the relative error of a difference over ±h along the radial profile is
// dominated by the O(h²) truncation term (h²/6)·|f'''/f'| = (h²/6)(12/b)²|4t² − 2|, which
// is largest in the band at the profile's centre: lead = (12h/b)²/3. Central-like
// estimators (central, ls6) must stay below 1.1·lead in the median; the 27-point ones also
// average over ±h transversally, which on the curved, obliquely sampled profile doubles
// the radial extent they see: 2.2·lead. For the wide sphere (b = 0.2) lead = 7.4 %
// (measured medians: 3.5 % central, 7–8 % for the 27-point estimators). With the default
// b = 0.09375 the profile's e^{−t²} is 0.7 samples wide and lead = 0.34 is no longer
// small, so that bound is loose (measured 14 % and 24–26 %); the direction is resolved
// anyway: DP's median stays above 0.99 (measured ≥ 0.999).
TEST(GridGradient, BlurredSphereAgainstAnalyticGradient) {
  for (const double width : {0.2, 0.09375}) {
    const synth::BlurredSphere sphere{.width = width};
    const Dataset ds = synth::sphere_grid(sphere, 128);
    const GridGeometry& g = ds.grid();
    for (const Gradient e : grid_gradients()) {
      const auto d = gradient_of(g, ds.steps[0].values, e);
      const double peak = 12.0 / width / std::sqrt(M_PI);
      std::vector<double> rel, dp;
      for (std::int64_t k = 0; k < g.dims[2]; ++k)
        for (std::int64_t j = 0; j < g.dims[1]; ++j)
          for (std::int64_t i = 0; i < g.dims[0]; ++i) {
            const Vec3 p = g.position(i, j, k);
            const Vec3 ga = sphere.gradient(p);
            const double ma = std::sqrt(ga[0] * ga[0] + ga[1] * ga[1] + ga[2] * ga[2]);
            if (ma < 0.1 * peak) continue;
            const std::size_t n = g.index(i, j, k);
            const double mr = d.gradmag[n];
            rel.push_back(std::abs(mr - ma) / ma);
            dp.push_back((ga[0] * d.gx[n] + ga[1] * d.gy[n] + ga[2] * d.gz[n]) / (ma * mr));
          }
      ASSERT_GT(rel.size(), 10000u);
      const bool narrow = e == Gradient::central || e == Gradient::ls6;
      const std::string tag = std::string(deriv::gradient_name(e)) + "_b" + std::to_string(width);
      RecordProperty("median_rel_" + tag, std::to_string(median(rel)));
      RecordProperty("median_dp_" + tag, std::to_string(median(dp)));
      const double lead = std::pow(12.0 * g.spacing[0] / width, 2) / 3.0;  // truncation at t = 0
      EXPECT_LT(median(rel), lead * (narrow ? 1.1 : 2.2)) << tag;
      EXPECT_GT(median(dp), 0.99) << deriv::gradient_name(e) << " b=" << width;
    }
  }
}

TEST(GridGradient, ThreadCountIndependent) {
  const auto g = make_grid({40, 33, 37}, kAniso);
  const auto v = white_noise(g.node_count(), 14);
  for (const Gradient e : {Gradient::prewitt, Gradient::wls, Gradient::central}) {
    const deriv::GridDerivativeOptions o{.gradient = e, .second = SecondDerivative::twice};
    deriv::Derivatives one;
    {
      tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
      one = deriv::grid_derivatives(g, v, o);
    }
    const auto many = deriv::grid_derivatives(g, v, o);
    EXPECT_EQ(one.gx, many.gx);
    EXPECT_EQ(one.gradmag, many.gradmag);
    EXPECT_EQ(one.d2, many.d2);
  }
}

// A rotated grid: the gradient comes back in world coordinates.
TEST(GridGradient, RotatedGridGivesWorldGradient) {
  auto g = make_grid({6, 6, 6}, kAniso);
  g.direction = {0, -1, 0, 1, 0, 0, 0, 0, 1};  // axis x along world +y, axis y along world −x
  const auto v = sample(g, [](const Vec3& p) { return 2 * p[0] + p[1] - p[2]; });
  const auto d = gradient_of(g, v, Gradient::ls26);
  const std::size_t n = g.index(2, 3, 3);
  EXPECT_NEAR(d.gx[n], 2.0, 1e-5);
  EXPECT_NEAR(d.gy[n], 1.0, 1e-5);
  EXPECT_NEAR(d.gz[n], -1.0, 1e-5);
}

TEST(GridGradient, RejectsMeshEstimatorsAndSizeMismatch) {
  const auto g = make_grid({4, 4, 4}, kAniso);
  const std::vector<float> v(g.node_count(), 1.0f);
  try {
    gradient_of(g, v, Gradient::knn_wls);
    FAIL() << "a mesh estimator on a grid must throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "gradient");
    EXPECT_NE(std::string(e.what()).find("knn-wls is a mesh estimator"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(gradient_of(g, std::vector<float>(5), Gradient::prewitt), Error);
  auto bad = g;
  bad.spacing = {1, 0, 1};
  EXPECT_THROW(gradient_of(bad, v, Gradient::prewitt), Error);
}

}  // namespace
}  // namespace volsig::test
