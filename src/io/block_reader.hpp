// SPDX-License-Identifier: MIT
#pragma once
// Internal: one block of native values in a file, raw or gzip-compressed, streamed into a
// float field chunk by chunk (METHODS.md §1: computation in float), so that memory stays
// at the float array plus one chunk whatever the native type. Shared by headerless raw
// volumes and the NRRD data volsig reads itself.
#include <cstdint>
#include <filesystem>
#include <string>

#include "volsig/scalars.hpp"

namespace volsig::io::detail {

enum class BlockEncoding { raw, gzip };

// Reads `count` values of `type` starting at byte `offset` of `path` (for gzip, the
// offset of the compressed stream) into field.values (resized; ranges recorded).
// `swap`: the values are in the other byte order. Throws Error(file, "data", ...) when
// the file ends first or the compressed data is corrupt.
void read_block(const std::filesystem::path& path, std::uint64_t offset, BlockEncoding encoding,
                ScalarType type, std::uint64_t count, bool swap, ScalarField& field,
                const std::string& file);

}  // namespace volsig::io::detail
