// SPDX-License-Identifier: MIT
// Histograms and derivative arrays from the session's cache: the same axes and counts as
// stats::compute_histogram (METHODS.md §4–§6), without recomputing what is cached; and
// the arcs found in one (docs/ARCS.md).
#include <chrono>
#include <string>

#include "fused_histogram.hpp"
#include "session_impl.hpp"
#include "volsig/error.hpp"

namespace volsig {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

bool uses(const stats::HistogramRequest& r, Quantity q) {
  return r.x == q || r.y == std::optional<Quantity>(q) || r.z == std::optional<Quantity>(q);
}
bool percentile(const hist::RangeSpec& s) { return s.kind == hist::RangeSpec::Kind::percentile; }

void append(std::vector<float>& to, std::span<const float> from) {
  to.insert(to.end(), from.begin(), from.end());
}

}  // namespace

stats::HistogramResult Session::Impl::histogram(const stats::HistogramRequest& r, detail::JobState* job) {
  r.validate(data);
  const stats::EstimatorOptions& e = r.estimator;
  if (job) job->report("histogram", 0.0);
  // Statistics over time need every step at once: the pipeline computes them directly.
  if (r.x == Quantity::cov || uses(r, Quantity::cov) || uses(r, Quantity::time))
    return stats::compute_histogram(data, r);

  std::vector<std::size_t> steps;
  if (r.all_steps)
    for (std::size_t s = 0; s < data.steps.size(); ++s) steps.push_back(s);
  else
    steps.push_back(r.time_step.value_or(0));
  const bool need_d2 = uses(r, Quantity::d2);
  const bool need_gradient = need_d2 || uses(r, Quantity::gradmag) || e.outlier_sigmas.has_value();

  stats::HistogramResult out;
  if (need_gradient) out.gradient = deriv::gradient_name(e.gradient_for(data));

  // Grids, value × |∇f| of one step with nothing that needs the |∇f| array: one fused
  // stencil pass answers sooner than binning even a cached ∇f (docs/PERFORMANCE.md: about
  // 3× on 256³), and stores nothing.
  if (data.structured() && steps.size() == 1 && r.x == Quantity::value &&
      r.y == std::optional<Quantity>(Quantity::gradmag) && !r.z && !e.outlier_sigmas &&
      !percentile(r.range_x) && !percentile(r.range_y)) {
    auto t0 = Clock::now();
    const session::ValuesPtr v = values(steps[0], e, job);
    out.timings.smooth = since(t0);
    if (job) job->report("histogram", 0.3);
    t0 = Clock::now();
    out.histogram = deriv::grid_value_gradient_histogram(
        data.grid(), *v,
        {.gradient = e.gradient_for(data), .bins_value = r.bins_x, .bins_gradmag = r.bins_y,
         .value_range = r.range_x, .gradmag_range = r.range_y});
    out.timings.histogram = since(t0);
    out.fused = true;
    return out;
  }

  // The arrays of the steps used; one step's arrays are the cached ones, not copies.
  std::vector<session::ValuesPtr> value_parts;
  std::vector<session::ArrayPtr> d2_parts;
  std::vector<std::shared_ptr<const session::GradientArrays>> gradient_parts;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const double base = 0.9 * static_cast<double>(i) / steps.size();
    if (job) job->report("smoothing", base);
    auto t0 = Clock::now();
    value_parts.push_back(values(steps[i], e, job));
    out.timings.smooth += since(t0);
    t0 = Clock::now();
    if (job && need_gradient) job->report("derivatives", base + 0.3 / steps.size());
    // f'' first: computing it stores ∇f too.
    if (need_d2) d2_parts.push_back(d2(steps[i], e, job));
    if (need_gradient) {
      gradient_parts.push_back(gradient(steps[i], e, job));
      out.degenerate += gradient_parts.back()->degenerate;
      out.widened += gradient_parts.back()->widened;
    }
    out.timings.derivatives += since(t0);
  }
  if (job) {
    job->check();
    job->report("histogram", 0.9);
  }
  const auto t0 = Clock::now();
  std::vector<float> pooled_value, pooled_gradmag, pooled_d2;
  std::span<const float> value, gradmag, d2;
  if (steps.size() == 1) {
    value = *value_parts[0];
    if (need_gradient) gradmag = gradient_parts[0]->gradmag;
    if (need_d2) d2 = *d2_parts[0];
  } else {
    for (std::size_t i = 0; i < steps.size(); ++i) {
      append(pooled_value, *value_parts[i]);
      if (need_gradient) append(pooled_gradmag, gradient_parts[i]->gradmag);
      if (need_d2) append(pooled_d2, *d2_parts[i]);
    }
    value = pooled_value;
    gradmag = pooled_gradmag;
    d2 = pooled_d2;
  }
  stats::HistogramResult h = stats::histogram_of_arrays(r, value, gradmag, d2);
  out.histogram = std::move(h.histogram);
  out.outliers = h.outliers;
  out.timings.histogram = since(t0);
  return out;
}

stats::HistogramResult Session::histogram(const stats::HistogramRequest& request) {
  return impl_->histogram(request, nullptr);
}

Session::FoundArcs Session::find_arcs(std::size_t step) {
  stats::HistogramRequest request;
  request.x = Quantity::value;
  request.y = Quantity::gradmag;
  request.bins_x = request.bins_y = 256;
  request.time_step = step;
  request.estimator = estimator();
  FoundArcs found{impl_->histogram(request, nullptr).histogram, {}};
  found.arcs = arcs::detect_arcs(found.histogram);
  return found;
}

std::shared_ptr<Job<stats::HistogramResult>> Session::histogram_job(const stats::HistogramRequest& request) {
  request.validate(impl_->data);  // bad requests fail here, not in the background
  Impl* impl = impl_.get();
  return impl->start<stats::HistogramResult>(
      [impl, request](detail::JobState& job) { return impl->histogram(request, &job); });
}

namespace {

void check_derive(const Dataset& d, const stats::DeriveRequest& request) {
  if (request.time_step >= d.steps.size())
    throw Error(d.source, "derive/time_step", "expected a step below " + std::to_string(d.steps.size()));
  const stats::EstimatorOptions& e = request.estimator;
  e.validate(d);
  if (!d.structured() && e.second == deriv::SecondDerivative::laplacian)
    throw Error(d.source, "estimator/second", "laplacian needs a grid; use twice or hessian on meshes");
}

void check_smoothed(const Dataset& d, std::size_t step, const stats::EstimatorOptions& estimator) {
  if (step >= d.steps.size())
    throw Error(d.source, "smooth/time_step", "expected a step below " + std::to_string(d.steps.size()));
  if (estimator.smooth_levels < 0 || estimator.smooth_levels > stats::kMaxSmoothLevels)
    throw Error("", "smooth/levels", "expected 0 to " + std::to_string(stats::kMaxSmoothLevels) + " levels");
  estimator.validate(d);
}

}  // namespace

stats::DeriveResult Session::Impl::derive(const stats::DeriveRequest& request, detail::JobState* job) {
  const stats::EstimatorOptions& e = request.estimator;
  stats::DeriveResult out;
  auto t0 = Clock::now();
  out.values = values(request.time_step, e, job)->to_vector();
  out.timings.smooth = since(t0);
  t0 = Clock::now();
  // f'' first: computing it stores ∇f too.
  if (e.second != deriv::SecondDerivative::none) out.derivatives.d2 = *d2(request.time_step, e, job);
  const auto g = gradient(request.time_step, e, job);
  out.derivatives.gx = g->gx;
  out.derivatives.gy = g->gy;
  out.derivatives.gz = g->gz;
  out.derivatives.gradmag = g->gradmag;
  out.derivatives.degenerate = g->degenerate;
  out.derivatives.widened = g->widened;
  out.timings.derivatives = since(t0);
  out.gradient = deriv::gradient_name(e.gradient_for(data));
  return out;
}

stats::DeriveResult Session::derive(const stats::DeriveRequest& request) {
  check_derive(impl_->data, request);
  return impl_->derive(request, nullptr);
}

std::shared_ptr<Job<stats::DeriveResult>> Session::derive_job(const stats::DeriveRequest& request) {
  check_derive(impl_->data, request);
  Impl* impl = impl_.get();
  return impl->start<stats::DeriveResult>(
      [impl, request](detail::JobState& job) { return impl->derive(request, &job); });
}

std::vector<float> Session::smoothed(std::size_t step, const stats::EstimatorOptions& estimator) {
  check_smoothed(impl_->data, step, estimator);
  return impl_->values(step, estimator)->to_vector();
}

std::shared_ptr<Job<std::vector<float>>> Session::smoothed_job(std::size_t step,
                                                               const stats::EstimatorOptions& estimator) {
  check_smoothed(impl_->data, step, estimator);
  Impl* impl = impl_.get();
  return impl->start<std::vector<float>>(
      [impl, step, estimator](detail::JobState& job) { return impl->values(step, estimator, &job)->to_vector(); });
}

}  // namespace volsig
