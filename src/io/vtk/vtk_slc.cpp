// SPDX-License-Identifier: MIT
// SLC (VolVis slices), our own decoder.
//
// Why not vtkSLCReader: VTK 9.1's RLE decoder writes runs without checking them against
// the slice buffer (a corrupt run length overruns the heap), and on embryo.slc, whose
// every slice decodes to 65,535 of 65,536 bytes, it leaves the last voxel of each slice
// unset. The decoder below bounds every run, pads a slice that ends less than one row
// short with 0 (as verify_datasets.py does) and reports anything else as an Error.
#include <cctype>
#include <cstring>
#include <fstream>

#include "io/convert.hpp"
#include "io/formats.hpp"
#include "io/vtk/vtk_convert.hpp"
#include "volsig/error.hpp"

namespace volsig::io::detail {

namespace {

// A cursor over the SLC file's bytes: ASCII numbers, then raw blocks.
class SlcCursor {
 public:
  SlcCursor(std::string file, std::vector<unsigned char> bytes)
      : file_(std::move(file)), bytes_(std::move(bytes)) {}

  double number(const std::string& field) {
    skip_space();
    std::size_t end = pos_;
    while (end < bytes_.size() && end - pos_ < 64 &&
           (std::isdigit(bytes_[end]) || std::strchr("+-.eE", bytes_[end]) != nullptr))
      ++end;
    if (end == pos_) throw Error(file_, field, "expected a number at byte " + std::to_string(pos_));
    const std::string text(bytes_.begin() + static_cast<std::ptrdiff_t>(pos_),
                           bytes_.begin() + static_cast<std::ptrdiff_t>(end));
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0) throw Error(file_, field, "expected a number, got \"" + text + "\"");
    pos_ += used;
    return v;
  }
  std::int64_t integer(const std::string& field, std::int64_t lo, std::int64_t hi) {
    const double v = number(field);
    if (!(v >= static_cast<double>(lo) && v <= static_cast<double>(hi)) ||
        v != static_cast<double>(static_cast<std::int64_t>(v)))
      throw Error(file_, field,
                  "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                      "], got " + std::to_string(v));
    return static_cast<std::int64_t>(v);
  }
  // The "X" that ends a size line; the block starts right after it.
  void expect_x(const std::string& field) {
    skip_space();
    if (pos_ >= bytes_.size() || bytes_[pos_] != 'X')
      throw Error(file_, field, "expected \"X\" after the size at byte " + std::to_string(pos_));
    ++pos_;
  }
  const unsigned char* take(std::size_t n, const std::string& field) {
    if (n > bytes_.size() - pos_)
      throw Error(file_, field,
                  "truncated: needs " + std::to_string(n) + " bytes at byte " +
                      std::to_string(pos_) + ", the file has " +
                      std::to_string(bytes_.size() - pos_) + " left");
    const unsigned char* p = bytes_.data() + pos_;
    pos_ += n;
    return p;
  }

 private:
  void skip_space() {
    while (pos_ < bytes_.size() && std::isspace(bytes_[pos_])) ++pos_;
  }
  std::string file_;
  std::vector<unsigned char> bytes_;
  std::size_t pos_ = 0;
};

// RLE: control byte c, n = c & 0x7f; n = 0 ends the slice; c & 0x80: n literal bytes,
// else the next byte n times. Returns the number of bytes decoded (≤ out_size).
std::size_t decode_rle(const unsigned char* in, std::size_t in_size, unsigned char* out,
                       std::size_t out_size, const std::string& file, std::int64_t slice) {
  std::size_t i = 0, o = 0;
  while (i < in_size) {
    const unsigned char c = in[i++];
    const std::size_t n = c & 0x7fu;
    if (n == 0) break;
    const bool literal = (c & 0x80u) != 0;
    if (literal ? n > in_size - i : i >= in_size)
      throw Error(file, "slice " + std::to_string(slice), "RLE run past the end of the slice data");
    if (n > out_size - o)
      throw Error(file, "slice " + std::to_string(slice),
                  "RLE data decodes to more than the " + std::to_string(out_size) +
                      " bytes of a slice");
    if (literal) {
      std::memcpy(out + o, in + i, n);
      i += n;
    } else {
      std::memset(out + o, in[i++], n);
    }
    o += n;
  }
  return o;
}

}  // namespace

Dataset read_slc(const fs::path& path, const ReadOptions& options) {
  const std::string file = path.string();
  const auto size = require_nonempty_file(file);
  std::vector<unsigned char> bytes(static_cast<std::size_t>(size));
  {
    std::ifstream in(path, std::ios::binary);
    if (!in || !in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size)))
      throw Error(file, "", "cannot read");
  }
  SlcCursor cur(file, std::move(bytes));
  if (cur.integer("magic", 0, 1 << 30) != 11111)
    throw Error(file, "magic", "not an SLC file (expected 11111 first)");
  const std::int64_t nx = cur.integer("dims", 1, 1 << 20), ny = cur.integer("dims", 1, 1 << 20),
                     nz = cur.integer("dims", 1, 1 << 20);
  const std::int64_t bits = cur.integer("bits", 0, 64);
  if (bits != 8) throw Error(file, "bits", "only 8-bit SLC data exists, got " + std::to_string(bits));
  const auto n = checked_product(nx, ny, nz, options.max_samples, file, "dims");
  GridGeometry g;
  g.dims = {nx, ny, nz};
  for (int a = 0; a < 3; ++a) g.spacing[static_cast<std::size_t>(a)] = cur.number("spacing");
  cur.integer("units", -1000, 1000);
  cur.integer("data_origin", -1000, 1000);
  cur.integer("data_modification", -1000, 1000);
  const std::int64_t compression = cur.integer("compression", 0, 1);
  const std::int64_t iw = cur.integer("icon", 0, 1 << 16), ih = cur.integer("icon", 0, 1 << 16);
  cur.expect_x("icon");
  cur.take(static_cast<std::size_t>(3 * iw * ih), "icon");

  const std::size_t plane = static_cast<std::size_t>(nx * ny);
  std::vector<unsigned char> values(static_cast<std::size_t>(n), 0);
  for (std::int64_t z = 0; z < nz; ++z) {
    unsigned char* out = values.data() + static_cast<std::size_t>(z) * plane;
    const std::string field = "slice " + std::to_string(z);
    if (compression == 0) {
      std::memcpy(out, cur.take(plane, field), plane);
      continue;
    }
    const auto csize = static_cast<std::size_t>(cur.integer(field, 0, 1LL << 40));
    cur.expect_x(field);
    const std::size_t got = decode_rle(cur.take(csize, field), csize, out, plane, file, z);
    // embryo.slc: every slice ends one byte short; the rest of the slice stays 0.
    if (got + static_cast<std::size_t>(nx) <= plane)
      throw Error(file, field,
                  "decodes to " + std::to_string(got) + " bytes, expected " +
                      std::to_string(plane));
  }
  Dataset d;
  d.source = file;
  d.geometry = g;
  ScalarField f;
  f.name = "scalars";
  convert_to_field(values.data(), ScalarType::u8, values.size(), false, f);
  d.steps.push_back(std::move(f));
  d.validate();
  return d;
}

}  // namespace volsig::io::detail
