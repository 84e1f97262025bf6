// SPDX-License-Identifier: MIT
// PENDING: placeholder until implemented
#include "io/formats.hpp"
#include "volsig/error.hpp"
namespace volsig::io::detail {
Dataset read_vti(const fs::path&, const ReadOptions&) { throw Error("unimplemented"); }
Dataset read_vtu(const fs::path&, const ReadOptions&) { throw Error("unimplemented"); }
Dataset read_vts(const fs::path&, const ReadOptions&) { throw Error("unimplemented"); }
}  // namespace volsig::io::detail
