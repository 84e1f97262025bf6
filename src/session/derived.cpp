// SPDX-License-Identifier: MIT
// The session's derived channels (docs/SESSION.md): smoothed values, ∇f, f'', CoV and the
// mesh neighbourhoods, each cached under a key naming everything it depends on, computed
// by the same library functions as the batch pipeline (METHODS.md §2–§3, §6).
#include <algorithm>
#include <cmath>
#include <span>
#include <string>

#include "session_impl.hpp"
#include "volsig/error.hpp"
#include "volsig/scene.hpp"
#include "volsig/smoothing.hpp"
#include "volsig/time_stats.hpp"

namespace volsig {

using session::Array;
using session::ArrayPtr;
using session::ChannelCache;
using session::GradientArrays;

namespace {

std::uint64_t bytes_of(const Array& a) { return a.size() * sizeof(float); }

const char* neighbourhood_key(deriv::NeighbourhoodKind k) {
  switch (k) {
    case deriv::NeighbourhoodKind::knn: return "knn";
    case deriv::NeighbourhoodKind::ring1: return "ring1";
    case deriv::NeighbourhoodKind::ring2: return "ring2";
  }
  return "?";
}

// What the smoothed values depend on: the step, the levels and, on meshes, the k of the
// smoothing neighbourhood (METHODS.md §3: smoothing always averages over the k-NN).
std::string smoothing_key(const Dataset& d, const stats::EstimatorOptions& e) {
  std::string key = "smooth" + std::to_string(e.smooth_levels);
  if (!d.structured() && e.smooth_levels > 0) key += "/k" + std::to_string(e.k);
  return key;
}
std::string values_key(const Dataset& d, std::size_t step, const stats::EstimatorOptions& e) {
  return "values/" + std::to_string(step) + "/" + smoothing_key(d, e);
}

std::string gradient_key(const Dataset& d, std::size_t step, const stats::EstimatorOptions& e) {
  std::string key = values_key(d, step, e) + "/" + std::string(deriv::gradient_name(e.gradient_for(d)));
  if (!d.structured()) key += std::string("/") + neighbourhood_key(e.neighbourhood) + "/k" + std::to_string(e.k);
  return "gradient/" + key;
}

std::string second_name(deriv::SecondDerivative s) {
  for (const auto& info : deriv::second_derivative_registry())
    if (info.id == s) return std::string(info.name);
  return "none";
}

void check_step(const Dataset& d, std::size_t step) {
  if (step >= d.steps.size())
    throw Error(d.source, "session/step", "expected a step below " + std::to_string(d.steps.size()));
}

void stage(detail::JobState* job, const char* name, double fraction) {
  if (!job) return;
  job->check();
  job->report(name, fraction);
}

}  // namespace

std::shared_ptr<const deriv::Neighbours> Session::Impl::neighbours(deriv::NeighbourhoodKind kind,
                                                                   std::size_t k) {
  const std::string key = std::string("neighbours/") + neighbourhood_key(kind) +
                          (kind == deriv::NeighbourhoodKind::knn ? "/k" + std::to_string(k) : "");
  return cache.get<deriv::Neighbours>(key, [&] {
    const TetMesh& m = data.mesh();
    auto n = std::make_shared<deriv::Neighbours>(
        kind == deriv::NeighbourhoodKind::knn
            ? deriv::knn_neighbours(m.points, k)
            : deriv::ring_neighbours(m, kind == deriv::NeighbourhoodKind::ring1 ? 1 : 2));
    const std::uint64_t bytes = n->offsets.size() * sizeof(std::size_t) +
                                n->index.size() * sizeof(std::uint32_t) + n->distance.size() * sizeof(float);
    return ChannelCache::Made{std::move(n), bytes};
  });
}

double Session::Impl::mean_edge() {
  std::call_once(mean_edge_once, [&] { mean_edge_value = compute_edge_stats(data.mesh()).mean; });
  return mean_edge_value;
}

session::ValuesPtr Session::Impl::values(std::size_t step, const stats::EstimatorOptions& e, detail::JobState* job) {
  check_step(data, step);
  const FloatBuffer& raw = data.steps[step].values;
  // Unsmoothed: the dataset's own array, not a copy (it lives as long as the session).
  if (e.smooth_levels <= 0) return session::ValuesPtr(session::ValuesPtr(), &raw);
  return cache.get<FloatBuffer>(values_key(data, step, e), [&] {
    stage(job, "smoothing", 0.05);
    // One level at a time, so that a cancelled job stops within a level (a hundred levels
    // of a 160³ grid take about ten seconds). The levels are successive passes
    // (METHODS.md §3): one call per level gives what one call of all levels gives.
    Array smoothed;
    for (int level = 0; level < e.smooth_levels; ++level) {
      if (level > 0 && job) job->check();
      const std::span<const float> in = level == 0 ? raw.span() : std::span<const float>(smoothed);
      smoothed = data.structured()
                 ? deriv::smooth_grid(data.grid(), in, {.levels = 1})
                 : deriv::smooth_mesh(data.mesh(), in, *neighbours(deriv::NeighbourhoodKind::knn, e.k),
                                      mean_edge(), {.levels = 1});
    }
    const std::uint64_t bytes = bytes_of(smoothed);
    auto out = std::make_shared<FloatBuffer>(std::move(smoothed));
    return ChannelCache::Made{std::move(out), bytes};
  });
}

namespace {

std::shared_ptr<GradientArrays> gradient_part(deriv::Derivatives& d) {
  auto g = std::make_shared<GradientArrays>();
  g->gx = std::move(d.gx);
  g->gy = std::move(d.gy);
  g->gz = std::move(d.gz);
  g->gradmag = std::move(d.gradmag);
  g->degenerate = d.degenerate;
  g->widened = d.widened;
  return g;
}

std::uint64_t bytes_of(const GradientArrays& g) {
  return bytes_of(g.gx) + bytes_of(g.gy) + bytes_of(g.gz) + bytes_of(g.gradmag);
}

}  // namespace

std::shared_ptr<const GradientArrays> Session::Impl::gradient(std::size_t step,
                                                              const stats::EstimatorOptions& e,
                                                              detail::JobState* job) {
  check_step(data, step);
  return cache.get<GradientArrays>(gradient_key(data, step, e), [&] {
    const session::ValuesPtr v = values(step, e, job);
    stage(job, "derivatives", 0.2);
    const deriv::Gradient g = e.gradient_for(data);
    deriv::Derivatives d =
        data.structured()
            ? deriv::grid_derivatives(data.grid(), *v, {.gradient = g, .second = deriv::SecondDerivative::none})
            : deriv::mesh_derivatives(data.mesh(), *v, *neighbours(e.neighbourhood, e.k),
                                      {.gradient = g, .second = deriv::SecondDerivative::none});
    auto out = gradient_part(d);
    const std::uint64_t bytes = bytes_of(*out);
    return ChannelCache::Made{std::move(out), bytes};
  });
}

bool Session::Impl::has_gradient(std::size_t step, const stats::EstimatorOptions& e) {
  return cache.find(gradient_key(data, step, e)) != nullptr;
}

ArrayPtr Session::Impl::d2(std::size_t step, const stats::EstimatorOptions& e, detail::JobState* job) {
  check_step(data, step);
  if (e.second == deriv::SecondDerivative::none)
    throw Error(data.source, "estimator/second", "f'' is asked for: choose an f'' estimator, not none");
  const std::string gkey = gradient_key(data, step, e);
  return cache.get<Array>(gkey + "/d2/" + second_name(e.second), [&] {
    const session::ValuesPtr v = values(step, e, job);
    stage(job, "derivatives", 0.2);
    const deriv::Gradient g = e.gradient_for(data);
    // f'' is computed with ∇f: keep that too (unless it is cached already).
    deriv::Derivatives d =
        data.structured()
            ? deriv::grid_derivatives(data.grid(), *v, {.gradient = g, .second = e.second})
            : deriv::mesh_derivatives(data.mesh(), *v, *neighbours(e.neighbourhood, e.k),
                                      {.gradient = g, .second = e.second});
    auto out = std::make_shared<Array>(std::move(d.d2));
    if (!cache.find(gkey)) {
      auto grad = gradient_part(d);
      const std::uint64_t bytes = bytes_of(*grad);
      cache.put(gkey, {std::move(grad), bytes});
    }
    const std::uint64_t bytes = bytes_of(*out);
    return ChannelCache::Made{std::move(out), bytes};
  });
}

ArrayPtr Session::Impl::cov(const stats::EstimatorOptions& e, detail::JobState* job) {
  if (data.steps.size() < 2)
    throw Error(data.source, "session/cov", "the coefficient of variation needs a time series (more than one step)");
  stats::EstimatorOptions smoothing;
  smoothing.smooth_levels = e.smooth_levels;
  smoothing.k = e.k;
  return cache.get<Array>("cov/" + smoothing_key(data, smoothing), [&] {
    std::vector<ScalarField> steps(data.steps.size());
    for (std::size_t s = 0; s < steps.size(); ++s) {
      stage(job, "smoothing", 0.05 + 0.5 * static_cast<double>(s) / steps.size());
      steps[s].values = *values(s, smoothing, job);
    }
    // Undefined (mean 0) or non-finite CoV is 0 in a channel: channels are interpolated,
    // and a NaN would spread to every sample touching that node (METHODS.md §6).
    auto out = std::make_shared<Array>(hist::time_statistics(steps).cov);
    for (float& c : *out)
      if (!std::isfinite(c)) c = 0.0f;
    const std::uint64_t bytes = bytes_of(*out);
    return ChannelCache::Made{std::move(out), bytes};
  });
}

render::SampleChannels Session::Impl::channels(std::size_t step, const stats::EstimatorOptions& e,
                                               const render::ChannelNeeds& needs, detail::JobState* job) {
  // The channels borrow the cached arrays (each keeps its owner alive): a renderer costs
  // no copy of them. Copying was most of the set-up at 256³, page faults of the copies.
  render::SampleChannels ch;
  const session::ValuesPtr v = values(step, e, job);
  ch.value = FloatBuffer::borrow(v->span(), v);
  if (needs.gradient) {
    const auto g = gradient(step, e, job);
    ch.gx = FloatBuffer::borrow(g->gx, g);
    ch.gy = FloatBuffer::borrow(g->gy, g);
    ch.gz = FloatBuffer::borrow(g->gz, g);
    ch.gradmag = FloatBuffer::borrow(g->gradmag, g);
  }
  if (needs.d2) {
    const session::ArrayPtr d = d2(step, e, job);
    ch.d2 = FloatBuffer::borrow(*d, d);
  }
  if (needs.cov) {
    const session::ArrayPtr c = cov(e, job);
    ch.cov = FloatBuffer::borrow(*c, c);
  }
  return ch;
}

std::shared_ptr<const render::Renderer> Session::Impl::renderer(std::size_t step,
                                                                const stats::EstimatorOptions& e,
                                                                const render::ChannelNeeds& needs,
                                                                detail::JobState* job) {
  std::string key = "renderer/" + (needs.gradient || needs.d2 ? gradient_key(data, step, e) : values_key(data, step, e));
  if (needs.gradient) key += "/grad";
  if (needs.d2) key += "/d2/" + second_name(e.second);
  if (needs.cov) key += "/cov";
  return cache.get<render::Renderer>(key, [&] {
    render::SampleChannels ch = channels(step, e, needs, job);
    stage(job, "channels", 0.6);
    // Every channel is counted, borrowed or not: a borrowed array outlives its own cache
    // entry while the renderer holds it, so the count stays an upper bound when that entry
    // is evicted first. The grid caster also keeps (∇f, f) interleaved per node.
    std::uint64_t bytes = 0;
    for (const FloatBuffer* a : {&ch.value, &ch.gradmag, &ch.d2, &ch.cov, &ch.gx, &ch.gy, &ch.gz})
      bytes += a->size() * sizeof(float);
    if (data.structured() && !ch.gx.empty()) bytes += 4 * ch.value.size() * sizeof(float);
    std::shared_ptr<const render::Renderer> r = render::make_renderer(data, std::move(ch));
    return ChannelCache::Made{std::move(r), bytes};
  });
}

}  // namespace volsig
