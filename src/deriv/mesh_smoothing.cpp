// SPDX-License-Identifier: MIT
// Mesh smoothing (METHODS.md §3): per sample, a Gaussian-weighted average over itself and
// its neighbours, σ and cut-off in multiples of the mean edge length; level N = N passes.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <string>
#include <utility>

#include "volsig/error.hpp"
#include "volsig/smoothing.hpp"

namespace volsig::deriv {
namespace {

void check(const TetMesh& mesh, std::span<const float> values, const Neighbours& neighbours,
           double mean_edge, const MeshSmoothing& o) {
  const std::size_t n = mesh.points.size();
  if (values.size() != n || neighbours.size() != n)
    throw Error("mesh smoothing: " + std::to_string(values.size()) + " values and " +
                std::to_string(neighbours.size()) + " neighbourhoods for " + std::to_string(n) +
                " points");
  if (!(mean_edge > 0.0) || !std::isfinite(mean_edge))
    throw Error("mesh smoothing: the mean edge length must be positive");
  if (!(o.sigma_edges > 0.0)) throw Error("mesh smoothing: sigma_edges must be positive");
  if (!(o.cutoff_edges >= 0.0)) throw Error("mesh smoothing: cutoff_edges must be >= 0");
  if (o.levels < 0) throw Error("mesh smoothing: levels must be >= 0");
}

// One pass src → dst. The sample itself has weight e⁰ = 1, so the sum of weights is ≥ 1
// and the normalisation never divides by zero; sums run in neighbour order, so the
// result does not depend on the thread count.
void pass(const Neighbours& nb, const std::vector<float>& src, std::vector<float>& dst,
          double sigma, double cutoff) {
  const double inv_two_sigma2 = 1.0 / (2.0 * sigma * sigma);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, src.size(), 1024), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      double sum = src[i], weights = 1.0;
      const auto idx = nb.of(i);
      const auto dist = nb.distances_of(i);
      for (std::size_t a = 0; a < idx.size(); ++a) {
        const double d = dist[a];
        if (d > cutoff) continue;
        const double w = std::exp(-d * d * inv_two_sigma2);
        sum += w * src[idx[a]];
        weights += w;
      }
      dst[i] = static_cast<float>(sum / weights);
    }
  });
}

}  // namespace

std::vector<float> smooth_mesh(const TetMesh& mesh, std::span<const float> values,
                               const Neighbours& neighbours, double mean_edge,
                               const MeshSmoothing& options) {
  check(mesh, values, neighbours, mean_edge, options);
  std::vector<float> a(values.begin(), values.end());
  if (options.levels == 0) return a;
  std::vector<float> b(a.size());
  const double sigma = options.sigma_edges * mean_edge;
  const double cutoff = options.cutoff_edges * mean_edge;
  for (int level = 0; level < options.levels; ++level) {
    pass(neighbours, a, b, sigma, cutoff);
    std::swap(a, b);  // ping-pong: the result of this pass feeds the next
  }
  return a;
}

}  // namespace volsig::deriv
