// SPDX-License-Identifier: MIT
// PENDING: placeholder until implemented
#include "volsig/io.hpp"
#include "volsig/error.hpp"
namespace volsig::io {
Dataset read_series(const std::vector<std::filesystem::path>&, const ReadOptions&) { throw Error("unimplemented"); }
std::vector<std::filesystem::path> expand_pattern(const std::string&) { throw Error("unimplemented"); }
}  // namespace volsig::io
