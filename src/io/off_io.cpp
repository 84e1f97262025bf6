// SPDX-License-Identifier: MIT
// PENDING: placeholder until implemented
#include "io/formats.hpp"
#include "volsig/error.hpp"
namespace volsig::io::detail {
Dataset read_off(const fs::path&, const ReadOptions&) { throw Error("unimplemented"); }
void write_off(const Dataset&, const fs::path&, const WriteOptions&) { throw Error("unimplemented"); }
}  // namespace volsig::io::detail
