// SPDX-License-Identifier: MIT
// The distributed histogram over units of work (unit_histogram.hpp).
#include "dist/unit_histogram.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "dist/agreed.hpp"
#include "dist/distributed_select.hpp"
#include "dist/diy_layer.hpp"
#include "hist/exact_sum.hpp"
#include "hist/order_statistics.hpp"
#include "hist/tail_sketch.hpp"
#include "volsig/error.hpp"

namespace volsig::dist::detail {

namespace {

using Kind = hist::RangeSpec::Kind;

}  // namespace

std::uint64_t keep_limit(const Options& options) {
  if (options.keep_bytes > 0) return options.keep_bytes;
  return io::available_memory() / 4 / static_cast<std::uint64_t>(std::max(1, layer::local_size()));
}

RankCounts::RankCounts(const std::vector<hist::Axis>& axes) : axes_(axes) {
  for (std::size_t a = 0; a < axes.size(); ++a) {
    cells_ *= static_cast<std::size_t>(axes[a].bins);
    if (a + 1 < axes.size()) row_ *= static_cast<std::size_t>(axes[a].bins);
  }
  counts_.assign(cells_ + 4 + 2 * row_, 0);
}

void RankCounts::add(const hist::Histogram& h) {
  for (std::size_t i = 0; i < h.counts.size(); ++i) counts_[i] += h.counts[i];
  counts_[cells_] += h.samples;
  counts_[cells_ + 1] += h.out_of_range;
  counts_[cells_ + 2] += h.nonfinite;
  counts_[cells_ + 3] += h.excluded;
  for (std::size_t i = 0; i < h.overflow.size(); ++i) counts_[cells_ + 4 + i] += h.overflow[i];
  for (std::size_t i = 0; i < h.underflow.size(); ++i) counts_[cells_ + 4 + row_ + i] += h.underflow[i];
}

hist::Histogram RankCounts::merged(const Options& options, Report& rep) {
  layer::Traffic traffic;
  const std::vector<std::uint64_t> v = layer::merge_sum(std::move(counts_), options.merge_k, traffic);
  std::vector<std::uint64_t> bytes{traffic.bytes_sent};
  layer::all_sum(bytes);
  rep.reduction_bytes = bytes[0];
  rep.reduction_rounds = traffic.rounds;
  hist::Histogram h;
  if (layer::rank() != 0) return h;
  h.axes = axes_;
  h.counts.assign(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(cells_));
  h.samples = v[cells_];
  h.out_of_range = v[cells_ + 1];
  h.nonfinite = v[cells_ + 2];
  h.excluded = v[cells_ + 3];
  const auto rows = [&](std::size_t from, std::vector<std::uint64_t>& to) {
    const auto first = v.begin() + static_cast<std::ptrdiff_t>(from);
    // As hist::histogram: a row is kept only when something is in it.
    if (std::any_of(first, first + static_cast<std::ptrdiff_t>(row_), [](std::uint64_t c) { return c != 0; }))
      to.assign(first, first + static_cast<std::ptrdiff_t>(row_));
  };
  rows(cells_ + 4, h.overflow);
  rows(cells_ + 4 + row_, h.underflow);
  return h;
}

std::vector<hist::Axis> agreed_axes(const std::vector<AxisPlan>& plan, std::vector<double> lo,
                                    std::vector<double> hi,
                                    const std::vector<std::optional<hist::detail::TailSketch>>& sketch,
                                    Report& rep) {
  layer::all_min(lo);
  layer::all_max(hi);
  rep.all_reduces += 2;
  rep.all_reduce_bytes += 2 * plan.size() * sizeof(double);
  std::vector<hist::Axis> axes(plan.size());
  for (std::size_t a = 0; a < plan.size(); ++a) {
    const AxisPlan& p = plan[a];
    switch (p.range.kind) {
      case Kind::automatic:
      case Kind::exact: {
        std::optional<hist::detail::TailSketch> merged;
        if (sketch[a]) {
          std::vector<std::uint64_t> counts = sketch[a]->counts();
          layer::all_sum(counts);
          ++rep.all_reduces;
          rep.all_reduce_bytes += counts.size() * sizeof(std::uint64_t);
          merged = hist::detail::TailSketch::from_counts(std::move(counts));
        }
        axes[a] = hist::detail::extent_axis(p.quantity, p.bins, p.range.kind, lo[a], hi[a],
                                            merged ? &*merged : nullptr, p.from_zero);
        break;
      }
      case Kind::given:
        if (!(std::isfinite(p.range.a) && std::isfinite(p.range.b) && p.range.a < p.range.b))
          throw Error("", quantity_name(p.quantity), "a given range needs finite a < b");
        axes[a] = hist::detail::bounded_axis(p.quantity, p.bins, p.range.a, p.range.b);
        break;
      case Kind::percentile:
        break;
    }
  }
  return axes;
}

UnitResult histogram_of_units(const std::vector<int>& units, const std::function<Columns(int)>& compute,
                              std::uint64_t owned_samples, const std::vector<AxisPlan>& plan,
                              std::optional<double> outlier_sigmas, const Options& options, Report& rep) {
  // Kept when this rank's columns fit; otherwise each pass computes its units again.
  const std::size_t columns = plan.size() + (outlier_sigmas ? 1 : 0);
  rep.kept = owned_samples * columns * sizeof(float) <= keep_limit(options);
  UnitPasses<Columns, const std::function<Columns(int)>&> passes(units, compute, rep.kept, rep);
  std::uint64_t undefined = 0;  // over the last pass
  const auto for_each_unit = [&](auto&& fn) {
    undefined = 0;
    passes.each([&](const Columns& c) {
      undefined += c.undefined;
      fn(c);
    });
  };

  // The outlier filter (hist::outlier_mask): μ and s of the filter column over every rank,
  // from exact sums; `excluded(c)` is a unit's mask (empty: nothing excluded).
  bool filtering = false;
  double mu = 0, limit = 0;
  if (outlier_sigmas) {
    if (!(std::isfinite(*outlier_sigmas) && *outlier_sigmas > 0))
      throw Error("", "outlier", "n (standard deviations) must be a positive number");
    hist::detail::ExactSum sum;
    std::vector<std::uint64_t> count{0};
    std::vector<double> lowest{INFINITY}, highest{-INFINITY};
    for_each_unit([&](const Columns& c) {
      for (const float v : c.filter)
        if (std::isfinite(v)) {
          sum.add(v);
          ++count[0];
          lowest[0] = std::min(lowest[0], double(v));
          highest[0] = std::max(highest[0], double(v));
        }
    });
    std::vector<std::uint64_t> digits = sum.digits();
    digits.push_back(count[0]);
    layer::all_sum(digits);
    layer::all_min(lowest);
    layer::all_max(highest);
    rep.all_reduces += 3;
    rep.all_reduce_bytes += digits.size() * sizeof(std::uint64_t) + 2 * sizeof(double);
    const std::uint64_t n = digits.back();
    digits.pop_back();
    if (n > 0) {
      mu = hist::detail::ExactSum::from_digits(digits).value() / static_cast<double>(n);
      hist::detail::ExactSum squares;
      for_each_unit([&](const Columns& c) {
        for (const float v : c.filter)
          if (std::isfinite(v)) squares.add((double(v) - mu) * (double(v) - mu));
      });
      std::vector<std::uint64_t> d2 = squares.digits();
      layer::all_sum(d2);
      ++rep.all_reduces;
      rep.all_reduce_bytes += d2.size() * sizeof(std::uint64_t);
      const double stddev = std::sqrt(hist::detail::ExactSum::from_digits(d2).value() / static_cast<double>(n));
      // All values equal: nothing is an outlier, whatever rounding did to μ.
      filtering = lowest[0] != highest[0];
      limit = *outlier_sigmas * stddev;
    }
  }
  const auto excluded = [&](const Columns& c) {
    std::vector<std::uint8_t> mask;
    if (!filtering) return mask;
    mask.resize(c.filter.size(), 0);
    for (std::size_t i = 0; i < c.filter.size(); ++i)
      mask[i] = std::isfinite(c.filter[i]) && std::abs(double(c.filter[i]) - mu) > limit ? 1 : 0;
    return mask;
  };

  // Ranges: min and max of the automatic and exact axes and the robust rule's sketch in one
  // pass; percentiles by exact selection; given ranges as given.
  std::vector<hist::Axis> axes;
  std::vector<double> lo(plan.size(), INFINITY), hi(plan.size(), -INFINITY);
  std::vector<std::optional<hist::detail::TailSketch>> sketch(plan.size());
  bool any_extent = false;
  for (std::size_t a = 0; a < plan.size(); ++a) {
    const Kind kind = plan[a].range.kind;
    any_extent |= kind == Kind::automatic || kind == Kind::exact;
    if (kind == Kind::automatic && hist::has_robust_range(plan[a].quantity)) sketch[a].emplace();
  }
  if (any_extent)
    for_each_unit([&](const Columns& c) {
      const std::vector<std::uint8_t> mask = excluded(c);
      for (std::size_t a = 0; a < plan.size(); ++a) {
        const Kind kind = plan[a].range.kind;
        if (kind != Kind::automatic && kind != Kind::exact) continue;
        for (std::size_t i = 0; i < c.columns[a].size(); ++i) {
          const float v = c.columns[a][i];
          if (!std::isfinite(v) || (!mask.empty() && mask[i] != 0)) continue;
          lo[a] = std::min(lo[a], double(v));
          hi[a] = std::max(hi[a], double(v));
          if (sketch[a]) sketch[a]->add(v);
        }
      }
    });
  axes = agreed_axes(plan, lo, hi, sketch, rep);
  for (std::size_t a = 0; a < plan.size(); ++a) {
    const AxisPlan& p = plan[a];
    if (p.range.kind != Kind::percentile) continue;
    if (!(p.range.a >= 0 && p.range.b <= 100 && p.range.a < p.range.b))
      throw Error("", quantity_name(p.quantity), "percentiles need 0 <= lo < hi <= 100");
    const auto values = [&](auto&& visit) {
      for_each_unit([&](const Columns& c) {
        const std::vector<std::uint8_t> mask = excluded(c);
        for (std::size_t i = 0; i < c.columns[a].size(); ++i)
          if (std::isfinite(c.columns[a][i]) && (mask.empty() || mask[i] == 0)) visit(c.columns[a][i]);
      });
    };
    SelectTraffic traffic;
    const auto [min, max] = distributed_percentiles(values, p.range.a, p.range.b, traffic);
    rep.all_reduces += traffic.all_reduces;
    rep.all_reduce_bytes += traffic.bytes;
    axes[a] = hist::detail::bounded_axis(p.quantity, p.bins, min, max);
  }

  // Counts: per unit, summed on the rank, merged over the ranks.
  RankCounts counts(axes);
  std::uint64_t dropped = 0;
  for_each_unit([&](const Columns& c) {
    const std::vector<std::span<const float>> spans(c.columns.begin(), c.columns.end());
    const std::vector<std::uint8_t> mask = excluded(c);
    dropped += static_cast<std::uint64_t>(std::count(mask.begin(), mask.end(), std::uint8_t{1}));
    counts.add(hist::histogram(axes, spans, mask));
  });
  passes.release();
  hist::Histogram total = counts.merged(options, rep);
  std::vector<std::uint64_t> sums{undefined, dropped};
  layer::all_sum(sums);

  UnitResult out;
  out.undefined = sums[0];
  out.outliers = sums[1];
  out.histogram = std::move(total);
  return out;
}

}  // namespace volsig::dist::detail
