// SPDX-License-Identifier: MIT
// Headerless raw volumes (`--dims`, `--type`, `--endian`, `--spacing`, header bytes).
// Nothing in the file confirms the layout, so the one check available is made strictly:
// the file size must equal header_bytes + nx·ny·nz·sizeof(type). The data is streamed
// into the float array chunk by chunk (io/block_reader.hpp).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <string>

#include "io/block_reader.hpp"
#include "io/convert.hpp"
#include "io/formats.hpp"
#include "volsig/error.hpp"

namespace volsig::io::detail {

GridLayout raw_layout(const fs::path& path, const RawLayout& layout, const ReadOptions& options) {
  const std::string file = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(file, "", "no such file");
  if (!fs::is_regular_file(path, ec)) throw Error(file, "", "not a regular file");
  for (int a = 0; a < 3; ++a)
    if (!(std::isfinite(layout.spacing[a]) && layout.spacing[a] > 0))
      throw Error(file, "spacing",
                  "expected a positive spacing on every axis, got " +
                      format_number(layout.spacing[a]) + " on axis " + std::to_string(a));
  const std::uint64_t count = checked_product(layout.dims[0], layout.dims[1], layout.dims[2],
                                              options.max_samples, file, "dims");
  const std::uint64_t type_size = scalar_type_size(layout.type);
  std::uint64_t payload = 0, expected = 0;
  if (__builtin_mul_overflow(count, type_size, &payload) ||
      __builtin_add_overflow(payload, layout.header_bytes, &expected))
    throw Error(file, "dims", "the layout describes more bytes than a file can hold");
  const std::uint64_t actual = fs::file_size(path, ec);
  if (ec) throw Error(file, "", "cannot get the file size: " + ec.message());
  if (actual != expected)
    throw Error(file, "size",
                "file has " + std::to_string(actual) + " bytes, but the layout needs " +
                    std::to_string(expected) + " (" + std::to_string(layout.header_bytes) +
                    " header + " + std::to_string(layout.dims[0]) + "×" +
                    std::to_string(layout.dims[1]) + "×" + std::to_string(layout.dims[2]) +
                    " × " + std::to_string(type_size) + "-byte " +
                    std::string(scalar_type_name(layout.type)) + ")");
  const bool host_little = std::endian::native == std::endian::little;
  GridLayout out;
  out.geometry.dims = layout.dims;
  out.geometry.spacing = layout.spacing;
  out.data_file = path;
  out.offset = layout.header_bytes;
  out.type = layout.type;
  out.swap = type_size > 1 && (layout.endian == Endian::little) != host_little;
  return out;
}

Dataset read_raw(const fs::path& path, const RawLayout& layout, const ReadOptions& options) {
  const std::string file = path.string();
  const GridLayout at = raw_layout(path, layout, options);
  ScalarField field;
  field.name = at.field;
  read_block(path, at.offset, BlockEncoding::raw, at.type, at.geometry.node_count(), at.swap, field, file);
  Dataset data;
  data.geometry = at.geometry;
  data.steps.push_back(std::move(field));
  data.source = file;
  return data;
}

}  // namespace volsig::io::detail
