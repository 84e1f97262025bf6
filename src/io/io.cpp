// SPDX-License-Identifier: MIT
// PENDING: placeholder until implemented
#include "volsig/io.hpp"
#include "volsig/error.hpp"
namespace volsig::io {
Dataset read(const std::filesystem::path&, const ReadOptions&) { throw Error("unimplemented"); }
void write(const Dataset&, const std::filesystem::path&, const WriteOptions&) { throw Error("unimplemented"); }
std::vector<std::string> readable_extensions() { throw Error("unimplemented"); }
std::vector<std::string> writable_extensions() { throw Error("unimplemented"); }
}  // namespace volsig::io
