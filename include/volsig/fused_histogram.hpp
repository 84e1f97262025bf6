// SPDX-License-Identifier: MIT
#pragma once
// Value × |∇f| histogram of a grid with the gradient stencil and the accumulation fused in
// one pass over the volume: no gradient volume is stored (issue 3's performance target).
#include <cstdint>
#include <span>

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
};
hist::Histogram grid_value_gradient_histogram(const GridGeometry& grid,
                                              std::span<const float> values,
                                              const FusedHistogramOptions& options);

}  // namespace volsig::deriv
