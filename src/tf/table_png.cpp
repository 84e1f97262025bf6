// SPDX-License-Identifier: MIT
// Baked TF tables as 8-bit RGBA PNG (tf/picture.hpp), for tools that read images only:
// channel bytes round(255·c), c clamped to [0, 1], colour not premultiplied. 1D tables
// are a strip `height` rows tall (every row the same); 2D tables one pixel per entry,
// x to the right and y upwards, so PNG row 0 holds the last y entry (as the histogram
// pictures are drawn). PNG holds no 3D table: use NRRD.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "volsig/error.hpp"
#include "volsig/picture.hpp"
#include "volsig/tf/picture.hpp"

namespace volsig::tf {

namespace {

std::uint8_t to_byte(float c) {
  return static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(static_cast<double>(c), 0.0, 1.0)));
}

void put(std::vector<std::uint8_t>& out, const Rgba& c) {
  out.push_back(to_byte(c.r));
  out.push_back(to_byte(c.g));
  out.push_back(to_byte(c.b));
  out.push_back(to_byte(c.a));
}

}  // namespace

void write_table_png(const Table& table, const std::filesystem::path& path, int height) {
  const std::string file = path.string();
  const std::size_t dims = table.axes.size();
  if (dims == 3)
    throw Error(file, "", "PNG holds 1D and 2D tables only; write a 3D table as NRRD");
  if (dims < 1 || dims > 3) throw Error(file, "axes", "a TF table has 1 to 3 axes");
  const int nx = table.size(0), ny = table.size(1);
  if (nx < 1 || ny < 1 ||
      table.rgba.size() != static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny))
    throw Error(file, "sizes", "the table's entries do not match its axes");
  if (dims == 1 && height < 1)
    throw Error(file, "height", "a 1D strip needs a height of at least 1 row");
  const int rows = dims == 1 ? height : ny;
  std::vector<std::uint8_t> rgba;
  rgba.reserve(4 * static_cast<std::size_t>(nx) * static_cast<std::size_t>(rows));
  for (int row = 0; row < rows; ++row) {
    const int j = dims == 1 ? 0 : ny - 1 - row;  // y upwards
    for (int i = 0; i < nx; ++i)
      put(rgba, table.rgba[static_cast<std::size_t>(i) + static_cast<std::size_t>(nx) * static_cast<std::size_t>(j)]);
  }
  picture::write_png_rgba(nx, rows, rgba, path);
}

}  // namespace volsig::tf
