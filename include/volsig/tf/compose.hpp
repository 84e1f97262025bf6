// SPDX-License-Identifier: MIT
#pragma once
// Building documents from documents: a new TF over a space, ensembles of the outputs of
// several documents, timelines of key documents. What `volsig tf new|combine|keyframe`
// do, as library calls for the designer.
#include <string>
#include <utility>
#include <vector>

#include "volsig/tf/model.hpp"

namespace volsig::tf {

// A starting TF over `space`: 1D, a grey colour ramp (or the colour preset) with a linear
// opacity ramp (or the opacity preset, e.g. ct-bone); 2D/3D, one widget (a Kniss triangle
// over value × |∇f|, a rectangle over the other spaces) in the middle of the value range.
Document new_document(const Space& space, const std::vector<std::string>& presets = {});

// Copies `from`'s spaces, TFs and ensembles into `into`, renaming ids that are taken
// ("ramp" → "ramp-2"); a space equal in axes to one already there is shared. Returns the
// id `from.output` has in `into` (a timeline output throws volsig::Error).
std::string merge(Document& into, const Document& from, const std::string& file = {});

// An ensemble of the inputs' outputs: ops[i] combines input i (i ≥ 1) with those before
// (ops.size() == inputs.size() − 1, or one op for all); weights per input (empty: 1).
// The ensemble's space is the first input's output space unless `space` names one of
// the merged spaces (by id or kind). The result's output is the ensemble; the first
// input's range map is kept.
Document combine_documents(const std::vector<Document>& inputs, const std::vector<Operator>& ops,
                           const std::vector<double>& weights, const std::string& space = {});

// A timeline through the keys' outputs (times strictly increasing). Each key document's
// range map becomes its key's range map. curves: one per interval, or one for all.
Document keyframe_documents(const std::vector<std::pair<double, Document>>& keys,
                            const std::vector<TransitionCurve>& curves);

}  // namespace volsig::tf
