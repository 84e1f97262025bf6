// SPDX-License-Identifier: MIT
// Grid smoothing before histogramming (METHODS.md §3): a separable filter applied along x,
// y and z in turn, clamp-to-edge at the borders, `levels` times. Either a Gaussian sampled
// at integer offsets |m| ≤ cut-off (σ and cut-off in samples) or the binomial (1 2 1)/4;
// the weights are normalised to sum 1, so constants are preserved exactly up to rounding
// and, the kernel being symmetric, linear fields too (away from the borders).
#include <algorithm>
#include <cmath>
#include <string>

#include "grid_stencils.hpp"
#include "volsig/error.hpp"
#include "volsig/huge_pages.hpp"
#include "volsig/smoothing.hpp"

namespace volsig::deriv {

namespace {

constexpr int kMaxRadius = static_cast<int>(kMaxGridCutoff);

// Weights w[0..2R] for offsets −R..R.
std::vector<double> weights(const GridSmoothing& o) {
  if (o.kernel == GridKernel::small3) return {0.25, 0.5, 0.25};
  if (!(o.sigma > 0.0) || !std::isfinite(o.sigma))
    throw Error("", "sigma", "the Gaussian's sigma must be positive (samples)");
  if (!(o.cutoff >= 0.0) || o.cutoff > kMaxRadius)
    throw Error("", "cutoff",
                "the cut-off must lie in [0, " + std::to_string(kMaxRadius) + "] samples");
  const int r = static_cast<int>(std::floor(o.cutoff));
  std::vector<double> w(static_cast<std::size_t>(2 * r + 1));
  double sum = 0;
  for (int m = -r; m <= r; ++m)
    sum += w[static_cast<std::size_t>(m + r)] = std::exp(-0.5 * m * m / (o.sigma * o.sigma));
  for (double& x : w) x /= sum;
  return w;
}

// One pass along `axis` from src into dst. Each output node reads only src, so slices are
// independent and the result is the same for any thread count.
void pass(const GridGeometry& g, const std::vector<float>& w, int axis, const float* src,
          float* dst) {
  const std::int64_t n[3] = {g.dims[0], g.dims[1], g.dims[2]};
  const std::int64_t stride[3] = {1, n[0], n[0] * n[1]};
  const int r = static_cast<int>(w.size() / 2);
  detail::for_each_slice(n[2], [&](std::int64_t k) {
    for (std::int64_t j = 0; j < n[1]; ++j) {
      const std::int64_t p[3] = {0, j, k};
      const std::int64_t base = j * stride[1] + k * stride[2];
      const std::int64_t along = p[axis];
      for (std::int64_t i = 0; i < n[0]; ++i) {
        const std::int64_t pos = axis == 0 ? i : along;
        const std::int64_t line = base + i - pos * stride[axis];  // node with coordinate 0 on axis
        float acc = 0;
        for (int m = -r; m <= r; ++m) {
          const std::int64_t q = std::clamp<std::int64_t>(pos + m, 0, n[axis] - 1);
          acc += w[static_cast<std::size_t>(m + r)] * src[line + q * stride[axis]];
        }
        dst[base + i] = acc;
      }
    }
  });
}

}  // namespace

std::vector<float> smooth_grid(const GridGeometry& grid, std::span<const float> values,
                               const GridSmoothing& options) {
  if (values.size() != grid.node_count())
    throw Error("", "values",
                "grid has " + std::to_string(grid.node_count()) + " nodes but " +
                    std::to_string(values.size()) + " values were given");
  if (options.levels < 0) throw Error("", "levels", "the smoothing level must be >= 0");
  const std::vector<double> wd = weights(options);
  const std::vector<float> w(wd.begin(), wd.end());
  std::vector<float> a, b;
  resize_on_huge_pages(a, values.size());
  std::copy(values.begin(), values.end(), a.begin());
  resize_on_huge_pages(b, a.size());
  for (int level = 0; level < options.levels; ++level)
    for (int axis = 0; axis < 3; ++axis) {
      if (grid.dims[axis] > 1) {
        pass(grid, w, axis, a.data(), b.data());
        a.swap(b);
      }
    }
  return a;
}

}  // namespace volsig::deriv
