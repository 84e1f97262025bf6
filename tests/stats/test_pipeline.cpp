// SPDX-License-Identifier: MIT
// The pipeline's array path: histogram_of_arrays on derive's arrays equals
// compute_histogram (grid, where value × |∇f| takes the fused one-pass path, and mesh;
// with the outlier filter, percentile ranges, smoothing); derive honours every estimator
// option, the mesh neighbourhood included.
#include <cmath>
#include <string>
#include <vector>

#include "support/histogram_checks.hpp"
#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/statistics.hpp"
#include "volsig/synth.hpp"

namespace volsig::stats {
namespace {

using deriv::NeighbourhoodKind;
using deriv::SecondDerivative;
using Kind = hist::RangeSpec::Kind;

const Dataset& grid() {
  static const Dataset d = synth::sphere_grid({}, 24);
  return d;
}
const Dataset& mesh() {
  static const Dataset d = synth::sphere_mesh({}, synth::PointDistribution::random, 3000, 5);
  return d;
}

bool needs(const HistogramRequest& r, Quantity q) { return r.x == q || r.y == q || r.z == q; }

// The same histogram from the arrays derive() gives for the request's estimator.
HistogramResult from_arrays(const Dataset& data, const HistogramRequest& r) {
  DeriveRequest d{.estimator = r.estimator, .time_step = r.time_step.value_or(0)};
  // compute_histogram estimates f'' only when an axis shows it; so does this.
  if (!needs(r, Quantity::d2)) d.estimator.second = SecondDerivative::none;
  const DeriveResult a = derive(data, d);
  return histogram_of_arrays(r, a.values, a.derivatives.gradmag, a.derivatives.d2);
}

void expect_same(const hist::Histogram& a, const hist::Histogram& b) { test::expect_same_histogram(a, b); }

std::vector<HistogramRequest> requests() {
  std::vector<HistogramRequest> rs;
  HistogramRequest r;
  r.bins_x = 64;
  r.bins_y = 48;
  r.bins_z = 16;
  rs.push_back(r);  // value × |∇f| (grids: the fused path)
  HistogramRequest o = r;
  o.estimator.outlier_sigmas = 2.0;  // drops a visible share of the sphere's |∇f| tail
  rs.push_back(o);
  HistogramRequest one = r;
  one.y.reset();
  rs.push_back(one);
  HistogramRequest vd = r;
  vd.y = Quantity::d2;
  vd.range_y = {.kind = Kind::percentile, .a = 1, .b = 99};
  vd.estimator.smooth_levels = 1;
  rs.push_back(vd);
  HistogramRequest volume = r;
  volume.z = Quantity::d2;
  volume.range_z = {.kind = Kind::percentile, .a = 0.5, .b = 99.5};
  volume.estimator.outlier_sigmas = 3.0;
  rs.push_back(volume);
  HistogramRequest given = r;
  given.x = Quantity::gradmag;
  given.y = Quantity::d2;
  given.range_x = {.kind = Kind::given, .a = 0.5, .b = 4};
  rs.push_back(given);
  return rs;
}

void expect_arrays_equal_pipeline(const Dataset& data, std::vector<HistogramRequest> rs) {
  for (std::size_t i = 0; i < rs.size(); ++i) {
    SCOPED_TRACE("request " + std::to_string(i));
    const HistogramResult want = compute_histogram(data, rs[i]);
    const HistogramResult got = from_arrays(data, rs[i]);
    expect_same(got.histogram, want.histogram);
    EXPECT_EQ(got.outliers, want.outliers);
    EXPECT_EQ(got.histogram.excluded, want.outliers);
    EXPECT_GT(want.histogram.samples, 0u);
  }
}

TEST(HistogramOfArrays, EqualsComputeHistogramOnAGrid) {
  const std::vector<HistogramRequest> rs = requests();
  // The first request is the fused path's; the outlier request drops samples.
  EXPECT_TRUE(compute_histogram(grid(), rs[0]).fused);
  EXPECT_GT(compute_histogram(grid(), rs[1]).outliers, 0u);
  expect_arrays_equal_pipeline(grid(), rs);
}

TEST(HistogramOfArrays, EqualsComputeHistogramOnAMesh) {
  std::vector<HistogramRequest> rs = requests();
  EXPECT_GT(compute_histogram(mesh(), rs[1]).outliers, 0u);
  HistogramRequest ring = rs[0];
  ring.estimator.neighbourhood = NeighbourhoodKind::ring1;
  rs.push_back(ring);
  expect_arrays_equal_pipeline(mesh(), rs);
}

TEST(HistogramOfArrays, RefusesWhatNeedsTheSeriesOrMissingArrays) {
  const std::vector<float> v(10, 0.5f), short_gradmag(9, 1.0f);
  HistogramRequest cov;
  cov.y = Quantity::cov;
  try {
    histogram_of_arrays(cov, v, v, {});
    ADD_FAILURE() << "value × cov from arrays was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "histogram/y");
  }
  try {
    histogram_of_arrays(HistogramRequest{}, v, short_gradmag, {});
    ADD_FAILURE() << "a short |∇f| array was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "histogram/gradmag");
  }
  HistogramRequest d2;
  d2.y = Quantity::d2;
  try {
    histogram_of_arrays(d2, v, v, {});
    ADD_FAILURE() << "a missing f'' array was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "histogram/d2");
  }
  // 1D value histograms need no derivative arrays at all.
  HistogramRequest one;
  one.y.reset();
  one.bins_x = 4;
  EXPECT_EQ(histogram_of_arrays(one, v, {}, {}).histogram.samples, 10u);
}

// The mesh neighbourhood reaches the derivatives: ring1 gives the gradients of the 1-ring
// fit, not those of the k nearest neighbours.
TEST(Derive, KeepsTheMeshNeighbourhood) {
  const Dataset& m = mesh();
  DeriveRequest knn{.estimator = {.second = SecondDerivative::none}, .time_step = 0};
  DeriveRequest ring = knn;
  ring.estimator.neighbourhood = NeighbourhoodKind::ring1;
  const DeriveResult a = derive(m, knn), b = derive(m, ring);
  // The same estimator by hand over the 1-ring.
  const deriv::Derivatives want = deriv::mesh_derivatives(
      m.mesh(), m.steps[0].values, deriv::ring_neighbours(m.mesh(), 1),
      {.gradient = deriv::Gradient::knn_wls, .second = SecondDerivative::none});
  EXPECT_EQ(b.derivatives.gradmag, want.gradmag);
  EXPECT_EQ(b.derivatives.gx, want.gx);
  const std::vector<float> &ga = a.derivatives.gradmag, &gb = b.derivatives.gradmag;
  ASSERT_EQ(ga.size(), gb.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < ga.size(); ++i)
    if (std::abs(ga[i] - gb[i]) > 1e-3f * (1 + ga[i])) ++differ;
  EXPECT_GT(differ, ga.size() / 10) << "ring1 and knn gradients should differ";
}

}  // namespace
}  // namespace volsig::stats
