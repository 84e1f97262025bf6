// SPDX-License-Identifier: MIT
// PENDING: placeholder until implemented
#include "io/formats.hpp"
#include "volsig/error.hpp"
namespace volsig::io::detail {
void write_vti(const Dataset&, const fs::path&, const WriteOptions&) { throw Error("unimplemented"); }
void write_vtu(const Dataset&, const fs::path&, const WriteOptions&) { throw Error("unimplemented"); }
}  // namespace volsig::io::detail
