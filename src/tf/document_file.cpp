// SPDX-License-Identifier: MIT
// TF document files: reads check the size before loading anything (a document is text a
// person edits; a huge file is a mistake, not a document), writes go through AtomicFile so
// a failed or interrupted save leaves the previous file as it was.
#include <cstdint>
#include <fstream>
#include <iterator>
#include <sstream>
#include <system_error>

#include "volsig/atomic_file.hpp"
#include "volsig/error.hpp"
#include "volsig/tf/document.hpp"

namespace volsig::tf {

namespace {

namespace fs = std::filesystem;

constexpr std::uintmax_t kMaxDocumentBytes = std::uintmax_t{256} << 20;  // 256 MiB

std::string read_all(const fs::path& path) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (!fs::exists(status)) throw Error(path.string(), "", "no such file");
  if (!fs::is_regular_file(status)) throw Error(path.string(), "", "not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw Error(path.string(), "", "cannot read the file size: " + ec.message());
  if (size > kMaxDocumentBytes)
    throw Error(path.string(), "",
                "the file has " + std::to_string(size) +
                    " bytes; a TF document may have at most 256 MiB (" +
                    std::to_string(kMaxDocumentBytes) + " bytes)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string(), "", "cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw Error(path.string(), "", "cannot read the file");
  return std::move(text).str();
}

}  // namespace

Editor load_document_file(const std::filesystem::path& path) {
  return Editor::load(read_all(path), path.string());
}

void save_document_file(const Editor& editor, const std::filesystem::path& path) {
  write_file_atomically(path, editor.save());
}

// Validated first: a file that cannot be loaded back is worse than no file.
void save_document_file(const Document& doc, const std::filesystem::path& path) {
  try {
    validate(doc);
  } catch (const Error& e) {
    throw e.with_file(path.string());
  }
  write_file_atomically(path, serialise_document(doc));
}

}  // namespace volsig::tf
