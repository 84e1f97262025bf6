// SPDX-License-Identifier: MIT
// The NRRD data volsig reads itself (raw and gzip, attached or in one detached file,
// with line and byte skips): every layout gives Teem's own values (nrrdLoad, then
// nrrdConvert to float), and a damaged gzip stream is one Error naming the data.
#include <teem/nrrd.h>
#include <zlib.h>

#include <bit>
#include <cstring>
#include <limits>
#include <memory>
#include <tuple>

#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/io.hpp"

namespace volsig::test {
namespace {

// Teem's reading of a file, as floats.
std::vector<float> teem_floats(const fs::path& p) {
  Nrrd* in = nrrdNew();
  Nrrd* out = nrrdNew();
  std::vector<float> v;
  if (nrrdLoad(in, p.string().c_str(), nullptr) == 0 && nrrdConvert(out, in, nrrdTypeFloat) == 0) {
    const auto* f = static_cast<const float*>(out->data);
    v.assign(f, f + nrrdElementNumber(out));
  } else {
    char* err = biffGetDone(NRRD);
    ADD_FAILURE() << "Teem cannot read " << p << ": " << (err ? err : "");
    std::free(err);
  }
  nrrdNuke(in);
  nrrdNuke(out);
  return v;
}

template <typename T>
std::string bytes_of(const std::vector<T>& v, bool big_endian) {
  std::string s(v.size() * sizeof(T), '\0');
  std::memcpy(s.data(), v.data(), s.size());
  if (big_endian != (std::endian::native == std::endian::big))
    for (std::size_t i = 0; i < v.size(); ++i)
      std::reverse(s.begin() + static_cast<std::ptrdiff_t>(i * sizeof(T)),
                   s.begin() + static_cast<std::ptrdiff_t>((i + 1) * sizeof(T)));
  return s;
}

std::string gzip(const std::string& raw) {
  z_stream z{};
  deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);  // 15 + 16: a gzip wrapper
  std::string out(deflateBound(&z, raw.size()), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(raw.data()));
  z.avail_in = static_cast<uInt>(raw.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

struct Layout {
  std::string name, header;  // the header's text, up to (not including) its blank line
  std::string data_file;      // empty: attached
  std::string data;           // the data file's bytes (or what follows the blank line)
};

// Raw data in a detached file: plain, after line and byte skips, and at the file's end
// ("byte skip: -1"); `floats` little-endian, `shorts` big-endian.
std::vector<Layout> detached_raw_layouts(const std::string& head, const std::string& floats,
                                         const std::string& shorts) {
  return {
      {"detached.nhdr", head + "type: float\nencoding: raw\nendian: little\ndata file: detached.raw\n",
       "detached.raw", floats},
      {"skips.nhdr", head + "type: short\nencoding: raw\nendian: big\nline skip: 2\nbyte skip: 5\ndata file: skips.raw\n",
       "skips.raw", "first line\nsecond\n12345" + shorts},
      {"tail.nhdr", head + "type: float\nencoding: raw\nendian: little\nbyte skip: -1\ndata file: tail.raw\n",
       "tail.raw", std::string(37, '#') + floats},
  };
}

TEST(NrrdData, EveryLayoutReadsAsTeemReadsIt) {
  TempDir dir;
  std::vector<float> f(4 * 3 * 2);
  for (std::size_t i = 0; i < f.size(); ++i) f[i] = 0.25f * static_cast<float>(i) - 2.0f;
  std::vector<std::int16_t> s(f.size());
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = static_cast<std::int16_t>(1000 - 97 * static_cast<int>(i));
  std::vector<double> d(f.begin(), f.end());
  const std::string head = "NRRD0004\ndimension: 3\nsizes: 4 3 2\n";
  std::vector<Layout> layouts{
      {"raw_le_float.nrrd", head + "type: float\nencoding: raw\nendian: little\n", "", bytes_of(f, false)},
      {"raw_be_short.nrrd", head + "type: short\nencoding: raw\nendian: big\n", "", bytes_of(s, true)},
      {"gzip_float.nrrd", head + "type: float\nencoding: gzip\nendian: little\n", "", gzip(bytes_of(f, false))},
      {"gzip_be_double.nrrd", head + "type: double\nencoding: gz\nendian: big\n", "", gzip(bytes_of(d, true))},
      {"crlf.nrrd", "NRRD0004\r\ndimension: 3\r\nsizes: 4 3 2\r\ntype: short\r\nencoding: raw\r\nendian: little\r\n",
       "", bytes_of(s, false)},
      {"detached_gz.nhdr", head + "type: short\nencoding: gzip\nendian: little\ndata file: sub/detached_gz.raw.gz\n",
       "sub/detached_gz.raw.gz", gzip(bytes_of(s, false))},
      {"gzip_line_skip.nhdr", head + "type: float\nencoding: gzip\nendian: little\nline skip: 1\ndata file: gls.gz\n",
       "gls.gz", "a text line\n" + gzip(bytes_of(f, false))},
  };
  for (Layout& l : detached_raw_layouts(head, bytes_of(f, false), bytes_of(s, true))) layouts.push_back(std::move(l));
  for (const Layout& l : layouts) {
    SCOPED_TRACE(l.name);
    const fs::path header = dir / l.name;
    const bool crlf = l.header.find('\r') != std::string::npos;
    if (l.data_file.empty()) {
      write_text(header, l.header + (crlf ? "\r\n" : "\n") + l.data);
    } else {
      write_text(header, l.header + "\n");
      fs::create_directories((dir / l.data_file).parent_path());
      write_text(dir / l.data_file, l.data);
    }
    const std::vector<float> expected = teem_floats(header);
    ASSERT_EQ(expected.size(), f.size());
    const Dataset got = io::read(header);
    ASSERT_EQ(got.steps.front().values.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i)
      EXPECT_EQ(got.steps.front().values[i], expected[i]) << "sample " << i;
  }
}

// Floats read straight into the field over several 4 MiB chunks (raw and gzip, the
// file's byte order and the other): Teem's values, and both ranges counted once, with a
// NaN and an infinity left out of them.
TEST(NrrdData, FloatsOverManyChunksReadAsTeemReadsThemWithTheirRanges) {
  TempDir tmp;
  const std::size_t n = 150 * 100 * 100;  // 6 MB of floats: two chunks and a part
  std::vector<float> f(n);
  for (std::size_t i = 0; i < n; ++i) f[i] = static_cast<float>(i % 1001) * 0.5f - 100.0f;
  f[12345] = std::numeric_limits<float>::quiet_NaN();
  f[n - 7] = std::numeric_limits<float>::infinity();
  const std::string head = "NRRD0004\ndimension: 3\nsizes: 100 100 150\ntype: float\n";
  const struct {
    std::string name, header, data;
  } files[] = {
      {"le.nrrd", head + "encoding: raw\nendian: little\n\n", bytes_of(f, false)},
      {"be.nrrd", head + "encoding: raw\nendian: big\n\n", bytes_of(f, true)},
      {"gz.nrrd", head + "encoding: gzip\nendian: little\n\n", gzip(bytes_of(f, false))},
  };
  for (const auto& file : files) {
    SCOPED_TRACE(file.name);
    const fs::path p = tmp / file.name;
    write_text(p, file.header + file.data);
    const std::vector<float> expected = teem_floats(p);
    const Dataset got = io::read(p);
    const ScalarField& field = got.steps.front();
    ASSERT_EQ(field.values.size(), n);
    ASSERT_EQ(std::memcmp(field.values.data(), expected.data(), n * sizeof(float)), 0);
    for (const ScalarStats* s : {&field.stats, &field.original}) {
      EXPECT_EQ(s->min, -100.0);
      EXPECT_EQ(s->max, 400.0);  // 1000 · 0.5 − 100
      EXPECT_EQ(s->finite, n - 2);
      EXPECT_EQ(s->nonfinite, 2u);
    }
  }
}

// Boxes read by offset (io::read_grid_box, the distributed reads): every raw layout gives
// Teem's values of the box, for boxes whole in x and y, whole in x, and neither; encoded
// data has no box layout (it is decoded whole).
TEST(NrrdData, BoxesOfEveryRawLayoutAreTeemsValuesOfTheBox) {
  TempDir dir;
  const Index3 n{7, 5, 4};
  const std::size_t count = 7 * 5 * 4;
  std::vector<float> f(count);
  for (std::size_t i = 0; i < count; ++i) f[i] = 0.25f * static_cast<float>(i) - 9.0f;
  std::vector<std::int16_t> s(count);
  for (std::size_t i = 0; i < count; ++i) s[i] = static_cast<std::int16_t>(3000 - 61 * static_cast<int>(i));
  std::vector<double> d(f.begin(), f.end());
  std::vector<std::uint8_t> u(count);
  for (std::size_t i = 0; i < count; ++i) u[i] = static_cast<std::uint8_t>((i * 37) % 251);
  const std::string head = "NRRD0004\ndimension: 3\nsizes: 7 5 4\n";
  std::vector<Layout> layouts{
      {"le_float.nrrd", head + "type: float\nencoding: raw\nendian: little\n", "", bytes_of(f, false)},
      {"be_float.nrrd", head + "type: float\nencoding: raw\nendian: big\n", "", bytes_of(f, true)},
      {"be_short.nrrd", head + "type: short\nencoding: raw\nendian: big\n", "", bytes_of(s, true)},
      {"be_double.nrrd", head + "type: double\nencoding: raw\nendian: big\n", "", bytes_of(d, true)},
      {"uchar.nrrd", head + "type: uchar\nencoding: raw\n", "", bytes_of(u, false)},
  };
  for (Layout& l : detached_raw_layouts(head, bytes_of(f, false), bytes_of(s, true))) layouts.push_back(std::move(l));
  const std::vector<std::pair<Index3, Index3>> boxes{
      {{0, 0, 0}, {7, 5, 4}}, {{0, 0, 1}, {7, 5, 3}}, {{0, 1, 0}, {7, 4, 4}},
      {{2, 1, 1}, {5, 3, 4}}, {{6, 4, 3}, {7, 5, 4}}, {{0, 2, 2}, {1, 5, 3}}};
  for (const Layout& l : layouts) {
    SCOPED_TRACE(l.name);
    const fs::path header = dir / l.name;
    if (l.data_file.empty()) {
      write_text(header, l.header + "\n" + l.data);
    } else {
      write_text(header, l.header + "\n");
      write_text(dir / l.data_file, l.data);
    }
    const std::vector<float> all = teem_floats(header);
    ASSERT_EQ(all.size(), count);
    const auto layout = io::grid_layout(header);
    ASSERT_TRUE(layout.has_value());
    EXPECT_EQ(layout->geometry.dims, n);
    for (const auto& [lo, hi] : boxes) {
      std::vector<float> got(static_cast<std::size_t>((hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2])));
      io::read_grid_box(*layout, lo, hi, got);
      std::size_t at = 0;
      for (std::int64_t k = lo[2]; k < hi[2]; ++k)
        for (std::int64_t j = lo[1]; j < hi[1]; ++j)
          for (std::int64_t i = lo[0]; i < hi[0]; ++i, ++at)
            ASSERT_EQ(got[at], all[static_cast<std::size_t>(i + 7 * (j + 5 * k))])
                << "box from " << lo[0] << "," << lo[1] << "," << lo[2] << ": node " << i << "," << j << "," << k;
    }
  }
  // Encoded data has no layout to read by offset.
  write_text(dir / "gz.nrrd", head + "type: float\nencoding: gzip\nendian: little\n\n" + gzip(bytes_of(f, false)));
  EXPECT_FALSE(io::grid_layout(dir / "gz.nrrd").has_value());
  // A box outside the grid, and data cut after the header was read, are Errors naming the file.
  const auto layout = io::grid_layout(dir / "le_float.nrrd");
  std::vector<float> one(1);
  EXPECT_THROW(io::read_grid_box(*layout, {7, 0, 0}, {8, 1, 1}, one), Error);
  write_text(dir / "le_float.nrrd", head + "type: float\nencoding: raw\nendian: little\n\n" + bytes_of(f, false).substr(0, 100));
  std::vector<float> whole(count);
  try {
    io::read_grid_box(*layout, {0, 0, 0}, n, whole);
    ADD_FAILURE() << "a cut file read";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), (dir / "le_float.nrrd").string());
    EXPECT_EQ(e.field(), "data");
  }
}

TEST(NrrdData, DamagedGzipIsOneErrorNamingTheData) {
  TempDir dir;
  std::vector<float> f(1000);
  for (std::size_t i = 0; i < f.size(); ++i) f[i] = static_cast<float>(i % 17);
  const std::string good = gzip(bytes_of(f, false));
  const std::string head = "NRRD0004\ndimension: 3\nsizes: 10 10 10\ntype: float\nencoding: gzip\nendian: little\n\n";
  std::string flipped = good;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x55);
  // (volsig's own messages: Teem's would say other things.)
  for (const auto& [name, data, says] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"cut.nrrd", good.substr(0, good.size() / 2), "expected 4000"},
           {"flipped.nrrd", flipped, "gzip"},
           {"plain.nrrd", bytes_of(f, false), "not gzip-compressed"}}) {
    SCOPED_TRACE(name);
    write_text(dir / name, head + data);
    try {
      io::read(dir / name);
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), "data") << e.what();
      EXPECT_EQ(e.file(), (dir / name).string()) << e.what();
      EXPECT_NE(e.detail().find(says), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace volsig::test
