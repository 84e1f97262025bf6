// SPDX-License-Identifier: MIT
#pragma once
// Transfer functions (METHODS.md §7, docs/TRANSFER_FUNCTIONS.md, docs/TF_FORMAT.md): the
// index of the tf module. Include the one header you need; this one includes them all.
//
//   tf/model.hpp          spaces and their axes, 1D curves, 2D/3D widgets, sampled TFs,
//                         TransferFunction, Document, validate(); it includes Rgba
//                         (tf/rgba.hpp, the colour every part shares) and the next three
//   tf/ensemble.hpp       operators, combine() and weighted(), Member, Ensemble
//   tf/timeline.hpp       TransitionCurve, Key, Timeline (key-frames)
//   tf/range_map.hpp      RangeMap, equalize(), blend()
//   tf/bake.hpp           Table, make_table(), BakeRequest, bake(), BakeCache,
//                         reduction_spaces()
//   tf/document.hpp       documents as JSON, Editor (undo/redo by JSON Patch), patch::
//   tf/compose.hpp        documents from documents: new, merge, combine, key-frame
//   tf/paraview.hpp       ParaView preset export and import
//   tf/presets.hpp        built-in colour and opacity presets
//   tf/auto_boundary.hpp  the semi-automatic boundary TF (Kindlmann–Durkin)
//   tf/histogram.hpp      histograms of a dataset over TF spaces
//   tf/picture.hpp        TFs and timelines as pictures; tables as NRRD and PNG files
#include "volsig/tf/arcs_tf.hpp"
#include "volsig/tf/auto_boundary.hpp"
#include "volsig/tf/bake.hpp"
#include "volsig/tf/compose.hpp"
#include "volsig/tf/document.hpp"
#include "volsig/tf/ensemble.hpp"
#include "volsig/tf/histogram.hpp"
#include "volsig/tf/model.hpp"
#include "volsig/tf/paraview.hpp"
#include "volsig/tf/picture.hpp"
#include "volsig/tf/presets.hpp"
#include "volsig/tf/range_map.hpp"
#include "volsig/tf/rgba.hpp"
#include "volsig/tf/timeline.hpp"
