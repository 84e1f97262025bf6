// SPDX-License-Identifier: MIT
#pragma once
// A TF document made from the arcs found in a value × |∇f| histogram (docs/ARCS.md, "TFs
// from arcs"): one widget per boundary, each in its own colour, combined in an ensemble
// the user edits like any other.
#include <span>

#include "volsig/arcs.hpp"
#include "volsig/histogram.hpp"
#include "volsig/tf/model.hpp"

namespace volsig::tf {

// Space "value-gradmag" (the histogram's axes); per arc, TF "arc-N" (N from 1, in the
// arcs' order) holding one Kniss triangle widget: apex at the boundary's middle value
// (v₁ + v₂)/2 on the |∇f| = 0 axis, up to 1.15× the arc's highest |∇f|, half as wide at the
// top as the boundary's value interval, peak opacity `opacity` (low enough that nested
// boundaries show through each other), coloured by the Okabe–Ito
// palette (distinct for colour-blind eyes too); ensemble "arcs" of them all (max), the
// output. Throws volsig::Error (field "arcs") when `found` is empty, and for a histogram
// that is not value × gradmag.
Document tf_from_arcs(const hist::Histogram& value_gradmag, std::span<const arcs::Arc> found, double opacity = 0.25);

}  // namespace volsig::tf
