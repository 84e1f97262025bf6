// SPDX-License-Identifier: MIT
#pragma once
// Limits on the JSON volsig accepts from outside (TF documents, ParaView presets, the
// designer's request bodies and WebSocket messages). The nesting is checked on the text,
// before a parser builds anything: no volsig format nests deeper than a few levels, and a
// text of a million '[' must be one clear error, not a deep recursion somewhere later.
#include <cstddef>
#include <string>
#include <string_view>

namespace volsig {

inline constexpr int kMaxJsonDepth = 64;

// Throws Error(file, field, ...) when `text` opens more than max_depth arrays and objects
// inside one another (brackets inside strings do not count), or is longer than max_bytes.
void check_json_limits(std::string_view text, const std::string& file, const std::string& field,
                       std::size_t max_bytes, int max_depth = kMaxJsonDepth);

}  // namespace volsig
