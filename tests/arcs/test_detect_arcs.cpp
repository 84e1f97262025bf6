// SPDX-License-Identifier: MIT
// Arc detection against known answers: the blurred sphere (one boundary) and nested shells
// (three boundaries of chosen values and widths) of each profile, on grids and on a
// Delaunay mesh, and histograms without boundaries.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "volsig/arcs.hpp"
#include "volsig/error.hpp"
#include "volsig/statistics.hpp"
#include "volsig/synth.hpp"

namespace volsig::test {
namespace {

hist::Histogram value_gradient(const Dataset& d, const stats::EstimatorOptions& e = {}, int bins = 256) {
  stats::HistogramRequest r;
  r.bins_x = r.bins_y = bins;
  r.estimator = e;
  return stats::compute_histogram(d, r).histogram;
}

std::string describe(const std::vector<arcs::Arc>& found) {
  std::string s;
  for (const auto& a : found)
    s += "\n  " + std::string(arcs::model_name(a.curve.model)) + " v1 " + std::to_string(a.curve.v1) + " v2 " +
         std::to_string(a.curve.v2) + " sigma " + std::to_string(a.curve.sigma()) + " confidence " +
         std::to_string(a.confidence) + " samples " + std::to_string(a.samples);
  return s;
}

struct Expected {
  double v1, v2, sigma;
};

// Each expected boundary matched by one arc: v₁ and v₂ within `value_tol` of the value
// range, σ within `sigma_tol`, of `model`; and no other arc.
void expect_arcs(const std::vector<arcs::Arc>& found, const std::vector<Expected>& expected, double range,
                 arcs::BoundaryModel model, double value_tol = 0.03, double sigma_tol = 0.20) {
  SCOPED_TRACE("found:" + describe(found));
  EXPECT_EQ(found.size(), expected.size());
  for (const Expected& e : expected) {
    const arcs::Arc* match = nullptr;
    for (const auto& a : found)
      if (std::abs(a.curve.v1 - e.v1) <= value_tol * range && std::abs(a.curve.v2 - e.v2) <= value_tol * range)
        match = &a;
    ASSERT_NE(match, nullptr) << "no arc for v1 " << e.v1 << " v2 " << e.v2;
    EXPECT_NEAR(match->curve.sigma(), e.sigma, sigma_tol * e.sigma) << "v1 " << e.v1;
    EXPECT_EQ(match->curve.model, model) << "v1 " << e.v1;
    EXPECT_GE(match->confidence, 0.6);
    EXPECT_GT(match->samples, 0u);
  }
}

TEST(DetectArcs, TheBlurredSphereHasOneArcOfItsWidth) {
  synth::BlurredSphere sphere;
  sphere.width = 0.2;
  // METHODS.md §9: t = 12 (r − R)/b is x/(σ√2), so σ = b/(12√2).
  const double sigma = sphere.width / (12 * std::numbers::sqrt2);
  const auto found = arcs::detect_arcs(value_gradient(synth::sphere_grid(sphere, 128)));
  expect_arcs(found, {{0.0, 1.0, sigma}}, 1.0, arcs::BoundaryModel::blurred_step);
}

// Coarser grids and narrower boundaries: the sphere's ridge breaks into dots (its samples
// sit on discrete radii), and the pieces of it must not pass as arcs of their own. σ is
// the boundary's own widened by the estimator: Prewitt's central difference spans two
// voxels, a box of variance (2h)²/12 = h²/3 along the normal at least (more off the
// axes), so σ² + h²/3 is what an exact ridge would show. Ends within 3.5 % of the range
// here: the widened arc's ends lie slightly further out than at 128³ with b = 0.2.
TEST(DetectArcs, TheSphereIsOneArcOnCoarseGridsAndNarrowBoundaries) {
  struct Case {
    int n;
    double b;
    bool resolved;  // σ above the grid spacing: the ridge keeps the blurred step's shape
  };
  for (const Case c : {Case{64, 0.3, true}, Case{96, 0.2, true}, Case{128, 0.09375, false}, Case{192, 0.09375, true}}) {
    SCOPED_TRACE(std::to_string(c.n) + "³, b = " + std::to_string(c.b));
    synth::BlurredSphere sphere;
    sphere.width = c.b;
    const double h = 1.0 / (c.n - 1);
    const double sigma = std::hypot(c.b / (12 * std::numbers::sqrt2), h / std::sqrt(3.0));
    const auto found = arcs::detect_arcs(value_gradient(synth::sphere_grid(sphere, c.n)));
    if (c.resolved) {
      expect_arcs(found, {{0.0, 1.0, sigma}}, 1.0, arcs::BoundaryModel::blurred_step, 0.035);
    } else {
      // Narrower than a voxel, the boundary takes the estimator's own shape: any model.
      ASSERT_EQ(found.size(), 1u) << describe(found);
      EXPECT_NEAR(found[0].curve.v1, 0.0, 0.035);
      EXPECT_NEAR(found[0].curve.v2, 1.0, 0.035);
      EXPECT_NEAR(found[0].curve.sigma(), sigma, 0.2 * sigma);
    }
  }
}

synth::NestedShells shells_of(synth::ShellProfile p, std::vector<double> widths) {
  synth::NestedShells s;
  s.profile = p;
  s.widths = std::move(widths);
  return s;
}

std::vector<Expected> expected_of(const synth::NestedShells& s) {
  std::vector<Expected> e;
  for (std::size_t i = 0; i < s.radii.size(); ++i) {
    const double w = s.widths[i];
    e.push_back({s.values[i], s.values[i + 1], s.profile == synth::ShellProfile::ramp ? w / std::sqrt(12.0) : w});
  }
  return e;
}

TEST(DetectArcs, NestedBlurredStepsOnAGrid) {
  const auto s = shells_of(synth::ShellProfile::blurred_step, {0.016, 0.020, 0.024});
  expect_arcs(arcs::detect_arcs(value_gradient(synth::shells_grid(s, 128))), expected_of(s), 1.0,
              arcs::BoundaryModel::blurred_step);
}

TEST(DetectArcs, NestedRampsAreFlatTopped) {
  const auto s = shells_of(synth::ShellProfile::ramp, {0.06, 0.07, 0.08});
  expect_arcs(arcs::detect_arcs(value_gradient(synth::shells_grid(s, 128))), expected_of(s), 1.0,
              arcs::BoundaryModel::ramp);
}

TEST(DetectArcs, NestedOneSidedEdgesAreSkewed) {
  // The sharp side of a one-sided edge needs about 2.5 voxels of decay (docs/ARCS.md).
  const auto s = shells_of(synth::ShellProfile::one_sided, {0.020, 0.020, 0.024});
  const auto found = arcs::detect_arcs(value_gradient(synth::shells_grid(s, 128)));
  expect_arcs(found, expected_of(s), 1.0, arcs::BoundaryModel::one_sided);
  for (const auto& a : found) EXPECT_FALSE(a.curve.sharp_high) << "values rise outwards: sharp at the low side";
}

// The 10⁵-point mesh with knn-wls gradients, without and with one level of smoothing:
// every boundary found (within 3 % of the range), none made up. (Without smoothing, a
// curve end rounded to the axis once made erf_inv throw.)
TEST(DetectArcs, NestedBlurredStepsOnAMesh) {
  const auto s = shells_of(synth::ShellProfile::blurred_step, {0.016, 0.020, 0.024});
  const Dataset mesh = synth::shells_mesh(s, 100000, 7);
  for (const int smooth : {0, 1}) {
    stats::EstimatorOptions e;
    e.gradient = deriv::Gradient::knn_wls;
    e.smooth_levels = smooth;
    const auto found = arcs::detect_arcs(value_gradient(mesh, e));
    // Smoothing widens each boundary by the smoothing kernel, and k-NN fits on a random
    // mesh blur more than a grid's stencil: σ is not checked here.
    SCOPED_TRACE("smooth " + std::to_string(smooth) + ", found:" + describe(found));
    EXPECT_EQ(found.size(), 3u);
    for (const Expected& x : expected_of(s)) {
      bool matched = false;
      for (const auto& a : found)
        matched |= std::abs(a.curve.v1 - x.v1) <= 0.03 && std::abs(a.curve.v2 - x.v2) <= 0.03;
      EXPECT_TRUE(matched) << "no arc for v1 " << x.v1 << " v2 " << x.v2;
    }
  }
}

// Histograms without boundaries: counts everywhere at random, and one material blob at
// |∇f| ≈ 0. Nothing is found.
TEST(DetectArcs, NoArcsWhereThereAreNoBoundaries) {
  hist::Histogram h;
  h.axes = {hist::Axis{Quantity::value, 128, 0, 1}, hist::Axis{Quantity::gradmag, 128, 0, 10}};
  h.counts.assign(128 * 128, 0);
  std::mt19937 rng(3);
  std::poisson_distribution<int> noise(4.0);
  for (auto& c : h.counts) c = static_cast<std::uint64_t>(noise(rng));
  EXPECT_TRUE(arcs::detect_arcs(h).empty()) << describe(arcs::detect_arcs(h));
  std::fill(h.counts.begin(), h.counts.end(), 0);
  for (int x = 50; x < 60; ++x)
    for (int y = 0; y < 4; ++y) h.counts[static_cast<std::size_t>(x + 128 * y)] = 10000;
  EXPECT_TRUE(arcs::detect_arcs(h).empty()) << describe(arcs::detect_arcs(h));
}

TEST(DetectArcs, NeedsAValueGradientHistogram) {
  hist::Histogram h;
  h.axes = {hist::Axis{Quantity::value, 64, 0, 1}};
  h.counts.assign(64, 1);
  EXPECT_THROW(arcs::detect_arcs(h), Error);
  h.axes.push_back(hist::Axis{Quantity::d2, 64, -1, 1});
  h.counts.assign(64 * 64, 1);
  EXPECT_THROW(arcs::detect_arcs(h), Error);
}

}  // namespace
}  // namespace volsig::test
