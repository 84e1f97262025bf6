// SPDX-License-Identifier: MIT
#pragma once
// Private to src/tf/: JSON text in and out — the file layout (docs/TF_FORMAT.md: 2-space
// indent, short number arrays on one line) and syntax errors as volsig::Error.
#include <algorithm>
#include <string>

#include "document_json.hpp"
#include "volsig/error.hpp"
#include "volsig/json_limits.hpp"

namespace volsig::tf::detail {

namespace pretty_impl {

constexpr std::size_t kInlineNumbers = 8;  // longer number arrays: 4 a line (r, g, b, a)
constexpr std::size_t kNumbersPerLine = 4;

inline std::string scalar_text(const json& j) {
  // Invalid UTF-8 (possible only in documents built in C++) becomes U+FFFD, not an exception.
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

inline bool is_flat(const json& a) {
  return std::all_of(a.begin(), a.end(), [](const json& e) { return !e.is_structured(); });
}

inline void write_pretty(const json& j, int depth, std::string& out) {
  const auto newline = [&](int d) {
    out += '\n';
    out.append(static_cast<std::size_t>(2 * d), ' ');
  };
  if (j.is_object() && !j.empty()) {
    out += '{';
    bool first = true;
    for (const auto& item : j.items()) {
      if (!first) out += ',';
      first = false;
      newline(depth + 1);
      out += scalar_text(json(item.key()));
      out += ": ";
      write_pretty(item.value(), depth + 1, out);
    }
    newline(depth);
    out += '}';
  } else if (j.is_array() && !j.empty()) {
    const bool flat = is_flat(j);
    if (flat && j.size() <= kInlineNumbers) {
      out += '[';
      for (std::size_t i = 0; i < j.size(); ++i) {
        if (i > 0) out += ", ";
        out += scalar_text(j[i]);
      }
      out += ']';
      return;
    }
    out += '[';
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (i > 0) out += flat && i % kNumbersPerLine != 0 ? ", " : ",";
      if (!flat || i % kNumbersPerLine == 0) newline(depth + 1);
      write_pretty(j[i], depth + 1, out);
    }
    newline(depth);
    out += ']';
  } else {
    out += scalar_text(j);
  }
}

}  // namespace pretty_impl

// Like dump(2), but arrays of up to 8 numbers (points, centres, colours) stay on one line
// and longer ones (sampled values) go 4 to a line, so a document reads and diffs by entry.
inline std::string pretty(const json& j) {
  std::string out;
  pretty_impl::write_pretty(j, 0, out);
  out += '\n';
  return out;
}

inline std::string json_message(const std::exception& e) {
  std::string m = e.what();
  if (m.rfind("[json.exception.", 0) == 0) {
    const auto close = m.find("] ");
    if (close != std::string::npos) m.erase(0, close + 2);
  }
  return m;
}

// TF documents and their edits: a document is text a person edits (tf::load_document
// refuses files past this too).
inline constexpr std::size_t kMaxDocumentTextBytes = std::size_t{256} << 20;

inline json parse_json_text(const std::string& text, const std::string& file,
                            const std::string& field) {
  check_json_limits(text, file, field, kMaxDocumentTextBytes);
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw Error(file, field, "not valid JSON: " + json_message(e));
  }
}

}  // namespace volsig::tf::detail
