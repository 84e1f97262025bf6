// SPDX-License-Identifier: MIT
#pragma once
// Private to the library (src/stats uses it as an optimisation of compute_histogram, whose
// results it equals): value × |∇f| histogram of a grid with the gradient stencil and the
// accumulation fused in one pass over the volume (plus a max-|∇f| pass for an automatic
// |∇f| range and a cheap per-row pre-pass): no gradient volume is stored
// (docs/PERFORMANCE.md).
#include <cmath>
#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "hist/tail_sketch.hpp"
#include "volsig/derivatives.hpp"
#include "volsig/histogram.hpp"

namespace volsig::deriv {

struct FusedHistogramOptions {
  Gradient gradient = Gradient::prewitt;  // any grid estimator
  int bins_value = 256, bins_gradmag = 256;
  hist::RangeSpec value_range;    // automatic: the data's finite [min, max]
  hist::RangeSpec gradmag_range;  // automatic: [0, max |∇f|] found by a first pass;
                                  // percentile ranges are not supported here (they need
                                  // the whole |∇f| array: use grid_derivatives)
  std::span<const std::uint8_t> excluded = {};  // optional per-sample mask
  // Only the nodes of the box [region_lo, region_hi) are ranged and counted (a block's own
  // nodes within its ghost layers, which the stencils still read); empty: every node.
  std::optional<std::array<Index3, 2>> region;
};
// Bin for bin the counts of grid_derivatives + hist::histogram over the same axes. Nodes
// whose 3×3×3 neighbourhood is one constant (background) skip the stencil. Throws
// volsig::Error for a percentile |∇f| range, a mesh estimator or a size mismatch.
hist::Histogram grid_value_gradient_histogram(const GridGeometry& grid,
                                              std::span<const float> values,
                                              const FusedHistogramOptions& options);

// What the automatic axes above are made of, over the region's nodes: the finite
// values' and |∇f|'s [lo, hi] (lo > hi: none) and, when asked, |∇f|'s sketch for the
// robust rule. The distributed histograms (src/dist) agree these over the ranks, then
// count each block's own nodes with the agreed ranges given.
struct FusedExtents {
  double value_lo = INFINITY, value_hi = -INFINITY;
  double gradmag_lo = INFINITY, gradmag_hi = -INFINITY;
  std::optional<hist::detail::TailSketch> sketch;  // when asked for
};
FusedExtents grid_value_gradient_extents(const GridGeometry& grid, std::span<const float> values,
                                         Gradient gradient, const std::optional<std::array<Index3, 2>>& region,
                                         bool want_sketch);

}  // namespace volsig::deriv
