// SPDX-License-Identifier: MIT
// The netCDF classic header walk before the Exodus library (docs/FORMATS.md, "Exodus II
// headers"). The files are written by the netCDF library itself in its three classic
// variants: each must pass with the counts it was made with, and each damaged count,
// length or offset must be refused naming its field.
#include <gtest/gtest.h>
#include <netcdf.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "io/vtk/netcdf_header_check.hpp"
#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/io.hpp"

namespace volsig::test {
namespace {

namespace fs = std::filesystem;
using io::detail::check_netcdf_classic_header;

void ok(int status) { ASSERT_EQ(status, NC_NOERR) << nc_strerror(status); }

// 3 dimensions (a record one), 2 global attributes, 4 variables (2 record ones, one with
// an attribute); 3 records. `fill`: NC_NOFILL leaves `late` unwritten.
void write_file(const fs::path& path, int format, int fill = NC_FILL) {
  int nc = 0, old = 0;
  ok(nc_create(path.c_str(), NC_CLOBBER | format, &nc));
  ok(nc_set_fill(nc, fill, &old));
  int time = 0, n = 0, m = 0;
  ok(nc_def_dim(nc, "time", NC_UNLIMITED, &time));
  ok(nc_def_dim(nc, "n", 7, &n));
  ok(nc_def_dim(nc, "m", 3, &m));
  ok(nc_put_att_text(nc, NC_GLOBAL, "title", 5, "tests"));
  const double version[2] = {8.1, 2.0};
  ok(nc_put_att_double(nc, NC_GLOBAL, "version", NC_DOUBLE, 2, version));
  int x = 0, y = 0, t = 0, v = 0;
  const int xy[2] = {n, m};
  ok(nc_def_var(nc, "coords", NC_DOUBLE, 2, xy, &x));
  ok(nc_put_att_text(nc, x, "units", 1, "m"));
  ok(nc_def_var(nc, "late", NC_INT, 1, &n, &y));
  ok(nc_def_var(nc, "times", NC_FLOAT, 1, &time, &t));
  const int tn[2] = {time, n};
  ok(nc_def_var(nc, "values", NC_SHORT, 2, tn, &v));
  ok(nc_enddef(nc));
  std::vector<double> coords(21, 1.5);
  ok(nc_put_var_double(nc, x, coords.data()));
  if (fill == NC_FILL) {
    const int late[7] = {1, 2, 3, 4, 5, 6, 7};
    ok(nc_put_var_int(nc, y, late));
  }
  for (std::size_t r = 0; r < 3; ++r) {
    const std::size_t at[2] = {r, 0}, one[2] = {1, 7};
    const float tv = static_cast<float>(r);
    ok(nc_put_var1_float(nc, t, at, &tv));
    const short s[7] = {1, 2, 3, 4, 5, 6, 7};
    ok(nc_put_vara_short(nc, v, at, one, s));
  }
  ok(nc_close(nc));
}

// A lone record variable of bytes: the one layout netCDF stores without padding.
void write_lone_byte_records(const fs::path& path) {
  int nc = 0, time = 0, b = 0;
  ok(nc_create(path.c_str(), NC_CLOBBER, &nc));
  ok(nc_def_dim(nc, "time", NC_UNLIMITED, &time));
  ok(nc_def_var(nc, "flags", NC_BYTE, 1, &time, &b));
  ok(nc_enddef(nc));
  for (std::size_t r = 0; r < 5; ++r) {
    const signed char value = static_cast<signed char>(r);
    ok(nc_put_var1_schar(nc, b, &r, &value));
  }
  ok(nc_close(nc));
}

std::vector<char> bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void write_bytes(const fs::path& p, const std::vector<char>& b) {
  std::ofstream(p, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
}

// Where the field after the name `name` (its 32-bit length and padded string) begins.
std::size_t after_name(const std::vector<char>& b, const std::string& name) {
  std::string encoded(4, '\0');
  encoded[3] = static_cast<char>(name.size());
  encoded += name;
  const auto at = std::search(b.begin(), b.end(), encoded.begin(), encoded.end());
  EXPECT_NE(at, b.end()) << name;
  const std::size_t start = static_cast<std::size_t>(at - b.begin()) + 4;
  return start + ((name.size() + 3) / 4) * 4;
}

void put_be32(std::vector<char>& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<char>((v >> (24 - 8 * i)) & 0xFF);
}

std::string error_of(const fs::path& p) {
  try {
    check_netcdf_classic_header(p.string());
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

TEST(NetcdfHeader, EveryClassicVariantTheLibraryWritesPassesWithItsCounts) {
  TempDir dir;
  const std::pair<int, int> formats[] = {{0, 1}, {NC_64BIT_OFFSET, 2}, {NC_64BIT_DATA, 5}};
  for (const auto& [format, version] : formats) {
    for (const int fill : {NC_FILL, NC_NOFILL}) {
      SCOPED_TRACE("CDF-" + std::to_string(version) + (fill == NC_FILL ? " fill" : " nofill"));
      const fs::path p = dir.path() / "f.nc";
      write_file(p, format, fill);
      const auto s = check_netcdf_classic_header(p.string());
      EXPECT_EQ(s.version, version);
      EXPECT_EQ(s.dimensions, 3u);
      EXPECT_EQ(s.attributes, 3u);  // title, version, coords:units
      EXPECT_EQ(s.variables, 4u);
      EXPECT_GT(s.header_bytes, 0u);
      EXPECT_LT(s.header_bytes, fs::file_size(p));
    }
  }
  const fs::path lone = dir.path() / "lone.nc";
  write_lone_byte_records(lone);
  EXPECT_EQ(error_of(lone), "");
}

TEST(NetcdfHeader, DamagedCountsLengthsAndOffsetsAreRefusedNamingTheirField) {
  TempDir dir;
  const fs::path good = dir.path() / "good.nc";
  write_file(good, NC_64BIT_OFFSET);
  const std::vector<char> base = bytes_of(good);
  const fs::path bad = dir.path() / "bad.nc";
  const auto refused = [&](std::vector<char> b, const std::string& field, const std::string& what) {
    write_bytes(bad, b);
    const std::string e = error_of(bad);
    EXPECT_NE(e.find(field), std::string::npos) << e;
    EXPECT_NE(e.find(what), std::string::npos) << e;
  };
  {  // an attribute with 2^31 - 16 values (what made netCDF allocate 1.3 GB)
    auto b = base;
    put_be32(b, after_name(b, "title") + 4, 0x7FFFFFF0u);
    refused(b, "attribute 'title'", "bytes left in the file");
  }
  {  // a dimension longer than the file
    auto b = base;
    put_be32(b, after_name(b, "m"), 1'000'000'000u);
    refused(b, "dimension 'm'", "more than the");
  }
  {  // a second record dimension
    auto b = base;
    put_be32(b, after_name(b, "m"), 0);
    refused(b, "dimension 'm'", "second record dimension");
  }
  {  // a name with a control byte
    auto b = base;
    b[after_name(b, "title") - 4] = '\n';
    refused(b, "global attribute 0", "control byte");
  }
  {  // a type netCDF does not have
    auto b = base;
    put_be32(b, after_name(b, "title"), 99);
    refused(b, "attribute 'title'", "type 99");
  }
  {  // a variable's data past the end: "late" has rank 1, no attributes, then type, vsize, begin (64-bit)
    auto b = base;
    const std::size_t begin = after_name(b, "late") + 4 + 4 + 8 + 4 + 4;
    put_be32(b, begin, 0);
    put_be32(b, begin + 4, static_cast<std::uint32_t>(base.size() - 8));
    refused(b, "variable 'late'", "past the end of the file");
  }
  {  // more records than the file holds
    auto b = base;
    put_be32(b, 4, 100);
    refused(b, "variable 'times'", "records");
  }
  {  // a list count past the file
    auto b = base;
    put_be32(b, 12, 0x00FFFFFFu);
    refused(b, "dimensions", "more than the");
  }
  // Cut anywhere inside the header: an error, never a pass.
  const auto header = check_netcdf_classic_header(good.string()).header_bytes;
  for (std::size_t cut = 4; cut < header; cut += 3) {
    const std::vector<char> b(base.begin(), base.begin() + static_cast<std::ptrdiff_t>(cut));
    write_bytes(bad, b);
    EXPECT_NE(error_of(bad), "") << "cut at " << cut;
  }
}

TEST(NetcdfHeader, ExodusReadsRefuseADamagedHeaderBeforeTheLibraryOpensIt) {
  TempDir dir;
  const fs::path good = dir.path() / "good.nc";
  write_file(good, NC_64BIT_OFFSET);
  auto b = bytes_of(good);
  put_be32(b, after_name(b, "title") + 4, 0x7FFFFFF0u);
  const fs::path bad = dir.path() / "bad.exo";
  write_bytes(bad, b);
  try {
    io::read(bad);
    FAIL() << "read a damaged header";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), bad.string());
    EXPECT_EQ(e.field(), "attribute 'title'");
  }
}

}  // namespace
}  // namespace volsig::test
