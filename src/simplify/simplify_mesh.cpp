// SPDX-License-Identifier: MIT
// The greedy simplification (docs/SIMPLIFY.md "Order"): every vertex's cheapest valid
// collapse in a priority queue, re-checked when it comes up (the mesh around it may have
// changed since) and applied, until the target number of tets is reached.
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>
#include <queue>

#include "simplify/collapse_mesh.hpp"
#include "volsig/error.hpp"
#include "volsig/neighbours.hpp"
#include "volsig/sample_gradient.hpp"
#include "volsig/simplify.hpp"

namespace volsig::simplify {

namespace {

void check_options(const TetMesh& mesh, std::span<const float> values, const SimplifyOptions& o) {
  if (mesh.tets.empty()) throw Error("", "mesh", "has no tets to simplify");
  if (values.size() != mesh.points.size())
    throw Error("", "values", std::to_string(values.size()) + " values for " + std::to_string(mesh.points.size()) + " points");
  if (!(o.target > 0 && o.target <= 1)) throw Error("", "target", "expected a fraction of the tets in (0, 1]");
  if (!(o.min_quality >= 0 && o.min_quality < 1)) throw Error("", "min_quality", "expected a mean ratio in [0, 1)");
  if (!(o.surface_tolerance >= 0 && std::isfinite(o.surface_tolerance)))
    throw Error("", "surface_tolerance", "expected a fraction of the box diagonal ≥ 0");
  if (!(o.histogram_weight >= 0 && std::isfinite(o.histogram_weight)))
    throw Error("", "histogram_weight", "expected a weight ≥ 0");
  if (!(o.balance_weight >= 0 && std::isfinite(o.balance_weight)))
    throw Error("", "balance_weight", "expected a weight ≥ 0");
  if (!(o.feature_weight >= 0 && std::isfinite(o.feature_weight)))
    throw Error("", "feature_weight", "expected a weight ≥ 0");
  if (o.cost_bins < 2 || o.cost_bins > hist::kMaxBins)
    throw Error("", "cost_bins", "expected 2 to " + std::to_string(hist::kMaxBins) + " bins per axis");
  if (o.gradient != deriv::Gradient::knn_ls && o.gradient != deriv::Gradient::knn_wls &&
      o.gradient != deriv::Gradient::knn_wls_dc)
    throw Error("", "gradient", "expected a mesh estimator (" + deriv::gradient_names(false) + ")");
}

struct Entry {
  double cost;
  std::uint32_t vertex, stamp;
  bool operator>(const Entry& e) const { return cost > e.cost || (cost == e.cost && vertex > e.vertex); }
};

}  // namespace

FeatureZone box_zone(double v0, double v1, double g0, double g1) {
  if (!(v0 <= v1 && g0 <= g1)) throw Error("", "box", "expected v0 ≤ v1 and g0 ≤ g1");
  FeatureZone z;
  z.contains = [=](double v, double g) { return v >= v0 && v <= v1 && g >= g0 && g <= g1; };
  char text[160];
  std::snprintf(text, sizeof text, "box value [%g, %g] x |grad f| [%g, %g]", v0, v1, g0, g1);
  z.description = text;
  return z;
}

std::vector<float> ring_gradient_magnitude(const TetMesh& mesh, std::span<const float> values,
                                           deriv::Gradient gradient) {
  const deriv::Neighbours rings = deriv::ring_neighbours(mesh, 1);
  std::vector<float> g(mesh.points.size(), 0.0f);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, g.size(), 1024), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const Vec3 d = deriv::sample_gradient(gradient, mesh.points, values, i, rings.of(i));
      g[i] = static_cast<float>(std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
    }
  });
  return g;
}

SimplifyResult simplify_mesh(const TetMesh& mesh, std::span<const float> values, const FeatureZone& zone,
                             const SimplifyOptions& options) {
  check_options(mesh, values, options);
  const auto t0 = std::chrono::steady_clock::now();
  detail::CollapseMesh m(mesh, values, zone, options);
  SimplifyResult r;
  r.min_quality_before = m.min_quality();
  const auto target = static_cast<std::size_t>(std::ceil(options.target * static_cast<double>(mesh.tets.size())));
  const std::size_t n = m.points();

  // Every vertex's cheapest collapse, in parallel (the evaluation only reads the mesh).
  std::vector<detail::Candidate> best(n);
  tbb::enumerable_thread_specific<detail::Scratch> scratch;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256), [&](const auto& range) {
    detail::Scratch& s = scratch.local();
    for (std::size_t a = range.begin(); a != range.end(); ++a) best[a] = m.best(static_cast<std::uint32_t>(a), s);
  });
  std::vector<std::uint32_t> stamp(n, 0);
  std::vector<std::uint8_t> blocked(n, 0);
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  for (std::uint32_t a = 0; a < n; ++a) {
    if (best[a].to != detail::kNone)
      queue.push({best[a].cost, a, 0});
    else
      blocked[a] = m.alive(a) ? 1 : 0;
  }

  detail::Scratch s;
  std::vector<std::uint32_t> touched;
  const double slack = 0.02 * options.balance_weight;
  auto refresh = [&](std::uint32_t v) {
    best[v] = m.best(v, s);
    ++stamp[v];
    blocked[v] = best[v].to == detail::kNone ? 1 : 0;
    if (!blocked[v]) queue.push({best[v].cost, v, stamp[v]});
  };
  while (m.alive_tets() > target && !queue.empty()) {
    const Entry e = queue.top();
    queue.pop();
    if (e.stamp != stamp[e.vertex] || !m.alive(e.vertex)) continue;
    const std::uint32_t a = e.vertex, b = best[a].to;
    // The mesh near a and the histogram's shares may have changed since its cost was
    // taken (lazy greedy): a collapse that is no longer valid, or now costs more than the
    // next in the queue, goes back at its new cost. Every removal moves every bin's share
    // a little: within `slack` (2 % of a bin's share) a cost counts as unchanged, or each
    // removal would send a whole bin's vertices round the queue again.
    const double cost = m.evaluate(a, b, s);
    const double next = queue.empty() ? detail::kInvalid : queue.top().cost;
    if (!(cost <= std::max(e.cost, next) + slack)) {
      refresh(a);
      continue;
    }
    m.apply(a, b, touched);
    ++r.collapses;
    ++stamp[a];
    // Vertices that had no valid collapse may have one now.
    for (std::uint32_t v : touched)
      if (blocked[v]) refresh(v);
  }
  r.reached_target = m.alive_tets() <= target;
  m.extract(r);
  r.min_quality_after = m.min_quality();

  // Features held: original vertices in the zone that the mesh keeps, in the zone still by
  // the simplified mesh's own gradient.
  if (!zone.empty()) {
    const auto& in_zone = m.in_zone();
    const std::vector<float> g = ring_gradient_magnitude(r.mesh, r.values, options.gradient);
    for (std::size_t v = 0; v < in_zone.size(); ++v) r.feature_samples += in_zone[v];
    for (std::size_t i = 0; i < r.kept.size(); ++i)
      if (in_zone[r.kept[i]] && zone.contains(r.values[i], g[i])) ++r.feature_samples_kept;
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace volsig::simplify
