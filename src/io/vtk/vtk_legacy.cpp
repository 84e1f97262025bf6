// SPDX-License-Identifier: MIT
// PENDING: placeholder until implemented
#include "io/formats.hpp"
#include "volsig/error.hpp"
namespace volsig::io::detail {
Dataset read_vtk_legacy(const fs::path&, const ReadOptions&) { throw Error("unimplemented"); }
}  // namespace volsig::io::detail
