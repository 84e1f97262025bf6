// SPDX-License-Identifier: MIT
// PENDING: placeholder until implemented
#include "io/formats.hpp"
#include "volsig/error.hpp"
namespace volsig::io::detail {
Dataset read_raw(const fs::path&, const RawLayout&, const ReadOptions&) { throw Error("unimplemented"); }
}  // namespace volsig::io::detail
