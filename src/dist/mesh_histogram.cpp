// SPDX-License-Identifier: MIT
// The distributed mesh histograms (dist.hpp, docs/DISTRIBUTED.md): each block of the k-d
// decomposition (mesh_blocks.hpp) differentiates its points with their ghosts by the
// library's own mesh kernels, and its own points' columns go to the histogram engine
// (unit_histogram.hpp), as the grid blocks' do.
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "dist/agreed.hpp"
#include "dist/diy_layer.hpp"
#include "dist/mesh_blocks.hpp"
#include "dist/peak_memory.hpp"
#include "dist/unit_histogram.hpp"
#include "volsig/dist.hpp"
#include "volsig/error.hpp"

namespace volsig::dist {

namespace {

bool uses(const stats::HistogramRequest& r, Quantity q) { return r.x == q || r.y == q || r.z == q; }

// A power of two, at least `n` (DIY's k-d tree cuts such a number of blocks).
int power_of_two_at_least(int n) {
  int p = 1;
  while (p < n) p *= 2;
  return p;
}

}  // namespace

stats::HistogramResult histogram(const MeshSource& source, const stats::HistogramRequest& r, const Options& options,
                                 Report* report) {
  const auto t_start = std::chrono::steady_clock::now();
  Report rep;
  rep.ranks = layer::size();
  const stats::EstimatorOptions& e = r.estimator;
  const bool d2 = uses(r, Quantity::d2);
  const bool gradmag = uses(r, Quantity::gradmag) || e.outlier_sigmas.has_value();  // the filter works on |∇f|
  deriv::Gradient gradient = deriv::Gradient::knn_wls;
  MeshShare share;
  detail::agreed([&] {
    Dataset shape;
    shape.source = source.name;
    shape.geometry = TetMesh{};
    shape.steps.resize(source.steps);
    r.validate(shape);
    gradient = e.gradient_for(shape);
    if (uses(r, Quantity::cov) || uses(r, Quantity::time) || r.all_steps)
      throw Error("", "histogram", "the distributed mesh statistics take one step (no CoV, time histogram or pooled steps yet)");
    if (e.neighbourhood != deriv::NeighbourhoodKind::knn)
      throw Error("", "estimator/neighbourhood", "the distributed mesh statistics use the k nearest neighbours");
    if (e.smooth_levels > 0)
      throw Error("", "estimator/smooth_levels", "the distributed mesh statistics do not smooth yet");
    if (d2 && e.second != deriv::SecondDerivative::hessian)
      throw Error("", "estimator/second", "the distributed mesh f'' is the Hessian path's");
    if (options.blocks < 0) throw Error("", "blocks", "expected 1 block or more");
    // DIY's k-d tree cuts a power of two of blocks; one process without MPI is one block.
    rep.blocks = layer::launched_by_mpi() ? power_of_two_at_least(std::max(options.blocks, rep.ranks)) : 1;
    share = source.share(layer::rank(), rep.ranks, r.time_step.value_or(0));
  });

  detail::MeshGathering gathering;
  const std::vector<detail::MeshBlock> blocks =
      detail::mesh_blocks(source, std::move(share), rep.blocks, e.k, gradient,
                          options.ghost_layers == 0   ? detail::Ghosts::none
                          : options.ghost_layers == 1 ? detail::Ghosts::points
                                                      : detail::Ghosts::points_and_cells,
                          gathering);

  // Each block's own columns (computed once: the ghost gathering is the expensive part).
  std::vector<detail::Columns> columns(blocks.size());
  std::vector<std::uint64_t> totals{0, 0, 0};  // degenerate, widened, points with ghosts
  detail::agreed([&] {
    for (std::size_t i = 0; i < blocks.size(); ++i) {
      const detail::MeshBlock& b = blocks[i];
      totals[2] += b.index.size();
      deriv::Derivatives dv;
      if (gradmag || d2) {
        const TetMesh mesh{b.points, b.tets};
        std::optional<deriv::Neighbours> found;
        if (!b.knn) found = deriv::knn_neighbours(b.points, e.k);
        const deriv::Neighbours& nb = b.knn ? *b.knn : *found;
        dv = deriv::mesh_derivatives(mesh, b.values, nb,
                                     {.gradient = gradient,
                                      .second = d2 ? e.second : deriv::SecondDerivative::none,
                                      .counted = b.own});
        totals[0] += dv.degenerate;
        totals[1] += dv.widened;
      }
      const auto own = [&](const std::vector<float>& all) {
        std::vector<float> v;
        v.reserve(b.own.size());
        for (const std::uint32_t a : b.own) v.push_back(all[a]);
        return v;
      };
      detail::Columns& c = columns[i];
      for (const std::optional<Quantity>& q : {std::optional<Quantity>(r.x), r.y, r.z}) {
        if (!q) continue;
        c.columns.push_back(*q == Quantity::value ? own(b.values) : *q == Quantity::gradmag ? own(dv.gradmag) : own(dv.d2));
      }
      if (e.outlier_sigmas) c.filter = own(dv.gradmag);
    }
  });

  std::vector<detail::AxisPlan> plan;
  const std::tuple<std::optional<Quantity>, int, const hist::RangeSpec*> specs[3] = {
      {r.x, r.bins_x, &r.range_x}, {r.y, r.bins_y, &r.range_y}, {r.z, r.bins_z, &r.range_z}};
  for (const auto& [q, bins, range] : specs)
    if (q) plan.push_back({*q, bins, *range, *q == Quantity::gradmag});
  std::vector<int> units;
  std::uint64_t owned = 0;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    units.push_back(static_cast<int>(i));
    owned += blocks[i].own.size();
  }
  const detail::UnitResult result = detail::histogram_of_units(
      units, [&](int u) { return columns[static_cast<std::size_t>(u)]; }, owned, plan, e.outlier_sigmas, options,
      rep);

  stats::HistogramResult out;
  out.histogram = result.histogram;
  out.outliers = result.outliers;
  layer::all_sum(totals);
  out.degenerate = totals[0];
  out.widened = totals[1];
  if (gradmag || d2) out.gradient = deriv::gradient_name(gradient);
  rep.nodes_read = totals[2];
  std::vector<std::uint64_t> ghosts{gathering.ghost_points, gathering.ghost_tets, gathering.traffic.bytes_sent};
  layer::all_sum(ghosts);
  rep.ghost_points = ghosts[0];
  rep.ghost_cells = ghosts[1];
  rep.ghost_bytes = ghosts[2];
  rep.ill_conditioned = gathering.ill_conditioned;
  rep.kd_rounds = gathering.kd_rounds;
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  rep.peak_rank_bytes = detail::largest_peak_memory();
  if (report) *report = rep;
  out.timings.histogram = rep.seconds;
  return out;
}

}  // namespace volsig::dist
