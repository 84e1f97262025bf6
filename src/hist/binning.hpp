// SPDX-License-Identifier: MIT
#pragma once
// The one bin rule (METHODS.md §5), shared by Axis::bin and the histogram hot loop so the
// two can never disagree. Bin b covers [edge(b), edge(b+1)); the last bin is closed, so a
// value equal to max lands in it. Edges are those of numpy.linspace(min, max, bins + 1)
// (edge(i) = i·step + min, the last edge exactly max), and the index is corrected against
// them the way numpy.histogram does: the bins agree with numpy's bin for bin.
#include "volsig/histogram.hpp"

namespace volsig::hist::detail {

struct Binning {
  double min, max, step, norm;
  int bins;

  explicit Binning(const Axis& a)
      : min(a.min), max(a.max), step((a.max - a.min) / a.bins), norm(a.bins / (a.max - a.min)),
        bins(a.bins) {}

  double edge(int i) const { return i == bins ? max : static_cast<double>(i) * step + min; }

  // Bin of v, or -1 when v is outside [min, max] or NaN.
  int operator()(double v) const {
    if (!(v >= min && v <= max)) return -1;
    // First guess from the scaled offset, which may be one off within an ulp of an edge...
    int b = static_cast<int>((v - min) * norm);
    if (b >= bins) b = bins - 1;
    // ...then settled against the edges themselves (numpy's two corrections, in its order).
    if (v < edge(b)) --b;
    if (b != bins - 1 && v >= edge(b + 1)) ++b;
    return b;
  }
};

}  // namespace volsig::hist::detail
