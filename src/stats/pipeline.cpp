// SPDX-License-Identifier: MIT
// smoothing → derivatives → outlier filter → histogram (METHODS.md §2–§6).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <tuple>

#include "deriv/fused_histogram.hpp"
#include "request_rules.hpp"
#include "volsig/error.hpp"
#include "volsig/smoothing.hpp"
#include "volsig/statistics.hpp"
#include "volsig/time_stats.hpp"

namespace volsig::stats {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Mesh neighbourhoods and the mean edge, built once and shared by smoothing and every
// derivative pass.
class MeshContext {
 public:
  MeshContext(const Dataset& d, std::size_t k, deriv::NeighbourhoodKind kind)
      : data_(d), k_(k), kind_(kind) {}
  const deriv::Neighbours& neighbours() {
    if (!neighbours_) {
      const TetMesh& m = data_.mesh();
      neighbours_ = kind_ == deriv::NeighbourhoodKind::knn
                        ? deriv::knn_neighbours(m.points, k_)
                        : deriv::ring_neighbours(m, kind_ == deriv::NeighbourhoodKind::ring1 ? 1 : 2);
    }
    return *neighbours_;
  }
  // Smoothing always averages over the k nearest neighbours (METHODS.md §3).
  const deriv::Neighbours& smoothing_neighbours() {
    if (kind_ == deriv::NeighbourhoodKind::knn) return neighbours();
    if (!smoothing_) smoothing_ = deriv::knn_neighbours(data_.mesh().points, k_);
    return *smoothing_;
  }
  double mean_edge() {
    if (!mean_edge_) mean_edge_ = compute_edge_stats(data_.mesh()).mean;
    return *mean_edge_;
  }

 private:
  const Dataset& data_;
  std::size_t k_;
  deriv::NeighbourhoodKind kind_;
  std::optional<deriv::Neighbours> neighbours_, smoothing_;
  std::optional<double> mean_edge_;
};

// The values of a step after smoothing. Without smoothing it is a view of the step's own
// array: no copy, so a 256³ histogram run stays near one volume of memory.
struct StepValues {
  std::vector<float> owned;
  std::span<const float> view;
};
StepValues smoothed(const Dataset& d, std::size_t step, int levels, MeshContext& mesh) {
  const auto& values = d.steps.at(step).values;
  StepValues out;
  if (levels <= 0) {
    out.view = values;
    return out;
  }
  out.owned = d.structured()
                  ? deriv::smooth_grid(d.grid(), values, {.levels = levels})
                  : deriv::smooth_mesh(d.mesh(), values, mesh.smoothing_neighbours(),
                                       mesh.mean_edge(), {.levels = levels});
  out.view = out.owned;
  return out;
}

deriv::Derivatives derivatives_of(const Dataset& d, std::span<const float> values,
                                  deriv::Gradient g, deriv::SecondDerivative second,
                                  MeshContext& mesh) {
  if (d.structured()) return deriv::grid_derivatives(d.grid(), values, {.gradient = g, .second = second});
  return deriv::mesh_derivatives(d.mesh(), values, mesh.neighbours(), {.gradient = g, .second = second});
}

void append(std::vector<float>& to, std::span<const float> from) {
  to.insert(to.end(), from.begin(), from.end());
}

std::vector<std::size_t> steps_of(const Dataset& d, const HistogramRequest& r) {
  std::vector<std::size_t> s;
  if (r.all_steps)
    for (std::size_t i = 0; i < d.steps.size(); ++i) s.push_back(i);
  else
    s.push_back(r.time_step.value_or(0));
  return s;
}

// value × cov, 1D cov, and the time histogram: statistics over the steps.
HistogramResult time_histograms(const Dataset& d, const HistogramRequest& r, MeshContext& mesh) {
  HistogramResult out;
  auto t0 = Clock::now();
  std::vector<ScalarField> steps = d.steps;
  const int levels = r.estimator.smooth_levels;
  if (levels > 0)
    for (std::size_t s = 0; s < steps.size(); ++s)
      steps[s].values = std::move(smoothed(d, s, levels, mesh).owned);
  out.timings.smooth = since(t0);
  t0 = Clock::now();
  if (r.y == Quantity::time) {
    out.histogram = hist::time_histogram(steps, r.bins_x, r.range_x);
    out.dynamics = hist::classify_dynamics(out.histogram);
  } else {
    const hist::TimeStatistics ts = hist::time_statistics(steps);
    out.undefined_cov = ts.undefined;
    if (r.x == Quantity::cov) {
      out.histogram =
          hist::histogram({hist::make_axis(Quantity::cov, r.bins_x, r.range_x, ts.cov)}, {ts.cov});
    } else {
      // x is value: the per-sample mean over time (METHODS.md §6).
      const hist::Axis ax = hist::make_axis(Quantity::value, r.bins_x, r.range_x, ts.mean);
      const hist::Axis ay = hist::make_axis(Quantity::cov, r.bins_y, r.range_y, ts.cov);
      out.histogram = hist::histogram({ax, ay}, {ts.mean, ts.cov});
    }
  }
  out.timings.histogram = since(t0);
  return out;
}

bool percentile(const hist::RangeSpec& r) { return r.kind == hist::RangeSpec::Kind::percentile; }

// An automatic or exact |∇f| axis starts at 0, where the arcs have their feet, as the
// fused grid path builds it, so both paths give the same histogram for the same request.
hist::Axis axis_for(Quantity q, int bins, const hist::RangeSpec& range, std::span<const float> data,
                    std::span<const std::uint8_t> excluded) {
  if (q == Quantity::gradmag) return hist::make_gradient_axis(bins, range, data, excluded);
  return hist::make_axis(q, bins, range, data, excluded);
}

bool needs_d2(const HistogramRequest& r) {
  return r.x == Quantity::d2 || r.y == Quantity::d2 || r.z == Quantity::d2;
}
bool needs_gradmag(const HistogramRequest& r) {
  return r.x == Quantity::gradmag || r.y == Quantity::gradmag ||
         r.estimator.outlier_sigmas.has_value();  // the filter works on |∇f|
}

void check_length(std::span<const float> a, std::size_t n, const char* field) {
  if (a.size() != n)
    throw Error("", field, "expected " + std::to_string(n) + " samples (as many as value), got " +
                               std::to_string(a.size()));
}

}  // namespace

HistogramResult histogram_of_arrays(const HistogramRequest& r, std::span<const float> value,
                                    std::span<const float> gradmag, std::span<const float> d2) {
  detail::check_axes(r);
  if (detail::over_time(r))
    throw Error("", r.x == Quantity::cov ? "histogram/x" : "histogram/y",
                "cov and time histograms need the steps of a series: use compute_histogram");
  if (r.estimator.outlier_sigmas && !(*r.estimator.outlier_sigmas > 0))
    throw Error("", "estimator/outlier_sigmas", "expected n > 0");
  if (needs_gradmag(r)) check_length(gradmag, value.size(), "histogram/gradmag");
  if (needs_d2(r)) check_length(d2, value.size(), "histogram/d2");

  HistogramResult out;
  const auto t0 = Clock::now();
  hist::OutlierMask mask;
  if (r.estimator.outlier_sigmas) {
    mask = hist::outlier_mask(gradmag, *r.estimator.outlier_sigmas);
    out.outliers = mask.dropped;
  }
  const auto array_of = [&](Quantity q) {
    return q == Quantity::value ? value : q == Quantity::gradmag ? gradmag : d2;
  };
  std::vector<hist::Axis> axes;
  std::vector<std::span<const float>> columns;
  const std::tuple<std::optional<Quantity>, int, const hist::RangeSpec*> specs[3] = {
      {r.x, r.bins_x, &r.range_x}, {r.y, r.bins_y, &r.range_y}, {r.z, r.bins_z, &r.range_z}};
  for (const auto& [q, bins, range] : specs) {
    if (!q) continue;
    axes.push_back(axis_for(*q, bins, *range, array_of(*q), mask.excluded));
    columns.push_back(array_of(*q));
  }
  out.histogram = hist::histogram(axes, columns, mask.excluded);
  out.timings.histogram = since(t0);
  return out;
}

HistogramResult compute_histogram(const Dataset& data, const HistogramRequest& r) {
  r.validate(data);
  const EstimatorOptions& e = r.estimator;
  MeshContext mesh(data, e.k, e.neighbourhood);
  if (detail::over_time(r)) return time_histograms(data, r, mesh);

  const deriv::Gradient g = e.gradient_for(data);
  const bool need_d2 = needs_d2(r);
  const bool need_derivatives = need_d2 || needs_gradmag(r);
  const std::vector<std::size_t> steps = steps_of(data, r);

  // The fused one-pass path, an optimisation with the same result (same axis rule, see
  // axis_for): grids, value × |∇f|, one step, nothing that needs the arrays.
  if (data.structured() && steps.size() == 1 && r.x == Quantity::value &&
      r.y == Quantity::gradmag && !r.z && !e.outlier_sigmas && !percentile(r.range_x) &&
      !percentile(r.range_y)) {
    HistogramResult out;
    auto t0 = Clock::now();
    const StepValues values = smoothed(data, steps[0], e.smooth_levels, mesh);
    out.timings.smooth = since(t0);
    t0 = Clock::now();
    out.histogram = deriv::grid_value_gradient_histogram(
        data.grid(), values.view,
        {.gradient = g, .bins_value = r.bins_x, .bins_gradmag = r.bins_y, .value_range = r.range_x,
         .gradmag_range = r.range_y});
    out.timings.histogram = since(t0);
    out.gradient = deriv::gradient_name(g);
    out.fused = true;
    return out;
  }

  // Arrays over the samples used; a single step's values are viewed, not copied.
  std::vector<float> pooled, gradmag, d2;
  StepValues single;
  StageTimings timings;
  std::uint64_t degenerate = 0, widened = 0;
  const auto take = [](std::vector<float>& to, std::vector<float>&& from) {
    if (to.empty()) to = std::move(from);
    else to.insert(to.end(), from.begin(), from.end());
  };
  for (std::size_t s : steps) {
    auto t0 = Clock::now();
    StepValues v = smoothed(data, s, e.smooth_levels, mesh);
    timings.smooth += since(t0);
    if (need_derivatives) {
      t0 = Clock::now();
      deriv::Derivatives dv =
          derivatives_of(data, v.view, g, need_d2 ? e.second : deriv::SecondDerivative::none, mesh);
      timings.derivatives += since(t0);
      degenerate += dv.degenerate;
      widened += dv.widened;
      take(gradmag, std::move(dv.gradmag));
      take(d2, std::move(dv.d2));
    }
    if (steps.size() == 1) single = std::move(v);
    else append(pooled, v.view);
  }
  const std::span<const float> value = steps.size() == 1 ? single.view : std::span<const float>(pooled);
  HistogramResult out = histogram_of_arrays(r, value, gradmag, d2);
  out.timings.smooth = timings.smooth;
  out.timings.derivatives = timings.derivatives;
  out.degenerate = degenerate;
  out.widened = widened;
  if (need_derivatives) out.gradient = deriv::gradient_name(g);
  return out;
}

DeriveResult derive(const Dataset& data, const DeriveRequest& r) {
  if (r.time_step >= data.steps.size())
    throw Error("", "derive/time_step",
                "expected a step below " + std::to_string(data.steps.size()));
  const EstimatorOptions& e = r.estimator;
  e.validate(data);
  MeshContext mesh(data, e.k, e.neighbourhood);
  DeriveResult out;
  auto t0 = Clock::now();
  {
    StepValues v = smoothed(data, r.time_step, e.smooth_levels, mesh);
    out.values = v.owned.empty() ? std::vector<float>(v.view.begin(), v.view.end()) : std::move(v.owned);
  }
  out.timings.smooth = since(t0);
  const deriv::Gradient g = e.gradient_for(data);
  t0 = Clock::now();
  out.derivatives = derivatives_of(data, out.values, g, e.second, mesh);
  out.timings.derivatives = since(t0);
  out.gradient = deriv::gradient_name(g);
  return out;
}

std::vector<float> smooth(const Dataset& data, std::size_t step, int levels, std::size_t k) {
  if (step >= data.steps.size())
    throw Error("", "smooth/time_step",
                "expected a step below " + std::to_string(data.steps.size()));
  if (levels < 0 || levels > kMaxSmoothLevels)
    throw Error("", "smooth/levels", "expected 0 to " + std::to_string(kMaxSmoothLevels) + " levels");
  MeshContext mesh(data, k, deriv::NeighbourhoodKind::knn);
  StepValues v = smoothed(data, step, levels, mesh);
  return v.owned.empty() ? std::vector<float>(v.view.begin(), v.view.end()) : std::move(v.owned);
}

}  // namespace volsig::stats
