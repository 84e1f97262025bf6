// SPDX-License-Identifier: MIT
// The legacy dataset walk of vtk_legacy_check.hpp. It follows vtkDataReader's
// own reading order: a keyword line, then its data, in BINARY directly after the line's
// newline (big-endian), in ASCII as whitespace-separated tokens. Blocks it only needs to
// pass (FIELD arrays, POINTS) are skipped by their byte size in binary files; the cell
// list and the cell types are read and checked value by value.
#include "io/vtk/vtk_legacy_check.hpp"

#include <vtkCellType.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>
#include <vector>

#include "io/convert.hpp"
#include "volsig/error.hpp"

namespace volsig::io::detail {

namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// The types VTK's legacy reader knows; any other makes it misread what follows.
bool known_type(const std::string& t) {
  static const char* kTypes[] = {"bit", "char", "unsigned_char", "signed_char", "short", "unsigned_short",
                                 "int", "unsigned_int", "long", "unsigned_long", "float", "double",
                                 "vtkidtype", "vtktypeint64", "vtktypeuint64", "string", "utf8_string",
                                 "variant"};
  const std::string l = lower(t);
  return std::any_of(std::begin(kTypes), std::end(kTypes), [&](const char* k) { return l == k; });
}

}  // namespace

std::uint64_t legacy_binary_size(std::string type) {
  type = lower(type);
  if (type == "char" || type == "unsigned_char" || type == "signed_char") return 1;
  if (type == "short" || type == "unsigned_short") return 2;
  if (type == "int" || type == "unsigned_int" || type == "float" || type == "vtkidtype" ||
      type == "vtktypeint32" || type == "vtktypeuint32")
    return 4;
  if (type == "long" || type == "unsigned_long" || type == "double" || type == "vtktypeint64" ||
      type == "vtktypeuint64")
    return 8;
  return 0;
}

namespace {

bool ascii_value_reads(std::string_view t, const std::string& type);

// Whitespace-separated tokens of an ASCII block, read through a buffer of its own (a
// stream's operator>> costs a string per token); the stream is left right after the
// last token taken, where VTK's reader will be.
class Tokens {
 public:
  explicit Tokens(std::ifstream& in) : in_(in), base_(in.tellg()) {}
  ~Tokens() {
    in_.clear();
    in_.seekg(base_ + static_cast<std::streamoff>(consumed_));
  }
  Tokens(const Tokens&) = delete;
  Tokens& operator=(const Tokens&) = delete;

  bool next(std::string_view& out) {
    spill_.clear();
    while (true) {  // skip whitespace
      if (pos_ == len_ && !refill()) return false;
      if (!std::isspace(static_cast<unsigned char>(buf_[pos_]))) break;
      ++pos_;
      ++consumed_;
    }
    const std::size_t start = pos_;
    while (pos_ < len_ && !std::isspace(static_cast<unsigned char>(buf_[pos_]))) ++pos_;
    if (pos_ < len_ || in_.eof()) {
      consumed_ += pos_ - start;
      out = std::string_view(buf_.data() + start, pos_ - start);
      return true;
    }
    // The token runs past the buffer: gather it.
    spill_.assign(buf_.data() + start, pos_ - start);
    consumed_ += pos_ - start;
    while (refill()) {
      std::size_t e = 0;
      while (e < len_ && !std::isspace(static_cast<unsigned char>(buf_[e]))) ++e;
      spill_.append(buf_.data(), e);
      consumed_ += e;
      pos_ = e;
      if (e < len_ || spill_.size() > 4096) break;
    }
    out = spill_;
    return true;
  }

 private:
  bool refill() {
    if (!in_) return false;
    in_.read(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    len_ = static_cast<std::size_t>(in_.gcount());
    pos_ = 0;
    return len_ > 0;
  }
  std::ifstream& in_;
  std::streamoff base_;
  std::array<char, 1 << 16> buf_{};
  std::size_t pos_ = 0, len_ = 0, consumed_ = 0;
  std::string spill_;
};

class Walk {
 public:
  Walk(const fs::path& path, std::string file, bool binary)
      : in_(path, std::ios::binary), file_(std::move(file)), binary_(binary) {
    std::error_code ec;
    size_ = fs::file_size(path, ec);
    if (!in_ || ec) throw Error(file_, "", "cannot open");
  }

  // The next line, without its newline; false at the end of the file.
  bool raw_line(std::string& out) {
    out.clear();
    char c;
    bool any = false;
    while (in_.get(c)) {
      any = true;
      if (c == '\n') return true;
      if (out.size() > 4096) throw Error(file_, "header", "a keyword line longer than 4096 bytes");
      out += c;
    }
    in_.clear(std::ios::eofbit);
    return any;
  }
  static bool blank(const std::string& l) { return l.find_first_not_of(" \t\r") == std::string::npos; }
  // The next non-blank line.
  bool line(std::string& out) {
    while (raw_line(out))
      if (!blank(out)) return true;
    return false;
  }

  std::uint64_t size() const { return size_; }
  std::uint64_t left() {
    const auto pos = in_.tellg();
    return pos < 0 ? 0 : size_ - static_cast<std::uint64_t>(pos);
  }

  // Passes `count` values of `type`: by size in binary, token by token in ASCII.
  // False when the type has no fixed size (the walk cannot go on).
  bool skip(std::uint64_t count, const std::string& type, const std::string& field) {
    if (!known_type(type)) throw Error(file_, field, "the unknown data type \"" + type.substr(0, 40) + "\"");
    if (binary_) {
      const std::uint64_t each = legacy_binary_size(type);
      if (each == 0) return false;
      if (count > left() / each)
        throw Error(file_, field,
                    std::to_string(count) + " values of " + type + " do not fit in the " +
                        std::to_string(left()) + " bytes left");
      in_.seekg(static_cast<std::streamoff>(count * each), std::ios::cur);
      return true;
    }
    if (type == "string" || type == "utf8_string" || type == "variant") return false;
    Tokens tokens(in_);
    std::string_view t;
    const std::string l = lower(type);
    for (std::uint64_t i = 0; i < count; ++i) {
      if (!tokens.next(t)) throw Error(file_, field, "the file ends after " + std::to_string(i) + " of " + std::to_string(count) + " values");
      // VTK reads each value with operator>> and, when one fails, goes on with the
      // block half read (a crash in ReadMeshSimple): every token must be one it reads.
      if (!ascii_value_reads(t, l))
        throw Error(file_, field,
                    "value " + std::to_string(i) + ", \"" + std::string(t.substr(0, 40)) + "\", is not a " + type);
    }
    return true;
  }

  // Reads `count` integers of `type` into `sink(value)`, in chunks.
  template <typename Sink>
  void integers(std::uint64_t count, const std::string& type, const std::string& field, Sink&& sink) {
    if (!binary_) {
      Tokens tokens(in_);
      std::string_view t;
      for (std::uint64_t i = 0; i < count; ++i) {
        if (!tokens.next(t))
          throw Error(file_, field, "the file ends after " + std::to_string(i) + " of " + std::to_string(count) + " values");
        std::int64_t v = 0;
        const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec != std::errc() || end != t.data() + t.size())
          throw Error(file_, field, "\"" + std::string(t.substr(0, 40)) + "\" is not an integer");
        sink(v);
      }
      return;
    }
    const std::uint64_t each = legacy_binary_size(type);
    if (each != 4 && each != 8) throw Error(file_, field, "integers of type " + type + " are not supported");
    if (count > left() / each)
      throw Error(file_, field,
                  std::to_string(count) + " values do not fit in the " + std::to_string(left()) +
                      " bytes left");
    std::vector<unsigned char> buffer(std::size_t{1} << 18);
    std::uint64_t done = 0;
    while (done < count) {
      const std::uint64_t n = std::min<std::uint64_t>(count - done, buffer.size() / each);
      in_.read(reinterpret_cast<char*>(buffer.data()), static_cast<std::streamsize>(n * each));
      if (static_cast<std::uint64_t>(in_.gcount()) != n * each)
        throw Error(file_, field, "the file ends inside the block");
      // Big-endian on disk.
      if (each == 4) {
        for (std::uint64_t i = 0; i < n; ++i) {
          std::uint32_t u;
          std::memcpy(&u, buffer.data() + i * 4, 4);
          sink(static_cast<std::int64_t>(static_cast<std::int32_t>(__builtin_bswap32(u))));
        }
      } else {
        for (std::uint64_t i = 0; i < n; ++i) {
          std::uint64_t u;
          std::memcpy(&u, buffer.data() + i * 8, 8);
          sink(static_cast<std::int64_t>(__builtin_bswap64(u)));
        }
      }
      done += n;
    }
  }

  const std::string& file() const { return file_; }

 private:
  std::ifstream in_;
  std::string file_;
  bool binary_;
  std::uint64_t size_ = 0;
};

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return s;
}

// Whether operator>> of VTK's ASCII reader takes the whole token `t` as a value of the
// (lower-case) type: a decimal number (no "nan", "inf" or hex, which it refuses or
// reads in part) within the type's range.
bool ascii_value_reads(std::string_view t, const std::string& type) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  const std::string_view digits = !t.empty() && t.front() == '-' ? t.substr(1) : t;
  if (digits.empty() || !(std::isdigit(static_cast<unsigned char>(digits.front())) || digits.front() == '.'))
    return false;
  const char* end = t.data() + t.size();
  if (type == "float" || type == "double") {
    double v = 0;
    const auto [at, ec] = std::from_chars(t.data(), end, v);
    if (at != end) return false;
    if (ec == std::errc::result_out_of_range)  // an underflow reads as 0; an overflow fails
      return t.find("e-") != std::string_view::npos || t.find("E-") != std::string_view::npos;
    if (ec != std::errc()) return false;
    return type == "double" || std::abs(v) <= static_cast<double>(std::numeric_limits<float>::max());
  }
  std::int64_t v = 0;
  const auto [at, ec] = std::from_chars(t.data(), end, v);
  if (ec != std::errc() || at != end) return false;
  const bool wide = legacy_binary_size(type) == 8 || type == "vtkidtype";
  const bool is_unsigned = type.rfind("unsigned", 0) == 0 || type == "vtktypeuint64";
  if (is_unsigned && v < 0) return false;
  return wide || (v >= std::numeric_limits<std::int32_t>::min() && v <= std::numeric_limits<std::uint32_t>::max());
}

// VTK reads a keyword's values token by token, then the next token as the next keyword:
// text left on the line after the values (fuzzing: "DIMENSIONS 5 4 3FieldData 1 1", whose
// "3" ends a number and whose "FieldData" starts a FIELD block) would be read as more of
// the file than the walk saw. VTK's writers end the line there.
void nothing_after(std::istream& values, const std::string& file, const std::string& key) {
  std::string extra;
  if (values >> extra)
    throw Error(file, key, "unexpected \"" + extra.substr(0, 40) + "\" after its values on the line");
}

}  // namespace

LegacySummary check_legacy_dataset(const fs::path& path, const std::string& file, bool binary, LegacyKind kind,
                                   std::uint64_t max_samples) {
  Walk w(path, file, binary);
  LegacySummary out;
  const bool structured = kind != LegacyKind::unstructured_grid;
  std::uint64_t grid_points = 0;  // DIMENSIONS or EXTENT, once read
  std::string line;
  if (!w.raw_line(line)) return out;
  // "# vtk DataFile Version 5.1" writes its cells as OFFSETS and CONNECTIVITY arrays.
  const bool offsets_layout = line.find("Version 5") != std::string::npos;
  // The title is the whole second line, blank or not; then the encoding and DATASET.
  if (!w.raw_line(line) || !w.line(line) || !w.line(line)) return out;
  std::uint64_t cells = 0;
  bool have_points = false, have_cells = false;
  std::string key;
  std::istringstream rest;
  // The next keyword line. After a data block VTK (≥ 8) may write a METADATA section,
  // which runs to the next blank line; it is passed over like VTK does.
  auto next_keyword = [&]() {
    while (w.line(line)) {
      rest.clear();  // reused: a move-assigned stream trips a GCC 12 -Wstringop-overflow false positive
      rest.str(line);
      rest >> key;
      key = upper(key);
      if (key != "METADATA") return true;
      std::string l;
      while (w.raw_line(l) && !Walk::blank(l)) {
      }
    }
    return false;
  };
  while (next_keyword()) {
    if (key == "FIELD") {
      std::string name;
      std::int64_t arrays = -1;
      if (!(rest >> name >> arrays) || arrays < 0)
        throw Error(file, "FIELD", "expected a name and an array count");
      nothing_after(rest, file, "FIELD");
      for (std::int64_t a = 0; a < arrays; ++a) {
        if (!w.line(line)) throw Error(file, "FIELD", "the file ends before array " + std::to_string(a));
        std::istringstream al(line);
        std::string aname, type;
        std::int64_t comps = -1, tuples = -1;
        al >> aname;
        if (aname == "NULL_ARRAY") continue;
        if (!(al >> comps >> tuples >> type) || comps < 0 || tuples < 0)
          throw Error(file, "FIELD",
                      "array \"" + aname.substr(0, 40) + "\": expected components, tuples and a type");
        nothing_after(al, file, "FIELD");
        if (comps > 0 &&
            static_cast<std::uint64_t>(tuples) > (std::uint64_t{1} << 56) / static_cast<std::uint64_t>(comps))
          throw Error(file, "FIELD", "array \"" + aname.substr(0, 40) + "\" claims an absurd size");
        if (!w.skip(static_cast<std::uint64_t>(comps) * static_cast<std::uint64_t>(tuples), type, "FIELD"))
          return out;
      }
    } else if (structured && (key == "DIMENSIONS" || key == "EXTENT")) {
      // Sizes VTK multiplies in int and allocates from: each must be a whole positive
      // number, and the grid must fit the file (a value takes at least a byte) and the limit.
      std::array<std::int64_t, 6> v{};
      const int n = key == "DIMENSIONS" ? 3 : 6;
      for (int i = 0; i < n; ++i)
        if (!(rest >> v[static_cast<std::size_t>(i)]) || std::abs(v[static_cast<std::size_t>(i)]) > std::numeric_limits<std::int32_t>::max())
          throw Error(file, key, n == 3 ? "expected three integers" : "expected six integers");
      nothing_after(rest, file, key);
      const std::array<std::int64_t, 3> dims =
          n == 3 ? std::array<std::int64_t, 3>{v[0], v[1], v[2]}
                 : std::array<std::int64_t, 3>{v[1] - v[0] + 1, v[3] - v[2] + 1, v[5] - v[4] + 1};
      grid_points = checked_product(dims[0], dims[1], dims[2], max_samples, file, key);
      if (grid_points > w.size())
        throw Error(file, key,
                    std::to_string(grid_points) + " samples cannot fit in a file of " + std::to_string(w.size()) +
                        " bytes");
    } else if (kind == LegacyKind::structured_points && (key == "SPACING" || key == "ASPECT_RATIO" || key == "ORIGIN")) {
      double a = 0, b = 0, c = 0;
      if (!(rest >> a >> b >> c)) throw Error(file, key, "expected three numbers");
      nothing_after(rest, file, key);
    } else if (kind == LegacyKind::structured_grid && key == "BLANKING") {
      // Version < 4 files: one value per grid point.
      std::int64_t n = -1;
      std::string type;
      if (!(rest >> n >> type) || n < 0) throw Error(file, "BLANKING", "expected a count and a type");
      nothing_after(rest, file, "BLANKING");
      if (grid_points == 0) throw Error(file, "BLANKING", "the blanking comes before the DIMENSIONS");
      if (!w.skip(grid_points, type, "BLANKING")) return out;
    } else if (kind != LegacyKind::structured_points && key == "POINTS") {
      std::string count, type;
      std::int64_t n = -1;
      if (!(rest >> count >> type)) throw Error(file, "POINTS", "expected a count and a type");
      nothing_after(rest, file, "POINTS");
      const auto [end, ec] = std::from_chars(count.data(), count.data() + count.size(), n);
      if (ec != std::errc() || end != count.data() + count.size() || n < 0)
        throw Error(file, "POINTS", "expected a count and a type, got \"" + count.substr(0, 40) + "\"");
      // Points are numbers; VTK would read any array type here (a string type made it
      // allocate from garbage: fuzzing).
      if (legacy_binary_size(type) == 0)
        throw Error(file, "POINTS", "the points must be numbers (float, double, ...), not \"" + type.substr(0, 40) + "\"");
      check_sample_count(static_cast<std::uint64_t>(n), max_samples, file, "POINTS");
      if (!w.skip(3 * static_cast<std::uint64_t>(n), type, "POINTS")) return out;
      out.points = static_cast<std::uint64_t>(n);
      have_points = true;
    } else if (!structured && key == "CELLS") {
      std::int64_t a = -1, b = -1;
      if (!(rest >> a >> b) || a < 0 || b < 0) throw Error(file, "CELLS", "expected two counts");
      nothing_after(rest, file, "CELLS");
      if (!have_points) throw Error(file, "CELLS", "the cells come before the POINTS");
      const auto np = static_cast<std::int64_t>(out.points);
      auto point_in_range = [&](std::int64_t v, std::uint64_t cell) {
        if (v < 0 || v >= np)
          throw Error(file, "CELLS",
                      "cell " + std::to_string(cell) + " uses point " + std::to_string(v) +
                          ", but there are " + std::to_string(np) + " points");
      };
      if (offsets_layout) {
        // a offsets (a − 1 cells), then b connectivity entries.
        std::string sub, type;
        std::istringstream offsets_line;
        if (w.line(line)) offsets_line.str(line);
        if (!(offsets_line >> sub >> type) || upper(sub) != "OFFSETS")
          throw Error(file, "CELLS", "expected an OFFSETS line after CELLS (a version 5 file)");
        nothing_after(offsets_line, file, "OFFSETS");
        std::int64_t previous = -1;
        std::uint64_t i = 0;
        w.integers(static_cast<std::uint64_t>(a), type, "OFFSETS", [&](std::int64_t v) {
          if ((i == 0 && v != 0) || v < previous || v > b)
            throw Error(file, "OFFSETS",
                        "offset " + std::to_string(i) + " is " + std::to_string(v) +
                            ": offsets must start at 0, not decrease and not pass " + std::to_string(b));
          previous = v;
          ++i;
        });
        if (a > 0 && previous != b)
          throw Error(file, "OFFSETS", "the last offset is " + std::to_string(previous) + ", expected " + std::to_string(b));
        std::istringstream connectivity_line;
        if (w.line(line)) connectivity_line.str(line);
        if (!(connectivity_line >> sub >> type) || upper(sub) != "CONNECTIVITY")
          throw Error(file, "CELLS", "expected a CONNECTIVITY line after the offsets");
        nothing_after(connectivity_line, file, "CONNECTIVITY");
        w.integers(static_cast<std::uint64_t>(b), type, "CONNECTIVITY",
                   [&](std::int64_t v) { point_in_range(v, 0); });
        cells = a > 0 ? static_cast<std::uint64_t>(a - 1) : 0;
      } else {
        // b integers: each cell's point count, then its points.
        std::int64_t left_in_cell = 0;
        std::uint64_t counted = 0, index = 0;
        w.integers(static_cast<std::uint64_t>(b), "int", "CELLS", [&](std::int64_t v) {
          ++index;
          if (left_in_cell > 0) {
            point_in_range(v, counted - 1);
            --left_in_cell;
            return;
          }
          const std::uint64_t remaining = static_cast<std::uint64_t>(b) - index;
          if (v < 0 || static_cast<std::uint64_t>(v) > remaining)
            throw Error(file, "CELLS",
                        "cell " + std::to_string(counted) + " lists " + std::to_string(v) +
                            " points, but " + std::to_string(remaining) + " values are left in the block");
          if (++counted > static_cast<std::uint64_t>(a))
            throw Error(file, "CELLS", "more cells than the " + std::to_string(a) + " the header states");
          left_in_cell = v;
        });
        if (counted != static_cast<std::uint64_t>(a))
          throw Error(file, "CELLS",
                      "the block holds " + std::to_string(counted) + " cells, the header states " +
                          std::to_string(a));
        cells = counted;
      }
      have_cells = true;
    } else if (!structured && key == "CELL_TYPES") {
      std::int64_t n = -1;
      if (!(rest >> n) || n < 0) throw Error(file, "CELL_TYPES", "expected a count");
      nothing_after(rest, file, "CELL_TYPES");
      if (!have_cells || static_cast<std::uint64_t>(n) != cells)
        throw Error(file, "CELL_TYPES", std::to_string(n) + " types for " + std::to_string(cells) + " cells");
      std::uint64_t i = 0;
      w.integers(static_cast<std::uint64_t>(n), "int", "CELL_TYPES", [&](std::int64_t t) {
        if (t < 0 || t >= VTK_NUMBER_OF_CELL_TYPES)
          throw Error(file, "CELL_TYPES", "cell " + std::to_string(i) + " has the unknown type " + std::to_string(t));
        // A polyhedron's points are a face stream that vtkUnstructuredGrid::SetCells
        // decomposes as it reads, past the cell's end when the stream is damaged (a
        // crash). volsig reads no polyhedra (vtk_convert.cpp): refused before VTK's reader.
        if (t == VTK_POLYHEDRON)
          throw Error(file, "CELL_TYPES",
                      "cell " + std::to_string(i) +
                          " is a polyhedron: expected tetrahedra, hexahedra, wedges or pyramids");
        ++i;
      });
      out.cells = cells;
      out.checked = true;
      // Only attributes may follow; VTK's reader returns early from anything else
      // without freeing the cells it read.
      if (next_keyword() && key != "POINT_DATA" && key != "CELL_DATA")
        throw Error(file, "CELL_TYPES",
                    "\"" + key.substr(0, 40) + "\" after the cell types, where POINT_DATA or CELL_DATA belongs");
      return out;  // the attributes are VTK's to check
    } else if (key == "POINT_DATA" || key == "CELL_DATA") {
      return out;  // attributes before any cells: VTK reads no cells after them
    } else {
      // VTK's reader stops at a keyword it does not know, but not always cleanly.
      static const char* kNames[] = {"structured points", "structured grid", "unstructured grid"};
      throw Error(file, "DATASET",
                  "the unknown keyword \"" + key.substr(0, 40) + "\" in a " + kNames[static_cast<int>(kind)]);
    }
  }
  return out;
}

}  // namespace volsig::io::detail
