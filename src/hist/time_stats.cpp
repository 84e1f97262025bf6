// SPDX-License-Identifier: MIT
// Time-varying statistics (METHODS.md §6): per-sample E, Var, Cv over the steps of a series,
// the time histogram, and the static/dynamic classification.
#include "volsig/time_stats.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "volsig/error.hpp"

namespace volsig::hist {

namespace {

constexpr std::size_t kBlock = 1 << 14;

void check_steps(const std::vector<ScalarField>& steps) {
  if (steps.empty()) throw Error("", "time", "a time series needs at least one step");
  for (const auto& s : steps)
    if (s.values.size() != steps[0].values.size())
      throw Error("", "time", "time steps differ in sample count (" +
                                  std::to_string(s.values.size()) + " vs " +
                                  std::to_string(steps[0].values.size()) + ")");
}

// The value axis over all steps: automatic ranges combine the per-step ranges, percentiles
// need every value at once.
Axis value_axis(const std::vector<ScalarField>& steps, int bins, const RangeSpec& range) {
  if (range.kind == RangeSpec::Kind::given) return make_axis(Quantity::value, bins, range, {});
  if (range.kind == RangeSpec::Kind::percentile) {
    std::vector<float> all;
    all.reserve(steps.size() * steps[0].values.size());
    for (const auto& s : steps) all.insert(all.end(), s.values.begin(), s.values.end());
    return make_axis(Quantity::value, bins, range, all);
  }
  std::vector<float> ends;  // each step's finite min and max (exact: they were floats)
  for (const auto& s : steps) {
    const ScalarStats st = compute_stats(s.values);
    if (st.finite == 0) continue;
    ends.push_back(static_cast<float>(st.min));
    ends.push_back(static_cast<float>(st.max));
  }
  return make_axis(Quantity::value, bins, {}, ends);
}

}  // namespace

TimeStatistics time_statistics(const std::vector<ScalarField>& steps) {
  check_steps(steps);
  const std::size_t n = steps[0].values.size();
  const double t = static_cast<double>(steps.size());
  TimeStatistics out;
  out.mean.resize(n);
  out.variance.resize(n);
  out.cov.resize(n);
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<std::uint64_t> undefined(blocks, 0), nonfinite(blocks, 0);
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    const std::size_t end = std::min(n, (b + 1) * kBlock);
    for (std::size_t i = b * kBlock; i < end; ++i) {
      double sum = 0, sum2 = 0;  // over the steps in order: independent of threads
      for (const auto& s : steps) {
        const double v = s.values[i];
        sum += v;
        sum2 += v * v;
      }
      const double e = sum / t;
      const double var = std::max(0.0, sum2 / t - e * e);
      if (!std::isfinite(e) || !std::isfinite(var)) {
        out.mean[i] = out.variance[i] = out.cov[i] = kNaN;
        ++nonfinite[b];
        continue;
      }
      out.mean[i] = static_cast<float>(e);
      out.variance[i] = static_cast<float>(var);
      if (e == 0) {  // METHODS.md §6 decision: undefined, excluded and counted
        out.cov[i] = kNaN;
        ++undefined[b];
      } else {
        out.cov[i] = static_cast<float>(std::sqrt(var) / e);
      }
    }
  });
  for (std::size_t b = 0; b < blocks; ++b) {
    out.undefined += undefined[b];
    out.nonfinite += nonfinite[b];
  }
  return out;
}

Histogram time_histogram(const std::vector<ScalarField>& steps, int bins, const RangeSpec& range) {
  check_steps(steps);
  const int nt = static_cast<int>(steps.size());
  if (nt > kMaxBins)
    throw Error("", "time", "at most " + std::to_string(kMaxBins) + " steps fit a time histogram");
  Histogram h;
  h.axes = {value_axis(steps, bins, range),
            Axis{.quantity = Quantity::time, .bins = nt, .min = -0.5, .max = nt - 0.5}};
  h.counts.assign(static_cast<std::size_t>(bins) * static_cast<std::size_t>(nt), 0);
  // Row by row: no concatenated copy of the series is needed.
  for (int t = 0; t < nt; ++t) {
    const Histogram row = histogram({h.axes[0]}, {steps[static_cast<std::size_t>(t)].values});
    std::copy(row.counts.begin(), row.counts.end(),
              h.counts.begin() + static_cast<std::ptrdiff_t>(t) * bins);
    h.samples += row.samples;
    h.out_of_range += row.out_of_range;
    h.nonfinite += row.nonfinite;
  }
  return h;
}

Dynamics classify_dynamics(const Histogram& time_hist, double threshold) {
  if (time_hist.axes.size() != 2)
    throw Error("", "time", "classify_dynamics needs a time histogram (value × time)");
  const auto nx = static_cast<std::size_t>(time_hist.axes[0].bins);
  const auto nt = static_cast<std::size_t>(time_hist.axes[1].bins);
  Dynamics d{.max_row_distance = 0, .is_static = true, .threshold = threshold};
  const auto row_total = [&](std::size_t t) {
    std::uint64_t s = 0;
    for (std::size_t x = 0; x < nx; ++x) s += time_hist.counts[x + nx * t];
    return s;
  };
  for (std::size_t t = 1; t < nt; ++t) {
    const std::uint64_t na = row_total(t - 1), nb = row_total(t);
    double tv = 0;
    if (na == 0 || nb == 0) {
      tv = (na == nb) ? 0.0 : 1.0;  // an empty row against a full one: disjoint
    } else {
      // Total-variation distance ½ Σ |p − q| between the normalised rows.
      for (std::size_t x = 0; x < nx; ++x)
        tv += std::abs(double(time_hist.counts[x + nx * (t - 1)]) / double(na) -
                       double(time_hist.counts[x + nx * t]) / double(nb));
      tv *= 0.5;
    }
    d.max_row_distance = std::max(d.max_row_distance, tv);
  }
  d.is_static = d.max_row_distance < threshold;
  return d;
}

}  // namespace volsig::hist
