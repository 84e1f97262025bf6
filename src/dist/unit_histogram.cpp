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

// The histogram as one vector of counts (fixed length, so ranks add them element by
// element): the bins, the four totals, then the overflow and underflow rows in full.
std::vector<std::uint64_t> flatten(const hist::Histogram& h, std::size_t cells, std::size_t row) {
  std::vector<std::uint64_t> v(cells + 4 + 2 * row, 0);
  std::copy(h.counts.begin(), h.counts.end(), v.begin());
  v[cells] = h.samples;
  v[cells + 1] = h.out_of_range;
  v[cells + 2] = h.nonfinite;
  v[cells + 3] = h.excluded;
  std::copy(h.overflow.begin(), h.overflow.end(), v.begin() + static_cast<std::ptrdiff_t>(cells + 4));
  std::copy(h.underflow.begin(), h.underflow.end(),
            v.begin() + static_cast<std::ptrdiff_t>(cells + 4 + row));
  return v;
}

hist::Histogram unflatten(const std::vector<hist::Axis>& axes, const std::vector<std::uint64_t>& v,
                          std::size_t cells, std::size_t row) {
  hist::Histogram h;
  h.axes = axes;
  h.counts.assign(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(cells));
  h.samples = v[cells];
  h.out_of_range = v[cells + 1];
  h.nonfinite = v[cells + 2];
  h.excluded = v[cells + 3];
  const auto rows = [&](std::size_t from, std::vector<std::uint64_t>& to) {
    const auto first = v.begin() + static_cast<std::ptrdiff_t>(from);
    // As hist::histogram: a row is kept only when something is in it.
    if (std::any_of(first, first + static_cast<std::ptrdiff_t>(row), [](std::uint64_t c) { return c != 0; }))
      to.assign(first, first + static_cast<std::ptrdiff_t>(row));
  };
  rows(cells + 4, h.overflow);
  rows(cells + 4 + row, h.underflow);
  return h;
}

}  // namespace

UnitResult histogram_of_units(const std::vector<int>& units, const std::function<Columns(int)>& compute,
                              std::uint64_t owned_samples, const std::vector<AxisPlan>& plan,
                              std::optional<double> outlier_sigmas, const Options& options, Report& rep) {
  // Kept when this rank's columns fit; otherwise each pass computes its units again.
  const std::uint64_t keep_limit =
      options.keep_bytes > 0
          ? options.keep_bytes
          : io::available_memory() / 4 / static_cast<std::uint64_t>(std::max(1, layer::local_size()));
  const std::size_t columns = plan.size() + (outlier_sigmas ? 1 : 0);
  rep.kept = owned_samples * columns * sizeof(float) <= keep_limit;
  std::vector<std::optional<Columns>> kept(units.size());
  std::uint64_t undefined = 0;
  // Calls fn(columns) for each unit, from the kept columns or computed again; a pass is
  // agreed: a unit that fails (a read) fails the pass on every rank.
  const auto for_each_unit = [&](auto&& fn) {
    ++rep.passes;
    undefined = 0;
    agreed([&] {
      for (std::size_t i = 0; i < units.size(); ++i) {
        if (!kept[i]) {
          Columns c = compute(units[i]);
          if (!rep.kept) {
            undefined += c.undefined;
            fn(c);
            continue;
          }
          kept[i] = std::move(c);
        }
        undefined += kept[i]->undefined;
        fn(*kept[i]);
      }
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
  std::vector<hist::Axis> axes(plan.size());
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
  layer::all_min(lo);
  layer::all_max(hi);
  rep.all_reduces += 2;
  rep.all_reduce_bytes += 2 * plan.size() * sizeof(double);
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
      case Kind::percentile: {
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
        break;
      }
    }
  }

  // Counts: per unit, summed on the rank, merged over the ranks.
  std::size_t cells = 1, row = 1;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    cells *= static_cast<std::size_t>(axes[a].bins);
    if (a + 1 < axes.size()) row *= static_cast<std::size_t>(axes[a].bins);
  }
  std::vector<std::uint64_t> mine(cells + 4 + 2 * row, 0);
  std::uint64_t dropped = 0;
  for_each_unit([&](const Columns& c) {
    const std::vector<std::span<const float>> spans(c.columns.begin(), c.columns.end());
    const std::vector<std::uint8_t> mask = excluded(c);
    dropped += static_cast<std::uint64_t>(std::count(mask.begin(), mask.end(), std::uint8_t{1}));
    const std::vector<std::uint64_t> v = flatten(hist::histogram(axes, spans, mask), cells, row);
    for (std::size_t i = 0; i < v.size(); ++i) mine[i] += v[i];
  });
  kept.clear();
  layer::Traffic traffic;
  const std::vector<std::uint64_t> total = layer::merge_sum(std::move(mine), options.merge_k, traffic);
  std::vector<std::uint64_t> sums{traffic.bytes_sent, undefined, dropped};
  layer::all_sum(sums);
  rep.reduction_bytes = sums[0];
  rep.reduction_rounds = traffic.rounds;

  UnitResult out;
  out.undefined = sums[1];
  out.outliers = sums[2];
  if (layer::rank() == 0) out.histogram = unflatten(axes, total, cells, row);
  return out;
}

}  // namespace volsig::dist::detail
