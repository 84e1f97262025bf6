// SPDX-License-Identifier: MIT
// The tetrahedral ".off" format of the GPU unstructured-volume renderers (HAPT, Maximo &
// Marroquim's projected tetrahedra, Bernardon & Comba's HAVS-era ray caster), which
// shared the classic spx/blunt/comb/post/delta meshes in it (MANIFEST.md §D). It is NOT
// Geomview's surface OFF: there is no keyword line. Layout, as read by
// IndexedTetraSet::readOff in Comba & Bernardon's Tetra.cpp (UFRGS, 2005), which scans
// "%u %u", then npoints × "%lf %lf %lf %lf", then ntets × "%u %u %u %u":
//
//   npoints ntets
//   x y z scalar            (npoints lines)
//   i j k l                 (ntets lines, 0-based point indices)
//
// Those readers accept any whitespace; volsig parses line by line so that an error can
// name its line, and allows only blank lines besides (CR-LF line ends are fine) and, as
// a leniency of its own, a first line holding just the keyword "OFF" or "TOFF" (some
// converters add one). Geomview's "nv nf ne" count line is recognised and refused. Sizes
// are checked against options.max_samples and against the file size before any vector
// is sized: every point or tet line needs at least 8 bytes ("0 0 0 0\n").
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "io/convert.hpp"
#include "io/formats.hpp"
#include "volsig/atomic_file.hpp"
#include "volsig/error.hpp"

namespace volsig::io::detail {

namespace {

constexpr std::uint64_t kMinLineBytes = 8;

// Reads non-blank lines, counting every line for the messages.
class LineReader {
 public:
  LineReader(const fs::path& path, std::string file) : in_(path, std::ios::binary), file_(std::move(file)) {
    if (!in_) throw Error(file_, "", "cannot open for reading");
  }
  // Next non-blank line split into tokens; false at end of file.
  bool next(std::vector<std::string_view>& tokens) {
    while (std::getline(in_, line_)) {
      ++number_;
      tokens.clear();
      std::size_t i = 0;
      while (i < line_.size()) {
        while (i < line_.size() && is_space(line_[i])) ++i;
        const std::size_t b = i;
        while (i < line_.size() && !is_space(line_[i])) ++i;
        if (i > b) tokens.emplace_back(line_.data() + b, i - b);
      }
      if (!tokens.empty()) return true;
    }
    if (in_.bad()) throw Error(file_, "", "read error");
    return false;
  }
  std::string where() const { return "line " + std::to_string(number_); }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
  std::ifstream in_;
  std::string file_, line_;
  std::uint64_t number_ = 0;
};

template <typename T>
bool parse(std::string_view s, T& out) {
  const char* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && p == end;
}

// A token echoed into a one-line message: at most 40 bytes, non-ASCII/control as '?'.
std::string quoted(std::string_view s) {
  std::string out = "\"";
  for (const char c : s.substr(0, 40))
    out += (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) ? '?' : c;
  return out + (s.size() > 40 ? "…\"" : "\"");
}

}  // namespace

Dataset read_off(const fs::path& path, const ReadOptions& options) {
  const std::string file = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(file, "", "no such file");
  if (!fs::is_regular_file(path, ec)) throw Error(file, "", "not a regular file");
  const std::uint64_t file_bytes = fs::file_size(path, ec);
  if (ec) throw Error(file, "", "cannot get the file size: " + ec.message());
  if (file_bytes == 0) throw Error(file, "", "empty file, expected \"npoints ntets\"");

  LineReader lines(path, file);
  std::vector<std::string_view> tok;
  if (!lines.next(tok)) throw Error(file, "", "no content, expected \"npoints ntets\"");
  const bool keyword = tok.size() == 1 && (tok[0] == "OFF" || tok[0] == "TOFF");
  if (keyword && !lines.next(tok))
    throw Error(file, "", "nothing after the keyword, expected \"npoints ntets\"");
  std::uint64_t np = 0, nt = 0;
  if (keyword && tok.size() == 3)
    throw Error(file, lines.where(),
                "three counts \"nv nf ne\": a Geomview surface OFF file; volsig reads "
                "tetrahedral meshes (\"npoints ntets\")");
  if (tok.size() != 2 || !parse(tok[0], np) || !parse(tok[1], nt))
    throw Error(file, lines.where(),
                "expected \"npoints ntets\" (two non-negative integers; volsig reads the "
                "tetrahedral .off of volume renderers, not Geomview's surface OFF), got " +
                    quoted(tok[0]) + (tok.size() > 1 ? " …" : ""));
  check_sample_count(np, options.max_samples, file, "npoints");
  if (np > std::uint64_t{std::numeric_limits<std::uint32_t>::max()} + 1)
    throw Error(file, "npoints", "more points than 32-bit indices can address");
  // Each line takes ≥ 8 bytes, so a header promising more lines than fit is a lie; this
  // bounds the tet count too (16 bytes in memory per ≥ 8 in the file).
  const std::uint64_t line_cap = file_bytes / kMinLineBytes + 1;
  if (np > line_cap || nt > line_cap - np)
    throw Error(file, "npoints",
                "header claims " + std::to_string(np) + " points and " + std::to_string(nt) +
                    " tetrahedra, but the file has only " + std::to_string(file_bytes) +
                    " bytes (refused before allocating)");

  TetMesh mesh;
  mesh.points.resize(np);
  std::vector<double> scalars(np);
  for (std::uint64_t i = 0; i < np; ++i) {
    if (!lines.next(tok))
      throw Error(file, "points",
                  "file ended after " + std::to_string(i) + " of " + std::to_string(np) + " points");
    if (tok.size() != 4)
      throw Error(file, lines.where(),
                  "expected 4 numbers \"x y z scalar\" for point " + std::to_string(i) + ", got " +
                      std::to_string(tok.size()));
    for (int c = 0; c < 4; ++c) {
      double v = 0;
      if (!parse(tok[c], v))
        throw Error(file, lines.where(), "expected a number, got " + quoted(tok[c]));
      if (c < 3) {
        if (!std::isfinite(v))
          throw Error(file, lines.where(),
                      "point " + std::to_string(i) + " has a non-finite coordinate");
        mesh.points[i][c] = v;
      } else {
        scalars[i] = v;  // NaN/Inf scalars are kept and counted (scalars.hpp)
      }
    }
  }
  mesh.tets.resize(nt);
  for (std::uint64_t t = 0; t < nt; ++t) {
    if (!lines.next(tok))
      throw Error(file, "tetrahedra",
                  "file ended after " + std::to_string(t) + " of " + std::to_string(nt) +
                      " tetrahedra");
    if (tok.size() != 4)
      throw Error(file, lines.where(),
                  "expected 4 point indices, got " + std::to_string(tok.size()));
    for (int c = 0; c < 4; ++c) {
      std::uint64_t v = 0;
      if (!parse(tok[c], v))
        throw Error(file, lines.where(),
                    "expected a non-negative integer point index, got " + quoted(tok[c]));
      if (v >= np)
        throw Error(file, lines.where(),
                    "tetrahedron " + std::to_string(t) + " indexes point " + std::to_string(v) +
                        ", only " + std::to_string(np) + " points");
      mesh.tets[t][c] = static_cast<std::uint32_t>(v);
    }
  }
  if (lines.next(tok))
    throw Error(file, lines.where(),
                "unexpected content after the last tetrahedron: " + quoted(tok[0]));

  ScalarField field;
  field.name = "scalars";
  convert_to_field(scalars.data(), ScalarType::f64, scalars.size(), false, field);
  Dataset data;
  data.geometry = std::move(mesh);
  data.steps.push_back(std::move(field));
  data.source = file;
  return data;
}

void write_off(const Dataset& data, const fs::path& path, const WriteOptions& options) {
  const std::string file = path.string();
  if (options.step >= data.steps.size())
    throw Error(file, "step",
                "time step " + std::to_string(options.step) + " does not exist (the data has " +
                    std::to_string(data.steps.size()) + ")");
  TetMesh from_grid;
  if (data.structured()) from_grid = grid_to_tets(data.grid());
  const TetMesh& mesh = data.structured() ? from_grid : data.mesh();
  const FloatBuffer& values = data.steps[options.step].values;
  if (values.size() != mesh.points.size())
    throw Error(file, data.steps[options.step].name, "value count does not match the points");

  AtomicFile atomic(path);
  {
    std::ofstream out(atomic.temporary(), std::ios::binary | std::ios::trunc);
    if (!out) throw Error(file, "", "cannot open the temporary file for writing");
    // Shortest round-trip text (std::to_chars): every double coordinate and float scalar
    // reads back bit-identical, which is at least max_digits10's precision.
    std::string buf;
    buf.reserve(1 << 20);
    char num[64];
    auto put = [&](auto v) {
      auto r = std::to_chars(num, num + sizeof num, v);
      buf.append(num, r.ptr);
    };
    auto flush = [&](bool force) {
      if (force || buf.size() > (1u << 20) - 256) {
        out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
        buf.clear();
      }
    };
    put(mesh.points.size());
    buf += ' ';
    put(mesh.tets.size());
    buf += '\n';
    for (std::size_t i = 0; i < mesh.points.size(); ++i) {
      for (int c = 0; c < 3; ++c) {
        put(mesh.points[i][c]);
        buf += ' ';
      }
      put(values[i]);
      buf += '\n';
      flush(false);
    }
    for (const Tet& t : mesh.tets) {
      for (int c = 0; c < 4; ++c) {
        put(t[c]);
        buf += c < 3 ? ' ' : '\n';
      }
      flush(false);
    }
    flush(true);
    out.close();
    if (!out) throw Error(file, "", "write failed (disk full?)");
  }
  atomic.commit();
}

}  // namespace volsig::io::detail
