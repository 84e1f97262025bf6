// SPDX-License-Identifier: MIT
// The statistics pipeline's options: the Quantity names, and validation errors that name
// the field (estimator/…, histogram/…, derive/…, smooth/…), never a CLI flag.
#include <cmath>
#include <functional>
#include <string>

#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/statistics.hpp"
#include "volsig/synth.hpp"

namespace volsig::stats {
namespace {

using deriv::Gradient;
using deriv::NeighbourhoodKind;
using deriv::SecondDerivative;

const Dataset& grid() {
  static const Dataset d = synth::sphere_grid({}, 8);
  return d;
}
const Dataset& mesh() {
  static const Dataset d = synth::sphere_mesh({}, synth::PointDistribution::random, 300, 3);
  return d;
}
// Two steps of the grid: a series, for cov and time.
const Dataset& series() {
  static const Dataset d = [] {
    Dataset s = grid();
    s.steps.push_back(s.steps[0]);
    for (float& v : s.steps[1].values.own()) v *= 2;
    return s;
  }();
  return d;
}

// The field of the volsig::Error that `f` throws ("" when it throws none).
std::string field_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.field();
  }
  return "";
}

TEST(Quantity, NamesRoundTrip) {
  const std::pair<Quantity, const char*> names[] = {{Quantity::value, "value"},
                                                    {Quantity::gradmag, "gradmag"},
                                                    {Quantity::d2, "d2"},
                                                    {Quantity::cov, "cov"},
                                                    {Quantity::time, "time"}};
  for (const auto& [q, name] : names) {
    EXPECT_STREQ(quantity_name(q), name);
    EXPECT_EQ(parse_quantity(name), q);
  }
  EXPECT_FALSE(parse_quantity("none"));  // "no axis" is an empty optional, not a quantity
  EXPECT_FALSE(parse_quantity(""));
  EXPECT_FALSE(parse_quantity("Value"));
}

TEST(EstimatorOptions, DefaultsAreValidAndPickTheEstimatorPerDataKind) {
  const EstimatorOptions e;
  EXPECT_NO_THROW(e.validate(grid()));
  EXPECT_NO_THROW(e.validate(mesh()));
  EXPECT_EQ(e.gradient_for(grid()), Gradient::prewitt);
  EXPECT_EQ(e.gradient_for(mesh()), Gradient::knn_wls);
  EXPECT_EQ(EstimatorOptions{.gradient = Gradient::sobel}.gradient_for(grid()), Gradient::sobel);
  EXPECT_EQ(EstimatorOptions{}, e);
  EXPECT_NE(EstimatorOptions{.neighbourhood = NeighbourhoodKind::ring1}, e);
}

TEST(EstimatorOptions, ErrorsNameTheField) {
  const auto field = [](EstimatorOptions e, const Dataset& d) {
    return field_of([&] { e.validate(d); });
  };
  EXPECT_EQ(field({.gradient = Gradient::knn_wls}, grid()), "estimator/gradient");
  EXPECT_EQ(field({.gradient = Gradient::prewitt}, mesh()), "estimator/gradient");
  EXPECT_EQ(field({.gradient = static_cast<Gradient>(99)}, grid()), "estimator/gradient");
  EXPECT_EQ(field({.second = SecondDerivative::laplacian}, mesh()), "estimator/second");
  EXPECT_EQ(field({.second = SecondDerivative::laplacian}, grid()), "");
  EXPECT_EQ(field({.second = SecondDerivative::none}, mesh()), "");
  EXPECT_EQ(field({.second = static_cast<SecondDerivative>(9)}, grid()), "estimator/second");
  EXPECT_EQ(field({.k = 2}, mesh()), "estimator/k");
  EXPECT_EQ(field({.k = 1025}, mesh()), "estimator/k");
  EXPECT_EQ(field({.k = 3}, mesh()), "");
  EXPECT_EQ(field({.k = 2}, grid()), "");  // grids have no k
  EXPECT_EQ(field({.neighbourhood = static_cast<NeighbourhoodKind>(7)}, mesh()),
            "estimator/neighbourhood");
  EXPECT_EQ(field({.smooth_levels = -1}, grid()), "estimator/smooth_levels");
  EXPECT_EQ(field({.smooth_levels = 101}, grid()), "estimator/smooth_levels");
  EXPECT_EQ(field({.smooth_levels = 100}, grid()), "");
  EXPECT_EQ(field({.outlier_sigmas = 0.0}, grid()), "estimator/outlier_sigmas");
  EXPECT_EQ(field({.outlier_sigmas = std::nan("")}, grid()), "estimator/outlier_sigmas");
  EXPECT_EQ(field({.outlier_sigmas = 0.5}, grid()), "");
}

TEST(HistogramRequest, ErrorsNameTheField) {
  const auto field = [](const std::function<void(HistogramRequest&)>& edit, const Dataset& d) {
    HistogramRequest r;
    edit(r);
    return field_of([&] { r.validate(d); });
  };
  EXPECT_EQ(field([](HistogramRequest&) {}, grid()), "");
  EXPECT_EQ(field([](HistogramRequest& r) { r.bins_x = 0; }, grid()), "histogram/bins");
  EXPECT_EQ(field([](HistogramRequest& r) { r.bins_z = hist::kMaxBins + 1; }, grid()), "histogram/bins");
  EXPECT_EQ(field([](HistogramRequest& r) { r.x = Quantity::time; }, series()), "histogram/x");
  EXPECT_EQ(field([](HistogramRequest& r) { r.x = Quantity::cov; }, series()), "histogram/x");
  EXPECT_EQ(field([](HistogramRequest& r) { r.x = Quantity::cov; r.y.reset(); }, series()), "");
  EXPECT_EQ(field([](HistogramRequest& r) { r.x = Quantity::cov; r.y.reset(); }, grid()), "histogram/x");
  EXPECT_EQ(field([](HistogramRequest& r) { r.y = Quantity::cov; }, grid()), "histogram/y");
  EXPECT_EQ(field([](HistogramRequest& r) { r.y = Quantity::time; }, series()), "");
  EXPECT_EQ(field([](HistogramRequest& r) { r.x = Quantity::gradmag; r.y = Quantity::time; }, series()),
            "histogram/x");
  EXPECT_EQ(field([](HistogramRequest& r) { r.y = Quantity::value; }, grid()), "histogram/y");
  EXPECT_EQ(field([](HistogramRequest& r) { r.z = Quantity::d2; }, grid()), "");
  EXPECT_EQ(field([](HistogramRequest& r) { r.y = Quantity::d2; r.z = Quantity::d2; }, grid()),
            "histogram/z");
  EXPECT_EQ(field([](HistogramRequest& r) { r.time_step = 1; }, grid()), "histogram/time_step");
  EXPECT_EQ(field([](HistogramRequest& r) { r.time_step = 1; }, series()), "");
  EXPECT_EQ(field([](HistogramRequest& r) { r.time_step = 0; r.all_steps = true; }, series()),
            "histogram/all_steps");
  // The estimator is checked with the request, under its own fields.
  EXPECT_EQ(field([](HistogramRequest& r) { r.estimator.k = 2; }, mesh()), "estimator/k");
  EXPECT_EQ(field([](HistogramRequest& r) { r.estimator.gradient = Gradient::ls6; }, mesh()),
            "estimator/gradient");
}

TEST(DeriveAndSmooth, ErrorsNameTheField) {
  EXPECT_EQ(field_of([] { derive(grid(), {.estimator = {}, .time_step = 1}); }), "derive/time_step");
  EXPECT_EQ(field_of([] { derive(mesh(), {.estimator = {.k = 1}, .time_step = 0}); }), "estimator/k");
  EXPECT_EQ(field_of([] { derive(mesh(), {.estimator = {.second = SecondDerivative::laplacian}}); }),
            "estimator/second");
  EXPECT_EQ(field_of([] { smooth(grid(), 0, -1); }), "smooth/levels");
  EXPECT_EQ(field_of([] { smooth(grid(), 2, 1); }), "smooth/time_step");
}

}  // namespace
}  // namespace volsig::stats
