// SPDX-License-Identifier: MIT
#pragma once
// A mesh file already decoded as a source: the first share is cut from the decoded data,
// which is then let go (a later share decodes the file again), so that a rank holds its
// share only.
#include <filesystem>
#include <memory>

#include "volsig/dist.hpp"

namespace volsig::dist::detail {

MeshSource decoded_mesh_source(std::shared_ptr<const Dataset> decoded, const std::filesystem::path& path,
                               const io::ReadOptions& options);

}  // namespace volsig::dist::detail
