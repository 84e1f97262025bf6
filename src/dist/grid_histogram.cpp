// SPDX-License-Identifier: MIT
// The distributed grid histograms (dist.hpp, docs/DISTRIBUTED.md): what each unit of work
// computes for the histogram engine (unit_histogram.hpp).
// - derivative histograms: (step, block) pairs over the steps used; each reads its block
//   with the ghost layers its stencils need, smooths and differentiates it with the
//   library's own kernels (so every owned node gets the single-process value bit for bit)
//   and keeps the core;
// - CoV and value × CoV: blocks, each reading its box at every step (the per-sample sums
//   run over the steps in order, as hist::time_statistics does);
// - the time histogram: (step, block) pairs, each one row's share, the time axis one bin per
//   step.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "dist/agreed.hpp"
#include "dist/box_reader.hpp"
#include "dist/diy_layer.hpp"
#include "dist/peak_memory.hpp"
#include "deriv/fused_histogram.hpp"
#include "dist/unit_histogram.hpp"
#include "volsig/dist.hpp"
#include "volsig/error.hpp"
#include "volsig/time_stats.hpp"

namespace volsig::dist {

namespace {

using Clock = std::chrono::steady_clock;
using detail::AxisPlan;
using detail::BoxReader;
using detail::Columns;
using detail::volume;

bool needs_d2(const stats::HistogramRequest& r) {
  return r.x == Quantity::d2 || r.y == Quantity::d2 || r.z == Quantity::d2;
}
bool needs_gradmag(const stats::HistogramRequest& r) {
  return r.x == Quantity::gradmag || r.y == Quantity::gradmag;
}
bool over_time(const stats::HistogramRequest& r) {
  return r.x == Quantity::cov || r.y == Quantity::cov || r.y == Quantity::time;
}

std::vector<AxisPlan> axes_of(const stats::HistogramRequest& r) {
  std::vector<AxisPlan> plan;
  const std::tuple<std::optional<Quantity>, int, const hist::RangeSpec*> specs[3] = {
      {r.x, r.bins_x, &r.range_x}, {r.y, r.bins_y, &r.range_y}, {r.z, r.bins_z, &r.range_z}};
  for (const auto& [q, bins, range] : specs)
    if (q) plan.push_back({*q, bins, *range, *q == Quantity::gradmag});
  return plan;
}

// The fused path of stats::compute_histogram per unit (value × |∇f|, no outlier filter,
// no percentile): each block's extents by deriv::grid_value_gradient_extents and its counts
// by deriv::grid_value_gradient_histogram over the agreed ranges, both over the block's own
// nodes of its box (the stencils read the ghost layers around them).
// No gradient array is made, as in one process; bin for bin the arrays path.
template <class UnitOf>
hist::Histogram fused_value_gradient(const std::vector<int>& units, UnitOf&& unit_of, const BoxReader& reader,
                                     deriv::Gradient gradient, const std::vector<AxisPlan>& plan,
                                     const Options& options, Report& rep) {
  using Kind = hist::RangeSpec::Kind;
  struct Unit {
    BoxReader::Box box;
    std::array<Index3, 2> own;  // the block's own nodes, in the box's indices
  };
  const auto make = [&](int u) {
    const auto [block, step] = unit_of(u);
    Unit unit{reader.read(*block, step), {}};
    for (int a = 0; a < 3; ++a) {
      unit.own[0][a] = block->lo[a] - unit.box.lo[a];
      unit.own[1][a] = block->hi[a] - unit.box.lo[a];
    }
    return unit;
  };
  // The boxes are kept between the two passes when they fit (with their ghost layers).
  std::uint64_t box_bytes = 0;
  for (const int u : units) box_bytes += reader.box_nodes(*unit_of(u).first) * sizeof(float);
  rep.kept = box_bytes <= detail::keep_limit(options);
  detail::UnitPasses<Unit, decltype(make)> passes(units, make, rep.kept, rep);
  const auto for_each_unit = [&](auto&& fn) { passes.each(fn); };
  std::vector<double> lo(2, INFINITY), hi(2, -INFINITY);
  std::vector<std::optional<hist::detail::TailSketch>> sketch(2);
  const bool robust = plan[1].range.kind == Kind::automatic;
  if (robust) sketch[1].emplace();
  const auto extent = [](Kind k) { return k == Kind::automatic || k == Kind::exact; };
  if (extent(plan[0].range.kind) || extent(plan[1].range.kind))
    for_each_unit([&](const Unit& unit) {
      const deriv::FusedExtents e =
          deriv::grid_value_gradient_extents(unit.box.geometry, unit.box.values, gradient, unit.own, robust);
      lo[0] = std::min(lo[0], e.value_lo);
      hi[0] = std::max(hi[0], e.value_hi);
      lo[1] = std::min(lo[1], e.gradmag_lo);
      hi[1] = std::max(hi[1], e.gradmag_hi);
      if (robust) sketch[1]->merge(*e.sketch);
    });
  const std::vector<hist::Axis> axes = detail::agreed_axes(plan, lo, hi, sketch, rep);
  detail::RankCounts counts(axes);
  for_each_unit([&](const Unit& unit) {
    hist::Histogram h = deriv::grid_value_gradient_histogram(
        unit.box.geometry, unit.box.values,
        {.gradient = gradient,
         .bins_value = axes[0].bins,
         .bins_gradmag = axes[1].bins,
         .value_range = {.kind = Kind::given, .a = axes[0].min, .b = axes[0].max},
         .gradmag_range = {.kind = Kind::given, .a = axes[1].min, .b = axes[1].max},
         .region = unit.own});
    counts.add(h);
  });
  passes.release();
  return counts.merged(options, rep);
}

}  // namespace

int ghost_layers(const stats::HistogramRequest& r) {
  const int levels = r.estimator.smooth_levels;
  if (over_time(r)) return detail::stencil_ghost_layers(levels, false, false);
  return detail::stencil_ghost_layers(levels, needs_gradmag(r), needs_d2(r));
}

stats::HistogramResult histogram(const GridSource& source, const stats::HistogramRequest& r,
                                 const Options& options, Report* report) {
  const auto t_start = Clock::now();
  Report rep;
  rep.ranks = layer::size();
  std::vector<layer::Block> blocks;  // every block of the decomposition
  detail::agreed([&] {
    Dataset shape;
    shape.geometry = source.geometry;
    shape.steps.resize(source.steps);
    for (auto& s : shape.steps) s.name = source.field;
    shape.source = source.name;
    r.validate(shape);
    if (r.y == Quantity::time && source.steps > static_cast<std::size_t>(hist::kMaxBins))
      throw Error("", "time", "at most " + std::to_string(hist::kMaxBins) + " steps fit a time histogram");
    rep.blocks = detail::checked_blocks(options, source.geometry.node_count(), rep.ranks);
    rep.ghost_layers = options.ghost_layers >= 0 ? options.ghost_layers : ghost_layers(r);
    blocks = layer::all_blocks(source.geometry.dims, rep.blocks);
  });

  std::uint64_t nodes_read = 0;
  const BoxReader reader(source, rep.ghost_layers, r.estimator.smooth_levels, nodes_read);
  const int nblocks = rep.blocks;
  std::vector<AxisPlan> plan = axes_of(r);
  std::vector<int> units;
  std::function<Columns(int)> compute;
  std::uint64_t owned = 0;
  stats::HistogramResult out;
  // The report's totals over the ranks, at the end (collectives: every path calls it once).
  const auto finish = [&](stats::HistogramResult& result) {
    std::vector<std::uint64_t> read{nodes_read};
    layer::all_sum(read);
    rep.nodes_read = read[0];
    rep.seconds = std::chrono::duration<double>(Clock::now() - t_start).count();
    rep.peak_rank_bytes = detail::largest_peak_memory();
    if (report) *report = rep;
    result.timings.histogram = rep.seconds;
    return result;
  };

  if (r.x == Quantity::cov || r.y == Quantity::cov) {
    // Blocks, every step of each: E, Var and Cv per sample over the steps in order.
    units = layer::local_units(nblocks);
    for (const int u : units) owned += volume(blocks[static_cast<std::size_t>(u)]);
    compute = [&](int u) {
      const layer::Block& b = blocks[static_cast<std::size_t>(u)];
      std::vector<ScalarField> steps(source.steps);
      for (std::size_t s = 0; s < source.steps; ++s) {
        const BoxReader::Box box = reader.read(b, s);
        steps[s].values = BoxReader::core(box, b, box.values);
      }
      hist::TimeStatistics ts = hist::time_statistics(steps);
      Columns c;
      c.undefined = ts.undefined;
      if (r.x == Quantity::cov) {
        c.columns.push_back(std::move(ts.cov));
      } else {
        c.columns.push_back(std::move(ts.mean));  // x is value: the mean over time (METHODS.md §6)
        c.columns.push_back(std::move(ts.cov));
      }
      return c;
    };
    for (AxisPlan& p : plan) p.from_zero = false;
  } else if (r.y == Quantity::time) {
    // (step, block) pairs, each its block's share of the step's row.
    const int nt = static_cast<int>(source.steps);
    units = layer::local_units(nblocks * nt);
    for (const int u : units) owned += 2 * volume(blocks[static_cast<std::size_t>(u % nblocks)]);
    compute = [&](int u) {
      const layer::Block& b = blocks[static_cast<std::size_t>(u % nblocks)];
      const std::size_t step = static_cast<std::size_t>(u / nblocks);
      const BoxReader::Box box = reader.read(b, step);
      Columns c;
      c.columns.push_back(BoxReader::core(box, b, box.values));
      c.columns.emplace_back(c.columns[0].size(), static_cast<float>(step));
      return c;
    };
    // The time axis: one bin per step over [-0.5, steps - 0.5] (hist::time_histogram).
    plan[1] = {Quantity::time, nt, {.kind = hist::RangeSpec::Kind::given, .a = -0.5, .b = nt - 0.5}, false};
  } else {
    // (step, block) pairs over the steps used (one, or all of them pooled).
    std::vector<std::size_t> steps;
    if (r.all_steps)
      for (std::size_t s = 0; s < source.steps; ++s) steps.push_back(s);
    else
      steps.push_back(r.time_step.value_or(0));
    const deriv::Gradient gradient = r.estimator.gradient.value_or(deriv::GridDerivativeOptions{}.gradient);
    const bool filter = r.estimator.outlier_sigmas.has_value();  // the filter works on |∇f|
    const bool gradmag = needs_gradmag(r) || filter, d2 = needs_d2(r);
    units = layer::local_units(nblocks * static_cast<int>(steps.size()));
    for (const int u : units) owned += volume(blocks[static_cast<std::size_t>(u % nblocks)]);
    using Kind = hist::RangeSpec::Kind;
    if (r.x == Quantity::value && r.y == Quantity::gradmag && !r.z && !filter &&
        r.range_x.kind != Kind::percentile && r.range_y.kind != Kind::percentile) {
      out.histogram = fused_value_gradient(
          units, [&](int u) { return std::pair{&blocks[static_cast<std::size_t>(u % nblocks)], steps[static_cast<std::size_t>(u / nblocks)]}; },
          reader, gradient, plan, options, rep);
      out.gradient = deriv::gradient_name(gradient);
      out.fused = true;
      return finish(out);
    }
    compute = [&, steps, gradient, gradmag, d2, filter](int u) {
      const layer::Block& b = blocks[static_cast<std::size_t>(u % nblocks)];
      const BoxReader::Box box = reader.read(b, steps[static_cast<std::size_t>(u / nblocks)]);
      deriv::Derivatives dv;
      if (gradmag || d2)
        dv = deriv::grid_derivatives(
            box.geometry, box.values,
            {.gradient = gradient, .second = d2 ? r.estimator.second : deriv::SecondDerivative::none});
      Columns c;
      for (const AxisPlan& p : plan) {
        const std::vector<float>& all = p.quantity == Quantity::value     ? box.values
                                        : p.quantity == Quantity::gradmag ? dv.gradmag
                                                                          : dv.d2;
        c.columns.push_back(BoxReader::core(box, b, all));
      }
      if (filter) c.filter = BoxReader::core(box, b, dv.gradmag);
      return c;
    };
    if (gradmag || d2) out.gradient = deriv::gradient_name(gradient);
  }

  // As compute_histogram: the filter applies to value, |∇f| and f'' histograms, not to the
  // statistics over time.
  const std::optional<double> outliers = over_time(r) ? std::nullopt : r.estimator.outlier_sigmas;
  const detail::UnitResult result = detail::histogram_of_units(units, compute, owned, plan, outliers, options, rep);
  out.histogram = result.histogram;
  out.undefined_cov = result.undefined;
  out.outliers = result.outliers;
  if (r.y == Quantity::time && layer::rank() == 0) out.dynamics = hist::classify_dynamics(out.histogram);
  return finish(out);
}

}  // namespace volsig::dist
