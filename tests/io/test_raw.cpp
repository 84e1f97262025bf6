// SPDX-License-Identifier: MIT
// Headerless raw volumes: both endians, header bytes, exact size checks, chunked reads.
#include <bit>
#include <cstring>

#include "io/formats.hpp"
#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/io.hpp"

namespace volsig::test {
namespace {

template <typename T>
std::vector<unsigned char> encode(const std::vector<T>& values, io::Endian endian,
                                  std::size_t header = 0) {
  std::vector<unsigned char> out(header, 0xAB);
  for (T v : values) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    const bool host_little = std::endian::native == std::endian::little;
    if ((endian == io::Endian::little) != host_little) std::reverse(b, b + sizeof(T));
    out.insert(out.end(), b, b + sizeof(T));
  }
  return out;
}

io::ReadOptions raw_options(Index3 dims, ScalarType type, io::Endian endian,
                            std::uint64_t header = 0) {
  io::ReadOptions o;
  io::RawLayout l;
  l.dims = dims;
  l.type = type;
  l.endian = endian;
  l.spacing = {1, 2, 0.5};
  l.header_bytes = header;
  o.raw = l;
  return o;
}

TEST(RawRead, BothEndiansAndAHeader) {
  TempDir dir;
  std::vector<std::int16_t> v;
  for (int i = 0; i < 4 * 3 * 2; ++i) v.push_back(static_cast<std::int16_t>(i * 1000 - 12000));
  for (const io::Endian e : {io::Endian::little, io::Endian::big}) {
    const fs::path p = dir / (e == io::Endian::little ? "le.dat" : "be.dat");
    write_bytes(p, encode(v, e, 17));
    const Dataset d = io::read(p, raw_options({4, 3, 2}, ScalarType::i16, e, 17));
    EXPECT_EQ(d.grid().dims, (Index3{4, 3, 2}));
    EXPECT_EQ(d.grid().spacing, (Vec3{1, 2, 0.5}));
    EXPECT_EQ(d.steps[0].original_type, ScalarType::i16);
    ASSERT_EQ(d.steps[0].values.size(), v.size());
    for (std::size_t i = 0; i < v.size(); ++i) EXPECT_EQ(d.steps[0].values[i], v[i]);
    EXPECT_EQ(d.steps[0].original.min, -12000);
    EXPECT_EQ(d.steps[0].original.max, 11000);
  }
}

TEST(RawRead, RawOptionWinsOverTheExtension) {
  TempDir dir;
  const std::vector<float> v{1.5f, -2, 3, 4, 5, 6, 7, 8};
  write_bytes(dir / "looks.nrrd", encode(v, io::Endian::big));
  const Dataset d = io::read(dir / "looks.nrrd", raw_options({2, 2, 2}, ScalarType::f32,
                                                              io::Endian::big));
  EXPECT_EQ(d.steps[0].values, v);
}

TEST(RawRead, StreamsAcrossManyChunks) {
  // 3·2^20 doubles = 24 MiB: several 4 MiB chunks, the last one partial.
  TempDir dir;
  const Index3 dims{1024, 1024, 3};
  std::vector<double> v(1024u * 1024u * 3u);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<double>(i % 65521) - 100.0;
  v.back() = 1e6;
  write_bytes(dir / "big.raw", encode(v, io::Endian::big));
  const Dataset d = io::read(dir / "big.raw", raw_options(dims, ScalarType::f64, io::Endian::big));
  ASSERT_EQ(d.steps[0].values.size(), v.size());
  for (std::size_t i = 0; i < v.size(); i += 9973) ASSERT_EQ(d.steps[0].values[i], v[i]);
  EXPECT_EQ(d.steps[0].values.span().back(), 1e6f);
  EXPECT_EQ(d.steps[0].original.max, 1e6);
  EXPECT_EQ(d.steps[0].original.min, -100);
}

// A box of a raw volume read by offset (io::read_grid_box): the values written at those
// nodes, in both byte orders, after a header.
TEST(RawRead, BoxesReadByOffset) {
  TempDir dir;
  const Index3 dims{6, 5, 4};
  std::vector<std::uint16_t> v(6 * 5 * 4);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<std::uint16_t>(40000 - 113 * i);
  for (const io::Endian endian : {io::Endian::little, io::Endian::big}) {
    const fs::path p = dir / "box.raw";
    write_bytes(p, encode(v, endian, 17));
    const auto layout = io::grid_layout(p, raw_options(dims, ScalarType::u16, endian, 17));
    ASSERT_TRUE(layout.has_value());
    EXPECT_EQ(layout->geometry.spacing, (Vec3{1, 2, 0.5}));
    const Index3 lo{1, 2, 1}, hi{5, 4, 4};
    std::vector<float> got(4 * 2 * 3);
    io::read_grid_box(*layout, lo, hi, got);
    std::size_t at = 0;
    for (std::int64_t k = lo[2]; k < hi[2]; ++k)
      for (std::int64_t j = lo[1]; j < hi[1]; ++j)
        for (std::int64_t i = lo[0]; i < hi[0]; ++i)
          EXPECT_EQ(got[at++], float(v[static_cast<std::size_t>(i + 6 * (j + 5 * k))]));
  }
}

TEST(RawBroken, WrongSizeNamesBothNumbers) {
  TempDir dir;
  write_bytes(dir / "short.raw", std::vector<unsigned char>(23, 1));
  write_bytes(dir / "long.raw", std::vector<unsigned char>(25, 1));
  for (const char* name : {"short.raw", "long.raw"}) {
    try {
      io::read(dir / name, raw_options({2, 3, 4}, ScalarType::u8, io::Endian::little));
      FAIL() << name;
    } catch (const Error& e) {
      const std::string w = e.what();
      EXPECT_EQ(e.file(), (dir / name).string());
      EXPECT_EQ(e.field(), "size");
      EXPECT_NE(w.find("24"), std::string::npos) << w;
      EXPECT_NE(w.find(name[0] == 's' ? "23" : "25"), std::string::npos) << w;
    }
  }
}

TEST(RawBroken, BadLayouts) {
  TempDir dir;
  write_bytes(dir / "x.raw", std::vector<unsigned char>(8, 1));
  auto expect_field = [&](const io::ReadOptions& o, const std::string& field) {
    try {
      io::read(dir / "x.raw", o);
      FAIL() << field;
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_EQ(e.file(), (dir / "x.raw").string());
    }
  };
  expect_field(raw_options({2, 0, 4}, ScalarType::u8, io::Endian::little), "dims");
  expect_field(raw_options({-2, 2, 2}, ScalarType::u8, io::Endian::little), "dims");
  expect_field(raw_options({100000, 100000, 100000}, ScalarType::u8, io::Endian::little), "dims");
  auto o = raw_options({2, 2, 2}, ScalarType::u8, io::Endian::little);
  o.raw->spacing = {1, 0, 1};
  expect_field(o, "spacing");
  o.raw->spacing = {1, -1, 1};
  expect_field(o, "spacing");
  o = raw_options({2, 2, 2}, ScalarType::u8, io::Endian::little, ~std::uint64_t{0});
  expect_field(o, "dims");
  write_bytes(dir / "empty.raw", {});
  EXPECT_THROW(io::read(dir / "empty.raw", raw_options({1, 1, 1}, ScalarType::u8,
                                                         io::Endian::little)),
               Error);
  EXPECT_THROW(io::read(dir / "missing.raw", raw_options({1, 1, 1}, ScalarType::u8,
                                                           io::Endian::little)),
               Error);
}

}  // namespace
}  // namespace volsig::test
