// SPDX-License-Identifier: MIT
// The netCDF classic header walk (netcdf_header_check.hpp). The grammar is netCDF's
// "File Format Specifications" (classic and 64-bit offset) and PnetCDF's CDF-5 note:
// big-endian; tags and types 32-bit; counts, lengths, dimension indices and vsize 32-bit
// in CDF-1/2 and 64-bit in CDF-5; begin 32-bit in CDF-1, 64-bit otherwise; names and
// attribute values padded to 4 bytes.
#include "io/vtk/netcdf_header_check.hpp"

#include <array>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

#include "volsig/error.hpp"

namespace volsig::io::detail {

namespace {

constexpr std::uint32_t kDimensionTag = 0x0A, kVariableTag = 0x0B, kAttributeTag = 0x0C;
constexpr std::uint64_t kMaxName = 256;       // NC_MAX_NAME
constexpr std::uint64_t kMaxRank = 1024;      // NC_MAX_VAR_DIMS
constexpr std::uint64_t kPad = 4;

std::uint64_t padded(std::uint64_t n) { return n + (kPad - n % kPad) % kPad; }

// Bytes of one value of a netCDF external type; 0 for none. CDF-5 adds the unsigned and
// 64-bit types.
std::uint64_t type_size(std::uint32_t type, int version) {
  switch (type) {
    case 1: case 2: return 1;  // NC_BYTE, NC_CHAR
    case 3: return 2;          // NC_SHORT
    case 4: case 5: return 4;  // NC_INT, NC_FLOAT
    case 6: return 8;          // NC_DOUBLE
    default: break;
  }
  if (version != 5) return 0;
  switch (type) {
    case 7: return 1;           // NC_UBYTE
    case 8: return 2;           // NC_USHORT
    case 9: return 4;           // NC_UINT
    case 10: case 11: return 8; // NC_INT64, NC_UINT64
    default: return 0;
  }
}

class HeaderReader {
 public:
  HeaderReader(const std::string& file, std::uint64_t size, int version)
      : file_(file), in_(file, std::ios::binary), size_(size), version_(version) {
    if (!in_) throw Error(file, "", "cannot open the file");
    in_.seekg(4);
    pos_ = 4;
  }

  std::uint64_t position() const { return pos_; }
  std::uint64_t left() const { return size_ - pos_; }
  std::uint64_t size() const { return size_; }
  int version() const { return version_; }

  [[noreturn]] void fail(const std::string& field, const std::string& what) const { throw Error(file_, field, what); }

  std::uint64_t big_endian(unsigned bytes, const std::string& field) {
    std::array<unsigned char, 8> b{};
    take(b.data(), bytes, field);
    std::uint64_t v = 0;
    for (unsigned i = 0; i < bytes; ++i) v = (v << 8) | b[i];
    return v;
  }
  std::uint32_t u32(const std::string& field) { return static_cast<std::uint32_t>(big_endian(4, field)); }
  // A count, length, dimension index or vsize: 64-bit in CDF-5. Signed in the format:
  // a value with the top bit set is negative, and only the record count may be (STREAMING).
  std::uint64_t count(const std::string& field) {
    const std::uint64_t v = big_endian(version_ == 5 ? 8 : 4, field);
    const std::uint64_t sign = version_ == 5 ? std::uint64_t{1} << 63 : std::uint64_t{1} << 31;
    if (v & sign) fail(field, "holds a negative count (" + std::to_string(v) + " as unsigned): the header is damaged");
    return v;
  }
  std::uint64_t offset(const std::string& field) {
    const std::uint64_t v = big_endian(version_ == 1 ? 4 : 8, field);
    const std::uint64_t sign = version_ == 1 ? std::uint64_t{1} << 31 : std::uint64_t{1} << 63;
    if (v & sign) fail(field, "holds a negative offset: the header is damaged");
    return v;
  }

  std::string name(const std::string& what) {
    const std::uint64_t n = count(what + " name");
    if (n == 0 || n > kMaxName)
      fail(what, "has a name of " + std::to_string(n) + " bytes (netCDF names have 1 to 256)");
    std::string s(static_cast<std::size_t>(n), '\0');
    take(s.data(), n, what + " name");
    // netCDF names are text without control bytes or '/': anything else is damage (and
    // could not be printed in the one-line error that names it).
    for (const char c : s) {
      const auto u = static_cast<unsigned char>(c);
      if (u < 0x20 || u == 0x7F || c == '/') fail(what, "has a name with a control byte or '/': the header is damaged");
    }
    skip(padded(n) - n, what + " name");
    return s;
  }

  void skip(std::uint64_t n, const std::string& field) {
    if (n > left()) ends_before(field);
    in_.seekg(static_cast<std::streamoff>(n), std::ios::cur);
    pos_ += n;
  }

 private:
  void take(void* out, std::uint64_t n, const std::string& field) {
    if (n > left()) ends_before(field);
    in_.read(static_cast<char*>(out), static_cast<std::streamsize>(n));
    if (!in_) fail(field, "cannot be read");
    pos_ += n;
  }
  [[noreturn]] void ends_before(const std::string& field) const {
    fail(field, "the file ends inside its netCDF header (" + std::to_string(size_) + " bytes)");
  }

  std::string file_;
  std::ifstream in_;
  std::uint64_t size_ = 0, pos_ = 0;
  int version_ = 0;
};

// A list's tag and count: ABSENT (two zeros) or the tag and a count of at most what the
// rest of the file could hold at `least` bytes an element.
std::uint64_t list_count(HeaderReader& r, std::uint32_t tag, std::uint64_t least, const std::string& what) {
  const std::uint32_t t = r.u32(what);
  const std::uint64_t n = r.count(what);
  if (t == 0) {
    if (n != 0) r.fail(what, "is absent (tag 0) but counts " + std::to_string(n) + " elements");
    return 0;
  }
  if (t != tag) r.fail(what, "has the tag " + std::to_string(t) + ", expected " + std::to_string(tag));
  if (n > r.left() / least)
    r.fail(what, "counts " + std::to_string(n) + " elements, more than the " + std::to_string(r.left()) +
                     " bytes left in the file could hold");
  return n;
}

void walk_attributes(HeaderReader& r, const std::string& owner, NetcdfHeaderSummary& summary) {
  // An attribute takes at least a name (8 bytes in CDF-1/2), a type and a count.
  const std::uint64_t n = list_count(r, kAttributeTag, 12, owner + " attributes");
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::string name = r.name(owner + " attribute " + std::to_string(i));
    const std::string field = "attribute '" + name + "'";
    const std::uint32_t type = r.u32(field);
    const std::uint64_t size = type_size(type, r.version());
    if (size == 0) r.fail(field, "has the type " + std::to_string(type) + ", which netCDF does not have");
    const std::uint64_t values = r.count(field);
    if (values > r.left() / size)
      r.fail(field, "holds " + std::to_string(values) + " values, more than the " + std::to_string(r.left()) +
                        " bytes left in the file");
    r.skip(padded(values * size), field);
    ++summary.attributes;
  }
}

struct Dimension {
  std::string name;
  std::uint64_t length = 0;  // 0: the record dimension
};

struct Variable {
  std::string name;
  bool record = false;
  std::uint64_t bytes = 0;  // all its data, or one record's slab
  std::uint64_t begin = 0;
};

}  // namespace

NetcdfHeaderSummary check_netcdf_classic_header(const std::string& file) {
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(file, ec);
  if (ec) throw Error(file, "", "cannot read the file's size");
  std::ifstream magic(file, std::ios::binary);
  char m[4] = {};
  magic.read(m, 4);
  if (!magic || m[0] != 'C' || m[1] != 'D' || m[2] != 'F' || (m[3] != 1 && m[3] != 2 && m[3] != 5))
    throw Error(file, "header", "not a netCDF classic file (expected CDF and version 1, 2 or 5)");
  NetcdfHeaderSummary summary;
  summary.version = m[3];
  HeaderReader r(file, size, summary.version);

  // The record count; all ones is STREAMING (netCDF counts the records from the size).
  const std::uint64_t records_raw = r.big_endian(summary.version == 5 ? 8 : 4, "numrecs");
  const bool streaming = records_raw == (summary.version == 5 ? UINT64_MAX : std::uint64_t{0xFFFFFFFF});
  const std::uint64_t records = streaming ? 0 : records_raw;
  if (!streaming && records > size)
    r.fail("numrecs", "counts " + std::to_string(records) + " records in a file of " + std::to_string(size) + " bytes");

  std::vector<Dimension> dims;
  const std::uint64_t ndims = list_count(r, kDimensionTag, 8, "dimensions");
  bool have_record = false;
  for (std::uint64_t i = 0; i < ndims; ++i) {
    Dimension d;
    d.name = r.name("dimension " + std::to_string(i));
    const std::string field = "dimension '" + d.name + "'";
    d.length = r.count(field);
    if (d.length == 0) {
      if (have_record) r.fail(field, "is a second record dimension (netCDF classic files have at most one)");
      have_record = true;
    } else if (d.length > size) {
      // No array of this length fits the file, and readers size their arrays by it.
      r.fail(field, "is " + std::to_string(d.length) + " long, more than the " + std::to_string(size) +
                        " bytes of the file could hold");
    }
    dims.push_back(std::move(d));
  }
  summary.dimensions = ndims;
  walk_attributes(r, "global", summary);

  std::vector<Variable> vars;
  const std::uint64_t nvars = list_count(r, kVariableTag, 16, "variables");
  for (std::uint64_t i = 0; i < nvars; ++i) {
    Variable v;
    v.name = r.name("variable " + std::to_string(i));
    const std::string field = "variable '" + v.name + "'";
    const std::uint64_t rank = r.count(field);
    if (rank > kMaxRank || rank > r.left() / 4)
      r.fail(field, "has " + std::to_string(rank) + " dimensions (netCDF allows 1024, and the file has " +
                        std::to_string(r.left()) + " bytes left)");
    std::uint64_t elements = 1;
    for (std::uint64_t k = 0; k < rank; ++k) {
      const std::uint64_t id = r.count(field);
      if (id >= dims.size())
        r.fail(field, "uses dimension " + std::to_string(id) + " of " + std::to_string(dims.size()));
      const Dimension& d = dims[static_cast<std::size_t>(id)];
      if (d.length == 0) {
        if (k != 0) r.fail(field, "uses the record dimension '" + d.name + "' other than first");
        v.record = true;
        continue;
      }
      if (elements > UINT64_MAX / d.length) r.fail(field, "has more values than 64 bits count");
      elements *= d.length;
    }
    walk_attributes(r, field, summary);
    const std::uint32_t type = r.u32(field);
    const std::uint64_t value_size = type_size(type, summary.version);
    if (value_size == 0) r.fail(field, "has the type " + std::to_string(type) + ", which netCDF does not have");
    r.count(field);  // vsize: redundant (and clipped to 2^32-1 in CDF-1/2); computed below
    v.begin = r.offset(field);
    if (elements > UINT64_MAX / value_size) r.fail(field, "has more bytes than 64 bits count");
    v.bytes = elements * value_size;
    if (!v.record && (v.begin > size || v.bytes > size - v.begin))
      r.fail(field, "holds " + std::to_string(v.bytes) + " bytes at " + std::to_string(v.begin) +
                        ", past the end of the file (" + std::to_string(size) + " bytes)");
    vars.push_back(std::move(v));
  }
  summary.variables = nvars;
  summary.header_bytes = r.position();

  // Data lies after the header; the records after every fixed-size variable. The record
  // size here has no padding (the one case where netCDF pads none is a lone record
  // variable of 1- or 2-byte values), so it is at most the real one: no valid file fails.
  std::uint64_t record_bytes = 0;
  for (const Variable& v : vars) {
    if (v.begin < summary.header_bytes)
      r.fail("variable '" + v.name + "'", "begins at " + std::to_string(v.begin) + ", inside the header (" +
                                              std::to_string(summary.header_bytes) + " bytes)");
    if (v.record) record_bytes += v.bytes;
  }
  if (records > 0)
    for (const Variable& v : vars) {
      if (!v.record) continue;
      const std::uint64_t before_last = records - 1;
      bool fits = v.begin <= size;
      if (fits && record_bytes > 0) fits = before_last <= (size - v.begin) / record_bytes;
      if (fits) fits = v.bytes <= size - v.begin - before_last * record_bytes;
      if (!fits)
        r.fail("variable '" + v.name + "'", "has " + std::to_string(records) + " records of " +
                                                std::to_string(v.bytes) + " bytes from " + std::to_string(v.begin) +
                                                ", past the end of the file (" + std::to_string(size) + " bytes)");
    }
  return summary;
}

}  // namespace volsig::io::detail
