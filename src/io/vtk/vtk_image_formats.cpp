// SPDX-License-Identifier: MIT
// MetaImage (.mhd + detached data, .mha with LOCAL, possibly zlib-compressed, data)
// through vtkMetaImageReader. MetaIO reports a short or corrupt data block only on
// std::cerr and leaves the image half filled, so the data's size is checked here first:
// raw data against the file size, compressed data by inflating it once (no storage).
#include <vtkImageData.h>
#include <vtkMetaImageReader.h>
#include <vtkSmartPointer.h>

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string_view>

#include "io/convert.hpp"
#include "io/formats.hpp"
#include "io/vtk/vtk_capture.hpp"
#include "io/vtk/vtk_convert.hpp"
#include "volsig/error.hpp"

namespace volsig::io::detail {

namespace {

struct MetaHeader {
  int ndims = 0;
  std::vector<std::int64_t> dims;
  std::vector<double> transform;  // TransformMatrix (or Rotation / Orientation)
  std::string element_type, data_file;
  std::int64_t channels = 1, header_size = 0;
  bool compressed = false;
  std::uint64_t data_offset = 0;  // where LOCAL data starts
};

std::uint64_t element_size(const std::string& t) {
  if (t == "MET_UCHAR" || t == "MET_CHAR") return 1;
  if (t == "MET_SHORT" || t == "MET_USHORT") return 2;
  if (t == "MET_INT" || t == "MET_UINT" || t == "MET_LONG" || t == "MET_ULONG" || t == "MET_FLOAT")
    return 4;
  if (t == "MET_LONG_LONG" || t == "MET_ULONG_LONG" || t == "MET_DOUBLE") return 8;
  return 0;  // unknown here: MetaIO decides
}

// Bytes a zlib stream inflates to (streamed through a small buffer); throws when corrupt.
std::uint64_t inflated_size(std::ifstream& in, const std::string& file) {
  z_stream z{};
  if (inflateInit(&z) != Z_OK) throw Error(file, "CompressedData", "zlib init failed");
  std::vector<unsigned char> src(1 << 16), dst(1 << 16);
  std::uint64_t total = 0;
  int rc = Z_OK;
  while (rc != Z_STREAM_END) {
    if (z.avail_in == 0) {
      in.read(reinterpret_cast<char*>(src.data()), static_cast<std::streamsize>(src.size()));
      z.avail_in = static_cast<uInt>(in.gcount());
      z.next_in = src.data();
      if (z.avail_in == 0) break;
    }
    z.avail_out = static_cast<uInt>(dst.size());
    z.next_out = dst.data();
    rc = inflate(&z, Z_NO_FLUSH);
    total += dst.size() - z.avail_out;
    if (rc != Z_OK && rc != Z_STREAM_END) break;
  }
  inflateEnd(&z);
  if (rc != Z_STREAM_END)
    throw Error(file, "CompressedData", "the zlib data is truncated or corrupt");
  return total;
}

// One slice's file of a pattern or a list: it must be there and, uncompressed, hold a slice.
void check_slice_file(const fs::path& header, const fs::path& data, bool compressed, std::uint64_t slice_bytes) {
  std::error_code ec;
  const auto size = fs::file_size(data, ec);
  if (ec) throw Error(header.string(), "ElementDataFile", "cannot open " + data.string());
  if (!compressed && size < slice_bytes)
    throw Error(header.string(), "ElementDataFile",
                data.string() + " holds " + std::to_string(size) + " bytes, expected a slice of " +
                    std::to_string(slice_bytes));
}

// A file pattern, "ElementDataFile = slice%03d.raw MIN MAX STEP": one file per slice of the
// last axis, named by MetaIO with sprintf(pattern, i) for i = MIN, MIN + STEP, ... MAX. MetaIO
// trusts all of it: a zero step divides by zero or loops for ever (fuzzing: "LO%CQ... = 0"
// ended the process), a pattern with another conversion than one integer is a format
// string, and with MIN and MAX alone it divides (MAX − MIN) by the slices, which gives a
// zero step for the usual "1 100" over 100 slices. So the pattern must hold exactly one
// %d (flags and width allowed), all three numbers must be given, and they must name as
// many files as there are slices, each holding a slice.
void check_meta_pattern(const fs::path& path, const MetaHeader& h, std::uint64_t slice_bytes) {
  const std::string file = path.string();
  std::istringstream words(h.data_file);
  std::vector<std::string> w;
  for (std::string t; words >> t;) w.push_back(t);
  const std::string& pattern = w.front();
  const auto percent = pattern.find('%');
  std::size_t q = percent + 1;
  while (q < pattern.size() && (pattern[q] == '0' || pattern[q] == '-' || pattern[q] == '+' || pattern[q] == ' ')) ++q;
  const std::size_t width_start = q;
  while (q < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[q]))) ++q;
  if (q >= pattern.size() || (pattern[q] != 'd' && pattern[q] != 'i') || q - width_start > 3 ||
      pattern.find('%', q) != std::string::npos)
    throw Error(file, "ElementDataFile",
                "a file pattern must hold exactly one integer conversion such as %03d, got \"" +
                    pattern.substr(0, 64) + "\"");
  if (w.size() != 4)
    throw Error(file, "ElementDataFile",
                "a file pattern needs its first index, last index and step (\"" + pattern.substr(0, 64) +
                    " 1 100 1\"); got " + std::to_string(w.size() - 1) + " numbers");
  std::int64_t v[3];
  for (int i = 0; i < 3; ++i) {
    const std::string& t = w[static_cast<std::size_t>(i + 1)];
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v[i]);
    if (ec != std::errc() || end != t.data() + t.size() || std::abs(v[i]) > 1'000'000'000)
      throw Error(file, "ElementDataFile", "\"" + t.substr(0, 40) + "\" is not a file index");
  }
  if (v[2] < 1 || v[1] < v[0])
    throw Error(file, "ElementDataFile", "a file pattern's step must be ≥ 1 and its last index ≥ its first");
  const std::int64_t files = (v[1] - v[0]) / v[2] + 1;
  if (files != h.dims.back())
    throw Error(file, "ElementDataFile",
                "the pattern names " + std::to_string(files) + " files, but the last DimSize is " +
                    std::to_string(h.dims.back()) + " (one file per slice)");
  for (std::int64_t i = v[0]; i <= v[1]; i += v[2]) {
    char name[300];
    std::snprintf(name, sizeof name, pattern.c_str(), static_cast<int>(i));  // one %d, checked above
    check_slice_file(path, path.parent_path() / name, h.compressed, slice_bytes);
  }
}

// "ElementDataFile = LIST", then one file name a line, a file per slice of the last axis.
// MetaIO takes each of the next lines for a name, whatever it holds (fuzzing: empty lines
// after LIST crashed MetaImage::ReadStream), and any name starting "LIST" for a list. So
// the value must be LIST alone (a sub-dimension other than the slices' is not read), and
// as many lines as slices must follow, each naming a file that holds a slice.
void check_meta_list(const fs::path& path, const MetaHeader& h, std::uint64_t slice_bytes) {
  const std::string file = path.string();
  if (h.data_file != "LIST" && h.data_file != "LIST " + std::to_string(h.dims.size() - 1))
    throw Error(file, "ElementDataFile",
                "expected LIST (one file per slice), got \"" + h.data_file.substr(0, 64) + "\"");
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(h.data_offset));
  for (std::int64_t k = 0; k < h.dims.back(); ++k) {
    std::string name;
    if (!std::getline(in, name))
      throw Error(file, "ElementDataFile",
                  "the list ends after " + std::to_string(k) + " of " + std::to_string(h.dims.back()) + " files");
    while (!name.empty() && std::isspace(static_cast<unsigned char>(name.back()))) name.pop_back();
    const auto first = name.find_first_not_of(" \t");
    name = first == std::string::npos ? std::string() : name.substr(first);
    if (name.empty() || name.size() > 255)
      throw Error(file, "ElementDataFile", "line " + std::to_string(k + 1) + " of the list names no file");
    check_slice_file(path, path.parent_path() / name, h.compressed, slice_bytes);
  }
}

// Raw data must be in the file whole; compressed data must inflate to the full size.
void check_meta_data(const fs::path& path, const MetaHeader& h, std::uint64_t samples) {
  const std::uint64_t esize = element_size(h.element_type);
  // MetaIO takes an unknown type for MET_NONE, of size 0, and divides by it (fuzzing:
  // "METBinaryDataByte_ULONG" with a file pattern).
  if (esize == 0)
    throw Error(path.string(), "ElementType",
                h.element_type.empty() ? std::string("missing")
                                       : "\"" + h.element_type.substr(0, 40) + "\" is not a scalar type (MET_UCHAR ... MET_DOUBLE)");
  if (h.data_file.find('%') != std::string::npos) {
    const std::uint64_t per_sample = esize * static_cast<std::uint64_t>(std::max<std::int64_t>(h.channels, 1));
    check_meta_pattern(path, h, samples / static_cast<std::uint64_t>(h.dims.back()) * per_sample);
    return;
  }
  if (h.data_file.rfind("LIST", 0) == 0) {
    check_meta_list(path, h, samples / static_cast<std::uint64_t>(h.dims.back()) * esize *
                                 static_cast<std::uint64_t>(std::max<std::int64_t>(h.channels, 1)));
    return;
  }
  const std::uint64_t want = samples * esize * static_cast<std::uint64_t>(std::max<std::int64_t>(h.channels, 1));
  const bool local = h.data_file == "LOCAL";
  const fs::path data = local ? path : path.parent_path() / h.data_file;
  const std::string file = path.string();
  std::error_code ec;
  const auto size = fs::file_size(data, ec);
  if (ec) throw Error(file, "ElementDataFile", "cannot open " + data.string());
  const std::uint64_t start = local ? h.data_offset : static_cast<std::uint64_t>(std::max<std::int64_t>(h.header_size, 0));
  if (h.compressed) {
    std::ifstream in(data, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(start));
    const std::uint64_t got = inflated_size(in, file);
    if (got < want)
      throw Error(file, "CompressedData",
                  "inflates to " + std::to_string(got) + " bytes, expected " + std::to_string(want));
  } else if (size < start || size - start < want) {
    throw Error(file, "ElementDataFile",
                data.string() + " holds " + std::to_string(size < start ? 0 : size - start) +
                    " bytes of data, expected " + std::to_string(want));
  }
}

// A header value of exactly `want` numbers, each a whole token (MetaIO reads as many as
// NDims says with no check of what it got: "5 4\"3" would give it two sizes and garbage).
std::vector<double> meta_numbers(const std::string& value, std::size_t want, const std::string& file,
                                 const std::string& key) {
  std::istringstream tokens(value);
  std::vector<double> out;
  std::string t;
  while (tokens >> t) {
    std::string_view v = t;
    if (!v.empty() && v.front() == '+') v.remove_prefix(1);
    double d = 0;
    const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), d);
    if (ec != std::errc() || end != v.data() + v.size() || !std::isfinite(d))
      throw Error(file, key, "\"" + t.substr(0, 40) + "\" is not a number");
    out.push_back(d);
  }
  if (out.size() != want)
    throw Error(file, key,
                "expected " + std::to_string(want) + " numbers (NDims decides how many), got " +
                    std::to_string(out.size()));
  return out;
}

// The text header up to ElementDataFile: MetaIO allocates DimSize before reading the
// data, so the sizes are checked here first.
MetaHeader read_meta_header(const std::string& file, std::uintmax_t size) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file, "", "cannot open");
  std::string head(static_cast<std::size_t>(std::min<std::uintmax_t>(size, 1 << 16)), '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  std::istringstream lines(head);
  std::string line;
  MetaHeader h;
  bool data_file = false;
  while (std::getline(lines, line)) {
    // MetaIO copies header values into fixed buffers: a header line with binary bytes in
    // it (a damaged file) overflows them. A header is text.
    if (!std::all_of(line.begin(), line.end(), [](unsigned char c) {
          return (c >= 0x20 && c < 0x7f) || c == '\t' || c == '\r';
        }))
      throw Error(file, "header", "a header line holds bytes that are not text (a damaged file)");
    const auto eq = line.find('=');
    // MetaIO skips a line without '=' but reads an array value on across lines, and a key
    // ended by ':' looks for its '=' on the next one: what it would read is not what is
    // checked here. A header is "Key = Value" lines (and blank ones).
    if (eq == std::string::npos) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      throw Error(file, "header",
                  "line \"" + line.substr(0, 40) + "\" is not a MetaImage \"Key = Value\" line");
    }
    std::string key = line.substr(0, eq);
    key.erase(key.find_last_not_of(" \t") + 1);
    key.erase(0, key.find_first_not_of(" \t"));
    // MetaIO copies each key into a fixed buffer: a long or binary one (a damaged header)
    // corrupts its heap. Keys are names.
    if (key.empty() || key.size() > 64 ||
        !std::all_of(key.begin(), key.end(),
                     [](unsigned char c) { return std::isalnum(c) || c == '_'; }))
      throw Error(file, "header",
                  "line \"" + line.substr(0, 40) + "\" is not a MetaImage \"Key = Value\" line");
    if (line.size() > 4000) throw Error(file, key, "a header line longer than 4000 bytes");
    const std::string value = line.substr(eq + 1);
    std::istringstream values(value);
    std::string word;
    // MetaIO sizes its arrays from NDims: the keys that depend on it must come after it
    // and hold exactly as many numbers.
    const bool per_axis = key == "DimSize" || key == "ElementSpacing" || key == "ElementSize" ||
                          key == "Offset" || key == "Position" || key == "Origin" ||
                          key == "CenterOfRotation";
    const bool per_axis_squared = key == "TransformMatrix" || key == "Rotation" || key == "Orientation";
    // MetaIO copies a string value (ObjectType, Name, Comment, ...) into a 255-byte member
    // with strcpy (fuzzing: a 300-byte ObjectType overran it); only the number lists it
    // reads number by number may be longer.
    if (!per_axis && !per_axis_squared && value.size() > 254)
      throw Error(file, key, "a value longer than 254 characters");
    if ((per_axis || per_axis_squared) && h.ndims == 0)
      throw Error(file, key, "comes before NDims, which says how many numbers it holds");
    if (key == "NDims") {
      const auto n = meta_numbers(value, 1, file, key);
      if (n[0] != 1 && n[0] != 2 && n[0] != 3)
        throw Error(file, key, "expected 1, 2 or 3 (a volume), got " + format_number(n[0]));
      if (h.ndims != 0) throw Error(file, key, "is given twice");
      h.ndims = static_cast<int>(n[0]);
    } else if (key == "ElementType") {
      // MetaIO takes the whole rest of the line for the type (fuzzing: "=MET_USHORT MET_FL"
      // made it allocate 2^63 bytes, while its first word alone is a type).
      std::string type = value;
      type.erase(0, type.find_first_not_of(" \t="));
      type.erase(type.find_last_not_of(" \t\r") + 1);
      if (type.find_first_of(" \t") != std::string::npos)
        throw Error(file, key, "\"" + type.substr(0, 40) + "\" is not one type name (MET_UCHAR ... MET_DOUBLE)");
      h.element_type = type;
    } else if (key == "ElementNumberOfChannels") {
      const auto n = meta_numbers(value, 1, file, key);
      if (n[0] != std::floor(n[0]) || n[0] < 1 || n[0] > 64)
        throw Error(file, key, "expected a whole number of channels from 1 to 64");
      h.channels = static_cast<std::int64_t>(n[0]);
    } else if (key == "HeaderSize") {
      const auto n = meta_numbers(value, 1, file, key);
      if (n[0] != std::floor(n[0]) || n[0] < -1 || n[0] > 9e15)
        throw Error(file, key, "expected a whole number of bytes (or -1)");
      h.header_size = static_cast<std::int64_t>(n[0]);
    } else if (key == "CompressedData") {
      values >> word;
      h.compressed = word == "True" || word == "true" || word == "1";
    } else if (key == "DimSize") {
      if (!h.dims.empty()) throw Error(file, key, "is given twice");
      for (double v : meta_numbers(value, static_cast<std::size_t>(h.ndims), file, key)) {
        if (v != std::floor(v) || v < 1 || v > 9e15)
          throw Error(file, key, "expected whole sizes ≥ 1, got " + format_number(v));
        h.dims.push_back(static_cast<std::int64_t>(v));
      }
    } else if (per_axis) {
      meta_numbers(value, static_cast<std::size_t>(h.ndims), file, key);
    } else if (per_axis_squared) {
      h.transform = meta_numbers(value, static_cast<std::size_t>(h.ndims * h.ndims), file, key);
    } else if (key == "ElementDataFile") {
      std::getline(values >> std::ws, h.data_file);
      while (!h.data_file.empty() && std::isspace(static_cast<unsigned char>(h.data_file.back())))
        h.data_file.pop_back();
      if (h.data_file.size() > 255)
        throw Error(file, "ElementDataFile", "a file name longer than 255 characters");
      h.data_offset = static_cast<std::uint64_t>(lines.tellg());
      data_file = true;
      break;
    }
  }
  if (!data_file)
    throw Error(file, "ElementDataFile",
                "not a MetaImage header (no ElementDataFile line in the first 64 KiB)");
  if (h.ndims == 0) throw Error(file, "NDims", "missing");
  if (h.dims.empty() || h.dims.size() > 3) throw Error(file, "DimSize", "expected 1 to 3 sizes");
  return h;
}

}  // namespace

Dataset read_metaimage(const fs::path& path, const ReadOptions& options) {
  const std::string file = path.string();
  const auto size = require_nonempty_file(file);
  const MetaHeader h = read_meta_header(file, size);
  std::int64_t d[3] = {1, 1, 1};
  for (std::size_t i = 0; i < h.dims.size(); ++i) d[i] = h.dims[i];
  const auto samples = checked_product(d[0], d[1], d[2], options.max_samples, file, "DimSize");
  check_meta_data(path, h, samples);

  VtkCapture capture(file, "");
  auto reader = vtkSmartPointer<vtkMetaImageReader>::New();
  capture.watch(reader);
  reader->SetFileName(file.c_str());
  reader->Update();
  capture.check(reader, "VTK could not read the MetaImage file");
  vtkImageData* out = reader->GetOutput();
  if (out == nullptr || out->GetPointData() == nullptr || out->GetNumberOfPoints() == 0)
    capture.fail("no image data in the file");
  int od[3];
  out->GetDimensions(od);
  if (od[0] != d[0] || od[1] != d[1] || od[2] != d[2])
    throw Error(file, "DimSize", "VTK read a grid of another size than the header states");
  Dataset data = dataset_from_image(out, options, file);
  // vtkMetaImageReader ignores TransformMatrix; MetaIO stores one axis per triple.
  if (h.transform.size() == 9) {
    GridGeometry& g = data.grid();
    for (int axis = 0; axis < 3; ++axis)
      for (int row = 0; row < 3; ++row)
        g.direction[static_cast<std::size_t>(row * 3 + axis)] =
            h.transform[static_cast<std::size_t>(axis * 3 + row)];
  }
  return data;
}

}  // namespace volsig::io::detail
