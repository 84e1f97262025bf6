// SPDX-License-Identifier: MIT
// The distributed grid histogram (dist.hpp, docs/DISTRIBUTED.md): blocks with ghost layers
// → smoothing and derivatives per block (the library's own kernels, so every owned node
// gets the serial run's value bit for bit) → axis ranges agreed by all-reduces (min, max,
// the robust rule's sketch, exact order statistics for percentiles) → counts per block,
// summed per rank and merged over the ranks by DIY's merge reduction.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "dist/distributed_select.hpp"
#include "dist/diy_layer.hpp"
#include "hist/order_statistics.hpp"
#include "hist/tail_sketch.hpp"
#include "volsig/dist.hpp"
#include "volsig/error.hpp"
#include "volsig/smoothing.hpp"

namespace volsig::dist {

namespace {

using Clock = std::chrono::steady_clock;

// Runs `work` (local work only: no collective inside) on every rank; when any rank fails,
// every rank throws the error of the lowest failing one, so that no rank is left waiting
// in a collective the failed one never reaches.
template <class Work>
void agreed(Work&& work) {
  std::string mine;
  const auto encode = [](const Error& e) { return e.file() + '\x1f' + e.field() + '\x1f' + e.detail(); };
  try {
    work();
  } catch (const Error& e) {
    mine = encode(e);
  } catch (const std::bad_alloc&) {
    mine = encode(Error("", "", "out of memory on rank " + std::to_string(layer::rank())));
  } catch (const std::exception& e) {
    mine = encode(Error("", "", e.what()));
  }
  const std::string first = layer::first_error(mine);
  if (first.empty()) return;
  const std::size_t a = first.find('\x1f'), b = first.find('\x1f', a + 1);
  throw Error(first.substr(0, a), first.substr(a + 1, b - a - 1), first.substr(b + 1));
}

bool needs_d2(const stats::HistogramRequest& r) {
  return r.x == Quantity::d2 || r.y == Quantity::d2 || r.z == Quantity::d2;
}
bool needs_gradmag(const stats::HistogramRequest& r) {
  return r.x == Quantity::gradmag || r.y == Quantity::gradmag;
}

// One block's owned samples of each quantity the request uses.
struct BlockArrays {
  std::vector<float> value, gradmag, d2;
  const std::vector<float>& of(Quantity q) const {
    return q == Quantity::value ? value : q == Quantity::gradmag ? gradmag : d2;
  }
};

struct AxisPlan {
  Quantity quantity;
  int bins;
  hist::RangeSpec range;
};

class BlockWork {
 public:
  BlockWork(const GridSource& source, const stats::HistogramRequest& r, int ghost)
      : source_(source), request_(r), ghost_(ghost),
        gradient_(r.estimator.gradient.value_or(deriv::GridDerivativeOptions{}.gradient)),
        need_d2_(needs_d2(r)), need_gradmag_(needs_gradmag(r)) {}

  // Reads the block with its ghosts, smooths, differentiates and keeps the core.
  BlockArrays compute(const layer::Block& b, std::uint64_t& nodes_read) const {
    const GridGeometry& g = source_.geometry;
    Index3 lo{}, hi{}, n{};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::max<std::int64_t>(0, b.lo[a] - ghost_);
      hi[a] = std::min<std::int64_t>(g.dims[a], b.hi[a] + ghost_);
      n[a] = hi[a] - lo[a];
    }
    GridGeometry box = g;
    box.dims = n;
    box.origin = g.position(lo[0], lo[1], lo[2]);
    std::vector<float> values(box.node_count());
    source_.read(lo, hi, values);
    nodes_read += values.size();
    if (request_.estimator.smooth_levels > 0)
      values = deriv::smooth_grid(box, values, {.levels = request_.estimator.smooth_levels});
    deriv::Derivatives dv;
    if (need_gradmag_ || need_d2_)
      dv = deriv::grid_derivatives(
          box, values,
          {.gradient = gradient_, .second = need_d2_ ? request_.estimator.second : deriv::SecondDerivative::none});
    BlockArrays out;
    const auto core = [&](const std::vector<float>& all, std::vector<float>& to) {
      const std::int64_t cx = b.hi[0] - b.lo[0], cy = b.hi[1] - b.lo[1], cz = b.hi[2] - b.lo[2];
      to.resize(static_cast<std::size_t>(cx * cy * cz));
      float* p = to.data();
      for (std::int64_t k = b.lo[2]; k < b.hi[2]; ++k)
        for (std::int64_t j = b.lo[1]; j < b.hi[1]; ++j, p += cx) {
          const float* from = all.data() + box.index(b.lo[0] - lo[0], j - lo[1], k - lo[2]);
          std::copy(from, from + cx, p);
        }
    };
    core(values, out.value);
    if (need_gradmag_) core(dv.gradmag, out.gradmag);
    if (need_d2_) core(dv.d2, out.d2);
    return out;
  }

  std::string gradient_name() const {
    return need_gradmag_ || need_d2_ ? std::string(deriv::gradient_name(gradient_)) : std::string();
  }

 private:
  const GridSource& source_;
  const stats::HistogramRequest& request_;
  int ghost_;
  deriv::Gradient gradient_;
  bool need_d2_, need_gradmag_;
};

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

int ghost_layers(const stats::HistogramRequest& r) {
  const int smoothing = static_cast<int>(std::floor(deriv::GridSmoothing{}.cutoff)) *
                        std::max(0, r.estimator.smooth_levels);
  // At the grid's faces the second-difference stencils are centred one node in (grid_second),
  // and f'' by the gradient twice reads the neighbours' gradients: both reach 2 nodes.
  const int derivatives = needs_d2(r) ? 2 : needs_gradmag(r) ? 1 : 0;
  return smoothing + derivatives;
}

stats::HistogramResult histogram(const GridSource& source, const stats::HistogramRequest& r,
                                 const Options& options, Report* report) {
  const auto t_start = Clock::now();
  Report rep;
  rep.ranks = layer::size();
  std::vector<layer::Block> blocks;
  std::vector<AxisPlan> plan;
  agreed([&] {
    Dataset shape;
    shape.geometry = source.geometry;
    shape.steps.resize(1);
    shape.steps[0].name = source.field;
    shape.source = source.name;
    r.validate(shape);
    if (r.estimator.outlier_sigmas)
      throw Error("", "estimator/outlier_sigmas",
                  "the outlier filter does not run distributed yet (its mean and deviation are sums "
                  "in the serial order); run without mpirun");
    if (r.all_steps || (r.time_step && *r.time_step > 0))
      throw Error("", "histogram/time_step", "distributed histograms take one step");
    const std::uint64_t nodes = source.geometry.node_count();
    rep.blocks = options.blocks > 0 ? options.blocks : rep.ranks;
    if (options.blocks < 0 || static_cast<std::uint64_t>(rep.blocks) > nodes)
      throw Error("", "blocks", "expected 1 to " + std::to_string(nodes) + " blocks (one node at least each)");
    if (options.merge_k < 2) throw Error("", "merge_k", "expected a reduction arity of 2 or more");
    rep.ghost_layers = options.ghost_layers >= 0 ? options.ghost_layers : ghost_layers(r);
    blocks = layer::local_blocks(source.geometry.dims, rep.blocks);
    const std::tuple<std::optional<Quantity>, int, const hist::RangeSpec*> specs[3] = {
        {r.x, r.bins_x, &r.range_x}, {r.y, r.bins_y, &r.range_y}, {r.z, r.bins_z, &r.range_z}};
    for (const auto& [q, bins, range] : specs)
      if (q) plan.push_back({*q, bins, *range});
  });

  const BlockWork work(source, r, rep.ghost_layers);
  // Kept when this rank's owned arrays fit; otherwise each pass computes its blocks again.
  std::uint64_t owned = 0;
  for (const auto& b : blocks)
    owned += static_cast<std::uint64_t>((b.hi[0] - b.lo[0]) * (b.hi[1] - b.lo[1]) * (b.hi[2] - b.lo[2]));
  const std::uint64_t keep_limit =
      options.keep_bytes > 0 ? options.keep_bytes
                             : io::available_memory() / 4 / static_cast<std::uint64_t>(std::max(1, layer::local_size()));
  rep.kept = owned * plan.size() * sizeof(float) <= keep_limit;
  std::vector<std::optional<BlockArrays>> kept(blocks.size());
  std::uint64_t nodes_read = 0;
  // Calls fn(arrays) for each of this rank's blocks, from the kept arrays or computed again;
  // a pass is agreed: a block that fails to read fails the pass on every rank.
  const auto for_each_block = [&](auto&& fn) {
    ++rep.passes;
    agreed([&] {
      for (std::size_t i = 0; i < blocks.size(); ++i) {
        if (kept[i]) {
          fn(*kept[i]);
          continue;
        }
        BlockArrays a = work.compute(blocks[i], nodes_read);
        fn(a);
        if (rep.kept) kept[i] = std::move(a);
      }
    });
  };

  // Ranges: min and max of the automatic and exact axes, the robust rule's sketch.
  std::vector<hist::Axis> axes(plan.size());
  {
    std::vector<double> lo(plan.size(), INFINITY), hi(plan.size(), -INFINITY);
    std::vector<std::optional<hist::detail::TailSketch>> sketch(plan.size());
    bool any_extent = false;
    for (std::size_t a = 0; a < plan.size(); ++a) {
      const auto kind = plan[a].range.kind;
      any_extent |= kind == hist::RangeSpec::Kind::automatic || kind == hist::RangeSpec::Kind::exact;
      if (kind == hist::RangeSpec::Kind::automatic && hist::has_robust_range(plan[a].quantity)) sketch[a].emplace();
    }
    if (any_extent)
      for_each_block([&](const BlockArrays& b) {
        for (std::size_t a = 0; a < plan.size(); ++a) {
          const auto kind = plan[a].range.kind;
          if (kind != hist::RangeSpec::Kind::automatic && kind != hist::RangeSpec::Kind::exact) continue;
          for (const float v : b.of(plan[a].quantity)) {
            if (!std::isfinite(v)) continue;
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
        case hist::RangeSpec::Kind::automatic:
        case hist::RangeSpec::Kind::exact: {
          std::optional<hist::detail::TailSketch> merged;
          if (sketch[a]) {
            std::vector<std::uint64_t> counts = sketch[a]->counts();
            layer::all_sum(counts);
            ++rep.all_reduces;
            rep.all_reduce_bytes += counts.size() * sizeof(std::uint64_t);
            merged = hist::detail::TailSketch::from_counts(std::move(counts));
          }
          axes[a] = hist::detail::extent_axis(p.quantity, p.bins, p.range.kind, lo[a], hi[a],
                                              merged ? &*merged : nullptr, p.quantity == Quantity::gradmag);
          break;
        }
        case hist::RangeSpec::Kind::given:
          if (!(std::isfinite(p.range.a) && std::isfinite(p.range.b) && p.range.a < p.range.b))
            throw Error("", quantity_name(p.quantity), "a given range needs finite a < b");
          axes[a] = hist::detail::bounded_axis(p.quantity, p.bins, p.range.a, p.range.b);
          break;
        case hist::RangeSpec::Kind::percentile: {
          if (!(p.range.a >= 0 && p.range.b <= 100 && p.range.a < p.range.b))
            throw Error("", quantity_name(p.quantity), "percentiles need 0 <= lo < hi <= 100");
          const Quantity q = p.quantity;
          const auto values = [&](auto&& visit) {
            for_each_block([&](const BlockArrays& b) {
              for (const float v : b.of(q))
                if (std::isfinite(v)) visit(v);
            });
          };
          SelectTraffic traffic;
          const auto [min, max] = distributed_percentiles(values, p.range.a, p.range.b, traffic);
          rep.all_reduces += traffic.all_reduces;
          rep.all_reduce_bytes += traffic.bytes;
          axes[a] = hist::detail::bounded_axis(q, p.bins, min, max);
          break;
        }
      }
    }
  }

  // Counts: per block, summed on the rank, merged over the ranks.
  std::size_t cells = 1, row = 1;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    cells *= static_cast<std::size_t>(axes[a].bins);
    if (a + 1 < axes.size()) row *= static_cast<std::size_t>(axes[a].bins);
  }
  std::vector<std::uint64_t> mine(cells + 4 + 2 * row, 0);
  for_each_block([&](const BlockArrays& b) {
    std::vector<std::span<const float>> columns;
    for (const AxisPlan& p : plan) columns.emplace_back(b.of(p.quantity));
    const std::vector<std::uint64_t> v = flatten(hist::histogram(axes, columns), cells, row);
    for (std::size_t i = 0; i < v.size(); ++i) mine[i] += v[i];
  });
  kept.clear();
  layer::Traffic traffic;
  std::vector<std::uint64_t> total;
  total = layer::merge_sum(std::move(mine), options.merge_k, traffic);

  // Totals of the report over the ranks.
  std::vector<std::uint64_t> sums{nodes_read, traffic.bytes_sent};
  layer::all_sum(sums);
  rep.nodes_read = sums[0];
  rep.reduction_bytes = sums[1];
  rep.reduction_rounds = traffic.rounds;
  rep.seconds = std::chrono::duration<double>(Clock::now() - t_start).count();
  if (report) *report = rep;

  stats::HistogramResult out;
  out.gradient = work.gradient_name();
  if (layer::rank() == 0) out.histogram = unflatten(axes, total, cells, row);
  out.timings.histogram = rep.seconds;
  return out;
}

}  // namespace volsig::dist
