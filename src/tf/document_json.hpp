// SPDX-License-Identifier: MIT
#pragma once
// Private to src/tf/: the Document ↔ JSON mapping (docs/TF_FORMAT.md) as nlohmann values,
// shared by document_json.cpp (text), editor.cpp (patches work on JSON values) and
// patches.cpp (a widget's JSON for "add"). ordered_json keeps the documented member order.
#include <nlohmann/json.hpp>
#include <string>

#include "volsig/tf/model.hpp"

namespace volsig::tf::detail {

using json = nlohmann::ordered_json;

// Every member written explicitly, in the documented order; no "history".
json document_to_json(const Document& doc);
// Parses the layout strictly (unknown members, wrong types, missing members, schema and
// version) without validate(); a "history" member is skipped. Errors: volsig::Error with
// the JSON path as field and no file.
Document document_from_json(const json& j);
// document_from_json + validate.
Document document_from_json_valid(const json& j);

// One space, TF or ensemble as it appears in the document's JSON (bake's cache keys on
// these: the same definition gives the same text).
json space_to_json(const Space& s);
json tf_to_json(const Document& doc, const TransferFunction& tf);
json ensemble_to_json(const Ensemble& e);

// A widget over a `dims`-dimensional space (centre and half have `dims` entries).
json widget_to_json(const Widget& w, int dims);
// Float channels as the shortest decimal that reads back to the same float, so 0.1f is
// written "0.1", not "0.10000000149011612".
json float_to_json(float f);

}  // namespace volsig::tf::detail
