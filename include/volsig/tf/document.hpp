// SPDX-License-Identifier: MIT
#pragma once
// TF documents as JSON (docs/TF_FORMAT.md, schema "volsig-tf", version 1) and editing
// with undo/redo. Every edit is an RFC 6902 JSON Patch on the document's JSON, checked by
// validate() before it is accepted, and stored with its inverse: the history can be saved
// with the document, undone, redone and replayed by any client (the browser designer sends
// the same patches). nlohmann::json stays inside src/tf/.
#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "volsig/tf/model.hpp"

namespace volsig::tf {

inline constexpr int kSchemaVersion = 1;

// Parses and validates a document (a "history" member, if any, is ignored here). Errors
// are volsig::Error(file, JSON path, what was expected), e.g.
// "tf.json: ensembles[0].members[2].weight: must be ≥ 0".
Document parse_document(const std::string& json_text, const std::string& file = {});
// Pretty-printed JSON (2-space indent), stable member order; parse ∘ serialise = identity.
std::string serialise_document(const Document& doc);

// One accepted edit: the patch that made it and the patch that undoes it.
struct Edit {
  std::string label;    // for people ("move widget", "set weight")
  std::string forward;  // JSON Patch text
  std::string inverse;  // JSON Patch text
};

class Editor {
 public:
  explicit Editor(Document doc);  // validates
  const Document& document() const { return doc_; }

  // Applies a JSON Patch (text) to the document. The result must validate; otherwise
  // volsig::Error (field: the JSON path of the problem) and nothing changes. Discards the
  // redo tail, as every editor does.
  void apply(const std::string& json_patch, const std::string& label = {}, bool merge = false);
  // merge: when the last edit has the same label and nothing was undone since, this edit
  // joins it, so one undo step takes back a whole drag (the designer's pointer moves).
  bool can_undo() const { return position_ > 0; }
  bool can_redo() const { return position_ < edits_.size(); }
  bool undo();  // false when there is nothing to undo
  bool redo();
  const std::vector<Edit>& edits() const { return edits_; }
  std::size_t position() const { return position_; }  // edits_[0, position) are applied

  // The document with "history": {"edits": [...], "position": n}; load() restores both
  // and checks that replaying the history's inverses from the saved document is valid.
  std::string save() const;
  static Editor load(const std::string& json_text, const std::string& file = {});

 private:
  Editor() = default;
  Document doc_;
  std::vector<Edit> edits_;
  std::size_t position_ = 0;
};

// Files: atomic writes (AtomicFile); reads check the size (≤ 256 MiB) before loading.
Editor load_document_file(const std::filesystem::path& path);
void save_document_file(const Editor& editor, const std::filesystem::path& path);
void save_document_file(const Document& doc, const std::filesystem::path& path);

// JSON Patches for common edits, for the CLI and tests (each is a one-operation patch
// whose paths come from the document's current layout).
namespace patch {
std::string set_weight(const Document& doc, std::string_view ensemble, std::size_t member,
                       double weight);
std::string set_operator(const Document& doc, std::string_view ensemble, std::size_t member,
                         Operator op);
std::string add_widget(const Document& doc, std::string_view tf, const Widget& w);
std::string remove_widget(const Document& doc, std::string_view tf, std::size_t index);
std::string move_widget(const Document& doc, std::string_view tf, std::size_t index,
                        const std::array<double, 3>& centre);
std::string add_opacity_point(const Document& doc, std::string_view tf, OpacityPoint p);
std::string move_opacity_point(const Document& doc, std::string_view tf, std::size_t index,
                               OpacityPoint p);  // must keep the list sorted to validate
std::string add_colour_point(const Document& doc, std::string_view tf, ColourPoint p);
std::string set_output(const Document& doc, std::string_view node);
}  // namespace patch

}  // namespace volsig::tf
