// SPDX-License-Identifier: MIT
// The fused value × |∇f| histogram: bin for bin the counts of grid_derivatives +
// hist::histogram (two implementations cross-checked), its automatic
// [0, max |∇f|] range, the blurred sphere's arc (METHODS.md §9), determinism.
#include <tbb/global_control.h>

#include <cmath>
#include <limits>

#include "deriv/grid_fields.hpp"
#include "fused_histogram.hpp"  // private to volsig_deriv (tests/deriv/CMakeLists.txt)
#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/synth.hpp"

namespace volsig::test {
namespace {

using deriv::Gradient;

// The non-fused path over the fused result's own axes.
hist::Histogram reference(const GridGeometry& g, std::span<const float> v, Gradient e,
                          const std::vector<hist::Axis>& axes,
                          std::span<const std::uint8_t> mask = {}) {
  const auto d =
      deriv::grid_derivatives(g, v, {.gradient = e, .second = deriv::SecondDerivative::none});
  return hist::histogram(axes, {v, d.gradmag}, mask);
}

void expect_same(const hist::Histogram& a, const hist::Histogram& b, const std::string& what) {
  EXPECT_EQ(a.counts, b.counts) << what;
  EXPECT_EQ(a.samples, b.samples) << what;
  EXPECT_EQ(a.out_of_range, b.out_of_range) << what;
  EXPECT_EQ(a.nonfinite, b.nonfinite) << what;
  EXPECT_EQ(a.excluded, b.excluded) << what;
  EXPECT_EQ(a.overflow, b.overflow) << what;
  EXPECT_EQ(a.underflow, b.underflow) << what;
}

TEST(FusedHistogram, MatchesNonFusedPathOnTheSphere) {
  const Dataset ds = synth::sphere_grid({}, 80);
  const auto& v = ds.steps[0].values;
  for (const Gradient e : {Gradient::prewitt, Gradient::central, Gradient::wls}) {
    const auto h = deriv::grid_value_gradient_histogram(ds.grid(), v, {.gradient = e});
    expect_same(h, reference(ds.grid(), v, e, h.axes), std::string(deriv::gradient_name(e)));
    EXPECT_EQ(h.total(), v.size());
  }
}

// A random field on an anisotropic grid with NaNs, a mask and given ranges that cut both
// axes: every estimator, every tally.
TEST(FusedHistogram, MatchesNonFusedPathOnARandomField) {
  const auto g = make_grid({37, 29, 23}, {0.5, 1, 2});
  auto v = white_noise(g.node_count(), 41);
  for (std::size_t n = 0; n < v.size(); n += 997) v[n] = std::numeric_limits<float>::quiet_NaN();
  std::vector<std::uint8_t> mask(v.size(), 0);
  for (std::size_t n = 0; n < v.size(); n += 13) mask[n] = 1;
  for (const Gradient e : grid_gradients()) {
    const std::string name(deriv::gradient_name(e));
    const auto a = deriv::grid_value_gradient_histogram(
        g, v, {.gradient = e, .bins_value = 64, .bins_gradmag = 50});
    expect_same(a, reference(g, v, e, a.axes), name);
    EXPECT_EQ(a.total() + a.nonfinite, v.size()) << name;
    const deriv::FusedHistogramOptions cut{
        .gradient = e,
        .bins_value = 17,
        .bins_gradmag = 33,
        .value_range = {.kind = hist::RangeSpec::Kind::given, .a = -0.5, .b = 0.75},
        .gradmag_range = {.kind = hist::RangeSpec::Kind::given, .a = 0.1, .b = 1.2},
        .excluded = mask};
    const auto b = deriv::grid_value_gradient_histogram(g, v, cut);
    expect_same(b, reference(g, v, e, b.axes, mask), name + " given ranges + mask");
    EXPECT_GT(b.out_of_range, 0u);
    EXPECT_GT(b.excluded, 0u);
  }
}

// Background stretches (constant neighbourhoods, counted without the stencil) under a
// mask, a non-finite constant row (+inf: its |∇f| is NaN, not 0) and a |∇f| range that
// excludes 0, so the background falls out of range.
TEST(FusedHistogram, MatchesNonFusedPathOnBackgroundWithMaskAndCutRanges) {
  Dataset ds = synth::sphere_grid({}, 48);
  auto& v = ds.steps[0].values.own();
  const auto& g = ds.grid();
  for (std::int64_t k = 4; k < 7; ++k)  // row (1, 5) sees +inf in all 9 neighbouring rows
    for (std::int64_t j = 0; j < 3; ++j)
      for (std::int64_t i = 0; i < 48; ++i)
        v[g.index(i, j, k)] = std::numeric_limits<float>::infinity();
  std::vector<std::uint8_t> mask(v.size(), 0);
  for (std::size_t n = 0; n < v.size(); n += 7) mask[n] = 1;
  for (const Gradient e : {Gradient::prewitt, Gradient::ls26}) {
    const auto a = deriv::grid_value_gradient_histogram(g, v, {.gradient = e, .excluded = mask});
    expect_same(a, reference(g, v, e, a.axes, mask), "auto ranges + mask");
    const auto b = deriv::grid_value_gradient_histogram(
        g, v,
        {.gradient = e,
         .gradmag_range = {.kind = hist::RangeSpec::Kind::given, .a = 0.5, .b = 40}});
    expect_same(b, reference(g, v, e, b.axes), "|grad f| range without 0");
    EXPECT_GT(b.out_of_range, v.size() / 2);
  }
}

// A region (a block's own nodes within its ghost layers, the distributed histograms' use):
// the counts and the automatic axes of the arrays path over the region's nodes alone, the
// stencils reading the nodes around it; the extents are those axes' ends.
TEST(FusedHistogram, ARegionCountsItsOwnNodesAsTheArrayPathDoes) {
  Dataset ds = synth::sphere_grid({}, 40);
  auto& v = ds.steps[0].values.own();
  const auto& g = ds.grid();
  v[g.index(20, 21, 22)] = std::numeric_limits<float>::quiet_NaN();
  const std::array<Index3, 2> region{Index3{3, 12, 5}, Index3{29, 40, 23}};
  std::vector<std::uint8_t> outside(v.size(), 1);
  for (std::int64_t k = region[0][2]; k < region[1][2]; ++k)
    for (std::int64_t j = region[0][1]; j < region[1][1]; ++j)
      for (std::int64_t i = region[0][0]; i < region[1][0]; ++i) outside[g.index(i, j, k)] = 0;
  for (const Gradient e : {Gradient::prewitt, Gradient::central, Gradient::ls26}) {
    const auto a = deriv::grid_value_gradient_histogram(g, v, {.gradient = e, .region = region});
    // The arrays path with everything outside the region masked: the same counts and axes,
    // but for the masked nodes counted as excluded.
    const auto d = deriv::grid_derivatives(g, v, {.gradient = e, .second = deriv::SecondDerivative::none});
    const std::vector<hist::Axis> axes{hist::make_axis(Quantity::value, a.axes[0].bins, {}, v, outside),
                                       hist::make_gradient_axis(a.axes[1].bins, {}, d.gradmag, outside)};
    EXPECT_EQ(a.axes[0].min, axes[0].min);
    EXPECT_EQ(a.axes[0].max, axes[0].max);
    EXPECT_EQ(a.axes[1].max, axes[1].max);
    hist::Histogram b = hist::histogram(axes, {v, d.gradmag}, outside);
    b.excluded = 0;
    expect_same(a, b, "region");
    EXPECT_GT(a.nonfinite, 0u);  // the NaN and the gradients that read it are in the region
    const deriv::FusedExtents x = deriv::grid_value_gradient_extents(g, v, e, region, false);
    EXPECT_EQ(x.value_lo, axes[0].exact_min);
    EXPECT_EQ(x.value_hi, axes[0].exact_max);
    EXPECT_EQ(x.gradmag_hi, axes[1].exact_max);
  }
}

// Values exactly on the bin edges and one float either side: the fused path's float bin
// rule must agree with hist::histogram's double one everywhere.
TEST(FusedHistogram, BinEdgesAgreeWithTheHistogramRule) {
  const auto g = make_grid({64, 3, 3}, {1, 1, 1});
  const hist::Axis ax{.quantity = Quantity::value, .bins = 10, .min = -0.3, .max = 0.7};
  std::vector<float> v(g.node_count());
  for (std::size_t n = 0; n < v.size(); ++n) {
    const int b = static_cast<int>(n % 11);
    const float e = static_cast<float>(b == 10 ? ax.max : ax.min + b * (ax.max - ax.min) / 10);
    const int side = static_cast<int>(n / 11 % 3) - 1;
    v[n] = side == 0 ? e : std::nextafter(e, side * INFINITY);
  }
  const auto h = deriv::grid_value_gradient_histogram(
      g, v,
      {.bins_value = 10,
       .value_range = {.kind = hist::RangeSpec::Kind::given, .a = ax.min, .b = ax.max}});
  expect_same(h, reference(g, v, Gradient::prewitt, h.axes), "edges");
  EXPECT_GT(h.out_of_range, 0u);
}

TEST(FusedHistogram, AutomaticGradmagRangeIsZeroToMax) {
  const auto g = make_grid({20, 21, 22}, {1, 0.5, 1});
  const auto v = white_noise(g.node_count(), 42);
  const auto h = deriv::grid_value_gradient_histogram(g, v, {});
  const auto d = deriv::grid_derivatives(g, v, {.second = deriv::SecondDerivative::none});
  EXPECT_EQ(h.axes[1].min, 0.0);
  EXPECT_EQ(h.axes[1].max, double(*std::max_element(d.gradmag.begin(), d.gradmag.end())));
  EXPECT_EQ(h.axes[0].quantity, Quantity::value);
  EXPECT_EQ(h.axes[1].quantity, Quantity::gradmag);
  // A constant field: |∇f| = 0 everywhere, the range is widened like make_axis does.
  const auto c = deriv::grid_value_gradient_histogram(g, std::vector<float>(v.size(), 2.0f), {});
  EXPECT_EQ(c.axes[1].min, -0.5);
  EXPECT_EQ(c.total(), v.size());
}

// The sphere's value × |∇f| histogram is the arc of METHODS.md §9: its apex (the highest
// |∇f| bin with samples) at values near 0.5, its feet at |∇f| ≈ 0 near values 0 and 1.
TEST(FusedHistogram, SphereShowsTheArc) {
  const Dataset ds = synth::sphere_grid({}, 128);
  const auto h = deriv::grid_value_gradient_histogram(ds.grid(), ds.steps[0].values, {});
  const int bx = h.axes[0].bins, by = h.axes[1].bins;
  int apex_y = -1;
  double apex_value = 0, weight = 0;
  for (int y = by - 1; y >= 0 && apex_y < 0; --y)
    for (int x = 0; x < bx; ++x)
      if (h.at(x, y) > 0) {
        apex_y = y;
        apex_value += h.axes[0].centre(x) * double(h.at(x, y));
        weight += double(h.at(x, y));
      }
  ASSERT_GT(apex_y, by / 2);
  EXPECT_NEAR(apex_value / weight, 0.5, 0.1);
  // Feet: in the lowest |∇f| bin the two fullest value bins are the first and the last.
  std::uint64_t first = h.at(0, 0), last = h.at(bx - 1, 0), middle = 0;
  for (int x = 1; x < bx - 1; ++x) middle = std::max(middle, h.at(x, 0));
  EXPECT_GT(first, 100 * std::max<std::uint64_t>(middle, 1));
  EXPECT_GT(last, 100 * std::max<std::uint64_t>(middle, 1));
}

TEST(FusedHistogram, ThreadCountIndependent) {
  const Dataset ds = synth::sphere_grid({}, 64);
  hist::Histogram one;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = deriv::grid_value_gradient_histogram(ds.grid(), ds.steps[0].values, {});
  }
  const auto many = deriv::grid_value_gradient_histogram(ds.grid(), ds.steps[0].values, {});
  expect_same(one, many, "1 thread vs default");
  EXPECT_EQ(one.axes[1].max, many.axes[1].max);
}

TEST(FusedHistogram, PercentileGradmagRangeAsksForTheNonFusedPath) {
  const auto g = make_grid({4, 4, 4}, {1, 1, 1});
  const std::vector<float> v(g.node_count(), 1.0f);
  try {
    deriv::grid_value_gradient_histogram(
        g, v, {.gradmag_range = hist::parse_range("p1:p99", "gradmag-range")});
    FAIL() << "expected volsig::Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "gradmag_range");
    EXPECT_NE(std::string(e.what()).find("use the non-fused path"), std::string::npos) << e.what();
  }
  EXPECT_THROW(deriv::grid_value_gradient_histogram(g, std::vector<float>(3), {}), Error);
  EXPECT_THROW(deriv::grid_value_gradient_histogram(g, v, {.gradient = Gradient::knn_ls}), Error);
}

// A few spikes give ~26 nodes each a |∇f| hundreds of times the sphere's: a vanishing
// tail, which the automatic axis cuts (METHODS.md §5) exactly as the array path's axis does,
// the cut nodes going to the overflow row.
TEST(FusedHistogram, ARobustAxisCutsTheSameTailAsTheArrayPath) {
  const Dataset ds = synth::sphere_grid({}, 80);
  std::vector<float> v(ds.steps[0].values.begin(), ds.steps[0].values.end());
  for (const std::size_t n : {100000u, 200000u, 262000u, 300000u, 400000u}) v[n] = 1000;
  const auto fused = deriv::grid_value_gradient_histogram(ds.grid(), v, {.bins_gradmag = 128});
  const auto d = deriv::grid_derivatives(ds.grid(), v, {.second = deriv::SecondDerivative::none});
  const hist::Axis arrays = hist::make_gradient_axis(128, {}, d.gradmag);
  const hist::Axis& a = fused.axes[1];
  EXPECT_TRUE(a.clipped);
  EXPECT_EQ(a.min, arrays.min);
  EXPECT_EQ(a.max, arrays.max);
  EXPECT_EQ(a.clipped, arrays.clipped);
  EXPECT_EQ(a.exact_max, arrays.exact_max);
  EXPECT_LT(a.max, a.exact_max / 10);
  expect_same(fused, reference(ds.grid(), v, Gradient::prewitt, fused.axes), "spiked sphere");
  EXPECT_GT(fused.overflow_total(), 0u);
  EXPECT_LE(fused.overflow_total(), static_cast<std::uint64_t>(hist::kTailFraction / 2 * double(v.size())));
  // Exact: the whole range, no overflow.
  const auto exact = deriv::grid_value_gradient_histogram(
      ds.grid(), v, {.bins_gradmag = 128, .gradmag_range = {.kind = hist::RangeSpec::Kind::exact}});
  EXPECT_FALSE(exact.axes[1].clipped);
  EXPECT_EQ(exact.axes[1].max, a.exact_max);
  EXPECT_TRUE(exact.overflow.empty());
}

}  // namespace
}  // namespace volsig::test
