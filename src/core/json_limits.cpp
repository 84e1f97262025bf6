// SPDX-License-Identifier: MIT
#include "volsig/json_limits.hpp"

#include "volsig/error.hpp"

namespace volsig {

void check_json_limits(std::string_view text, const std::string& file, const std::string& field,
                       std::size_t max_bytes, int max_depth) {
  if (text.size() > max_bytes)
    throw Error(file, field,
                "the JSON text has " + std::to_string(text.size()) + " bytes, more than the limit of " +
                    std::to_string(max_bytes));
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;  // the escaped character, whatever it is
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth)
        throw Error(file, field,
                    "the JSON nests deeper than " + std::to_string(max_depth) +
                        " arrays and objects (at byte " + std::to_string(i) + "): refused");
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;  // unbalanced brackets are the parser's to report
    }
  }
}

}  // namespace volsig
