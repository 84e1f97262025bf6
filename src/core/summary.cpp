// SPDX-License-Identifier: MIT
#include "volsig/summary.hpp"

#include <algorithm>
#include <cmath>

namespace volsig {

namespace {

// Combines per-step stats: extremes of the extremes, mean weighted by finite counts.
ScalarStats combine(const std::vector<const ScalarStats*>& parts) {
  ScalarStats out;
  double sum = 0;
  for (const ScalarStats* s : parts) {
    out.nonfinite += s->nonfinite;
    if (s->finite == 0) continue;
    out.min = out.finite ? std::min(out.min, s->min) : s->min;
    out.max = out.finite ? std::max(out.max, s->max) : s->max;
    sum += s->mean * static_cast<double>(s->finite);
    out.finite += s->finite;
  }
  if (out.finite) out.mean = sum / static_cast<double>(out.finite);
  return out;
}

// A grid's unique edges run along the axes: (n_a − 1)·(product of the others) of them
// on axis a, each as long as that axis's spacing.
EdgeStats grid_edges(const GridGeometry& g) {
  EdgeStats e;
  double sum = 0;
  for (int a = 0; a < 3; ++a) {
    std::size_t count = static_cast<std::size_t>(g.dims[a] - 1);
    for (int b = 0; b < 3; ++b)
      if (b != a) count *= static_cast<std::size_t>(g.dims[b]);
    if (count == 0) continue;
    e.edges += count;
    sum += static_cast<double>(count) * g.spacing[a];
    e.max = std::max(e.max, g.spacing[a]);
  }
  if (e.edges) e.mean = sum / static_cast<double>(e.edges);
  return e;
}

}  // namespace

DatasetSummary summarize(const Dataset& data) {
  DatasetSummary s;
  s.kind = data.kind();
  s.points = data.sample_count();
  s.bounds = data.bounds();
  if (data.structured()) {
    const GridGeometry& g = data.grid();
    s.dims = g.dims;
    s.spacing = g.spacing;
    s.origin = g.origin;
    s.direction = g.direction;
    s.cells = 1;
    for (auto d : g.dims) s.cells *= static_cast<std::size_t>(std::max<std::int64_t>(d - 1, 0));
    s.edges = grid_edges(g);
  } else {
    s.cells = data.mesh().tets.size();
    s.edges = compute_edge_stats(data.mesh());
  }
  std::vector<const ScalarStats*> floats, originals;
  for (const ScalarField& f : data.steps) {
    floats.push_back(&f.stats);
    originals.push_back(&f.original);
    s.times.push_back(f.time);
  }
  s.range = combine(floats);
  s.original_range = combine(originals);
  s.time_steps = data.steps.size();
  if (!data.steps.empty()) {
    s.array = data.steps.front().name;
    s.original_type = data.steps.front().original_type;
    s.association = data.steps.front().association;
  }
  return s;
}

}  // namespace volsig
