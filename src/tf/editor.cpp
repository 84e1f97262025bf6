// SPDX-License-Identifier: MIT
// Editing TF documents through RFC 6902 JSON Patches (docs/TF_FORMAT.md, "Edits and
// history"). A patch is applied to the document's canonical JSON (document_to_json); the
// result must parse and validate, else nothing changes. The inverse is the diff from the
// canonical JSON of the result back to the JSON before, so undo works on the same
// canonical layout the forward patch was written against, whatever the patch did to the
// member order or to optional members.
#include <utility>

#include "document_json.hpp"
#include "json_read.hpp"
#include "json_text.hpp"
#include "volsig/error.hpp"
#include "volsig/tf/document.hpp"

namespace volsig::tf {

namespace {

using detail::json;

// Applies the operations one at a time, so a failure names its operation ("patch[2]").
json apply_patch(const json& doc, const json& patch, const std::string& field) {
  if (!patch.is_array()) throw Error({}, field, "expected an array of operations");
  json out = doc;
  for (std::size_t i = 0; i < patch.size(); ++i) {
    try {
      out = out.patch(json::array({patch[i]}));
    } catch (const json::other_error& e) {
      // 501: a "test" operation whose value differs (nlohmann prints the whole operation).
      const json* path =
          patch[i].is_object() && patch[i].contains("path") ? &patch[i]["path"] : nullptr;
      const std::string where =
          path != nullptr && path->is_string() ? " at " + path->get<std::string>() : "";
      throw Error(
          {}, detail::index_path(field, i),
          e.id == 501 ? "test failed: the value" + where + " differs" : detail::json_message(e));
    } catch (const json::exception& e) {
      throw Error({}, detail::index_path(field, i), detail::json_message(e));
    }
  }
  return out;
}

// The document a patch gives from `before` (canonical JSON), validated.
Document patched(const json& before, const json& patch, const std::string& field) {
  return detail::document_from_json_valid(apply_patch(before, patch, field));
}

// Compact patch text; invalid UTF-8 (only from documents built in C++) becomes U+FFFD.
std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

json patch_value(const std::string& text, const std::string& field) {
  return detail::parse_json_text(text, {}, field);
}

}  // namespace

Editor::Editor(Document doc) : doc_(std::move(doc)) { validate(doc_); }

void Editor::apply(const std::string& json_patch, const std::string& label, bool merge) {
  const json patch = patch_value(json_patch, "patch");
  const json before = detail::document_to_json(doc_);
  Document next = patched(before, patch, "patch");
  if (merge && position_ > 0 && position_ == edits_.size() && edits_.back().label == label) {
    // One undo step for a whole drag: the joined edit runs from the document before the
    // last edit straight to the new one (a diff each way, so its size stays that of one).
    const json start = detail::document_to_json(
        patched(before, patch_value(edits_.back().inverse, "inverse"), "inverse"));
    const json end = detail::document_to_json(next);
    edits_.back().forward = dump(json::diff(start, end));
    edits_.back().inverse = dump(json::diff(end, start));
    doc_ = std::move(next);
    return;
  }
  const json inverse = json::diff(detail::document_to_json(next), before);
  edits_.resize(position_);  // the redo tail is dropped
  edits_.push_back({.label = label, .forward = dump(patch), .inverse = dump(inverse)});
  ++position_;
  doc_ = std::move(next);
}

bool Editor::undo() {
  if (!can_undo()) return false;
  const Edit& e = edits_[position_ - 1];
  doc_ = patched(detail::document_to_json(doc_), patch_value(e.inverse, "inverse"), "inverse");
  --position_;
  return true;
}

bool Editor::redo() {
  if (!can_redo()) return false;
  const Edit& e = edits_[position_];
  doc_ = patched(detail::document_to_json(doc_), patch_value(e.forward, "forward"), "forward");
  ++position_;
  return true;
}

std::string Editor::save() const {
  // The history's patches are written as they are stored (compact JSON text, made by
  // dump() above): parsing each one back on every save would make the designer's
  // autosave, which runs after every edit, quadratic in the length of a session.
  std::string out = detail::pretty(detail::document_to_json(doc_));
  const std::size_t close = out.rfind('}');
  out.erase(close);
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  out += ",\n  \"history\": {\"edits\": [";
  for (std::size_t i = 0; i < edits_.size(); ++i) {
    const Edit& e = edits_[i];
    out += i == 0 ? "\n    " : ",\n    ";
    out += "{\"label\": " + dump(json(e.label)) + ", \"forward\": " + e.forward + ", \"inverse\": " + e.inverse + "}";
  }
  out += edits_.empty() ? "], " : "\n  ], ";
  out += "\"position\": " + std::to_string(position_) + "}\n}\n";
  return out;
}

namespace {

std::vector<Edit> edits_from_json(const detail::Obj& history) {
  std::vector<Edit> out;
  const json& list = history.array("edits");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const detail::Obj e(list[i], detail::index_path(history.at("edits"), i));
    e.only({"label", "forward", "inverse"});
    out.push_back({.label = e.string_or("label", ""),
                   .forward = dump(e.array("forward")),
                   .inverse = dump(e.array("inverse"))});
  }
  return out;
}

// A document problem met while replaying edit i, reported at the edit's patch.
Document replay(const json& before, const std::string& patch, const std::string& field) {
  try {
    json edit;
    check_json_limits(patch, {}, field, detail::kMaxDocumentTextBytes);
    try {
      edit = json::parse(patch);
    } catch (const json::exception& e) {
      throw Error({}, field, std::string("is not valid JSON: ") + e.what());
    }
    return patched(before, edit, field);
  } catch (const Error& e) {
    if (e.field().rfind(field, 0) == 0) throw;  // the patch itself failed
    throw Error({}, field, "gives an invalid document: " + e.field() + ": " + e.detail());
  }
}

// Checks the history against the saved document: undoing edits position−1 … 0 in turn
// must give valid documents, and redoing each must give back the document it undid;
// redoing the tail (position … n−1) must give valid documents too.
void check_history(const Document& saved, const std::vector<Edit>& edits, std::size_t position) {
  Document cur = saved;
  for (std::size_t i = position; i-- > 0;) {
    const std::string at = detail::index_path("history.edits", i);
    Document prev = replay(detail::document_to_json(cur), edits[i].inverse, at + ".inverse");
    if (replay(detail::document_to_json(prev), edits[i].forward, at + ".forward") != cur)
      throw Error({}, at + ".forward", "does not redo what the inverse undoes");
    cur = std::move(prev);
  }
  cur = saved;
  for (std::size_t i = position; i < edits.size(); ++i)
    cur = replay(detail::document_to_json(cur), edits[i].forward,
                 detail::index_path("history.edits", i) + ".forward");
}

}  // namespace

Editor Editor::load(const std::string& json_text, const std::string& file) {
  const json j = detail::parse_json_text(json_text, file, "");
  try {
    Editor ed;
    ed.doc_ = detail::document_from_json_valid(j);
    const auto h = j.find("history");
    if (h == j.end()) return ed;
    const detail::Obj history(*h, "history");
    history.only({"edits", "position"});
    ed.edits_ = edits_from_json(history);
    const json& pos = history.need("position");
    if (!pos.is_number_integer() || pos.get<std::int64_t>() < 0)
      throw Error({}, "history.position", "expected a non-negative integer");
    if (pos.get<std::uint64_t>() > ed.edits_.size())
      throw Error({}, "history.position",
                  "must be ≤ the number of edits (" + std::to_string(ed.edits_.size()) + ")");
    ed.position_ = static_cast<std::size_t>(pos.get<std::uint64_t>());
    check_history(ed.doc_, ed.edits_, ed.position_);
    return ed;
  } catch (const Error& e) {
    throw e.with_file(file);
  }
}

}  // namespace volsig::tf
