// SPDX-License-Identifier: MIT
// NRRD reading and writing against the real Teem tools: fixtures are numbers generated
// by numpy, wrapped into NRRD by `teem-unu make` / `teem-unu save` (every type, both
// endians, raw and gzip, detached headers, space directions), read by volsig and compared
// value by value; files volsig writes are read back by `teem-unu`.
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "io/formats.hpp"
#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/io.hpp"

namespace volsig::test {
namespace {

bool teem_available() {
  static const bool ok = run({"teem-unu", "about"}).exit_code == 0 &&
                         run_python("import numpy").exit_code == 0;
  return ok;
}
#define REQUIRE_TEEM()                                                              \
  do {                                                                              \
    if (!teem_available()) GTEST_SKIP() << "teem-unu or python3 with numpy is absent"; \
  } while (0)

void unu(const std::vector<std::string>& args) {
  std::vector<std::string> argv{"teem-unu"};
  argv.insert(argv.end(), args.begin(), args.end());
  const RunResult r = run(argv);
  ASSERT_EQ(r.exit_code, 0) << "teem-unu " << args[0] << ": " << r.err.substr(0, 300);
}

std::vector<double> read_f64(const fs::path& p) {
  const std::string bytes = read_text(p);
  std::vector<double> v(bytes.size() / sizeof(double));
  std::memcpy(v.data(), bytes.data(), v.size() * sizeof(double));
  return v;
}

// numpy writes `count` values of `dtype` spanning the type's range (little endian) to
// in.raw and the same values as float64 to expected.f64.
std::vector<double> make_values(const TempDir& dir, const std::string& dtype, std::size_t count) {
  const std::string script = R"(
import sys, numpy as np
dt, n, out = np.dtype(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
i = np.arange(n, dtype=np.float64)
if dt.kind == 'f':
    v = (i - n / 3) * 0.37 + np.sin(i) * 1e3
else:
    info = np.iinfo(dt)
    v = np.round(info.min + (i * 7919.0) % (float(info.max) - info.min + 1))
    v[0], v[-1] = info.min, info.max
a = v.astype(dt)
a.astype(dt.newbyteorder('<')).tofile(out + '/in.raw')
a.astype('<f8').tofile(out + '/expected.f64')
)";
  const RunResult r = run_python(script, {dtype, std::to_string(count), dir.path().string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return read_f64(dir / "expected.f64");
}

struct TypeCase {
  std::string numpy, teem;
  ScalarType type;
};
const std::vector<TypeCase> kTypes{
    {"u1", "uchar", ScalarType::u8},   {"i1", "signed char", ScalarType::i8},
    {"u2", "ushort", ScalarType::u16}, {"i2", "short", ScalarType::i16},
    {"u4", "uint", ScalarType::u32},   {"i4", "int", ScalarType::i32},
    {"f4", "float", ScalarType::f32},  {"f8", "double", ScalarType::f64},
};

void expect_values(const Dataset& d, const std::vector<double>& expected) {
  ASSERT_EQ(d.steps.size(), 1u);
  const auto& v = d.steps[0].values;
  ASSERT_EQ(v.size(), expected.size());
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < v.size(); ++i) {
    ASSERT_EQ(v[i], static_cast<float>(expected[i])) << "value " << i;
    lo = std::min(lo, expected[i]);
    hi = std::max(hi, expected[i]);
  }
  EXPECT_EQ(d.steps[0].original.min, lo);
  EXPECT_EQ(d.steps[0].original.max, hi);
}

TEST(NrrdRead, EveryTypeEndianAndEncodingWrittenByTeem) {
  REQUIRE_TEEM();
  for (const TypeCase& t : kTypes) {
    TempDir dir;
    const auto expected = make_values(dir, t.numpy, 5 * 6 * 7);
    unu({"make", "-i", (dir / "in.raw").string(), "-t", t.teem, "-s", "5", "6", "7", "-en",
         "little", "-sp", "0.5", "1", "2", "-o", (dir / "base.nrrd").string()});
    for (const std::string endian : {"little", "big"})
      for (const std::string enc : {"raw", "gzip"})
        for (const std::string ext : {".nrrd", ".nhdr"}) {
          SCOPED_TRACE(t.teem + " " + endian + " " + enc + " " + ext);
          const fs::path f = dir / ("f_" + endian + "_" + enc + ext);
          unu({"save", "-i", (dir / "base.nrrd").string(), "-f", "nrrd", "-e", enc, "-en",
               endian, "-o", f.string()});
          const std::string header = read_text(f).substr(0, 400);
          if (t.teem != "uchar" && t.teem != "signed char") {
            EXPECT_NE(header.find("endian: " + endian), std::string::npos);
          }
          EXPECT_NE(header.find("encoding: " + enc), std::string::npos);
          const Dataset d = io::read(f);
          ASSERT_TRUE(d.structured());
          EXPECT_EQ(d.grid().dims, (Index3{5, 6, 7}));
          EXPECT_EQ(d.grid().spacing, (Vec3{0.5, 1, 2}));
          EXPECT_EQ(d.steps[0].original_type, t.type);
          EXPECT_EQ(d.source, f.string());
          expect_values(d, expected);
        }
  }
}

TEST(NrrdRead, SpaceDirectionsAndOrigin) {
  REQUIRE_TEEM();
  TempDir dir;
  const auto expected = make_values(dir, "i2", 4 * 3 * 2);
  const fs::path f = dir / "s.nrrd";
  unu({"make", "-i", (dir / "in.raw").string(), "-t", "short", "-s", "4", "3", "2", "-spc",
       "RAS", "-orig", "(1,2,3)", "-dirs", "(0.5,0,0) (0,0,2) (0,-1,0)", "-o", f.string()});
  const Dataset d = io::read(f);
  const GridGeometry& g = d.grid();
  EXPECT_EQ(g.spacing, (Vec3{0.5, 2, 1}));
  EXPECT_EQ(g.origin, (Vec3{1, 2, 3}));
  // Columns are the normalised axes: x → (1,0,0), y → (0,0,1), z → (0,-1,0).
  EXPECT_EQ(g.direction, (std::array<double, 9>{1, 0, 0, 0, 0, -1, 0, 1, 0}));
  EXPECT_FALSE(g.axis_aligned());
  expect_values(d, expected);
}

TEST(NrrdRead, AxisMinsGiveTheOrigin) {
  TempDir dir;
  write_text(dir / "m.nrrd",
             "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\naxis mins: 1 2 3\n"
             "spacings: 0.5 0.5 4\nencoding: raw\n\n12345678");
  const Dataset d = io::read(dir / "m.nrrd");
  EXPECT_EQ(d.grid().origin, (Vec3{1, 2, 3}));
  EXPECT_EQ(d.grid().spacing, (Vec3{0.5, 0.5, 4}));
  EXPECT_EQ(d.steps[0].values.span().back(), static_cast<float>('8'));
}

TEST(NrrdRead, RefusesVectorAndFourDimensionalVolumes) {
  REQUIRE_TEEM();
  TempDir dir;
  make_values(dir, "f4", 3 * 4 * 5 * 6);
  const fs::path four = dir / "four.nrrd", vec = dir / "vec.nrrd";
  unu({"make", "-i", (dir / "in.raw").string(), "-t", "float", "-s", "3", "4", "5", "6", "-o",
       four.string()});
  unu({"make", "-i", (dir / "in.raw").string(), "-t", "float", "-s", "3", "20", "6", "-k",
       "3-vector", "space", "space", "-o", vec.string()});
  try {
    io::read(four);
    FAIL() << "a 4-D nrrd was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("expected a 3-D scalar volume, got dimension 4"),
              std::string::npos) << e.what();
    EXPECT_EQ(e.file(), four.string());
  }
  try {
    io::read(vec);
    FAIL() << "a vector nrrd was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "kinds") << e.what();
  }
}

TEST(NrrdWrite, TeemReadsWhatVolsigWrites) {
  REQUIRE_TEEM();
  TempDir dir;
  Dataset d;
  GridGeometry g;
  g.dims = {4, 3, 2};
  g.spacing = {0.25, 1.5, 3};
  g.origin = {-1, 0.5, 7};
  d.geometry = g;
  ScalarField f;
  f.name = "density";
  for (int i = 0; i < 24; ++i) f.values.push_back(static_cast<float>(i) * 0.1f - 1.3f);
  update_stats(f);
  d.steps.push_back(f);
  for (const bool compress : {true, false}) {
    const fs::path out = dir / (compress ? "z.nrrd" : "r.nrrd");
    io::WriteOptions wo;
    wo.compress = compress;
    io::write(d, out, wo);
    const RunResult head = run({"teem-unu", "head", out.string()});
    ASSERT_EQ(head.exit_code, 0) << head.err;
    EXPECT_NE(head.out.find("type: float"), std::string::npos);
    EXPECT_NE(head.out.find("sizes: 4 3 2"), std::string::npos);
    EXPECT_NE(head.out.find(compress ? "encoding: gzip" : "encoding: raw"), std::string::npos);
    EXPECT_NE(head.out.find("space directions: (0.25,0,0) (0,1.5,0) (0,0,3)"), std::string::npos)
        << head.out;
    EXPECT_NE(head.out.find("space origin: (-1,0.5,7)"), std::string::npos) << head.out;
    // Teem decodes our file and re-saves it as plain big-endian raw: bit-identical.
    const fs::path plain = dir / "plain.nhdr";
    unu({"save", "-f", "nrrd", "-e", "raw", "-en", "big", "-i", out.string(), "-o",
         plain.string()});
    const std::string bytes = read_text(dir / "plain.raw");
    ASSERT_EQ(bytes.size(), f.values.size() * 4);
    for (std::size_t i = 0; i < f.values.size(); ++i) {
      std::uint32_t bits = 0;
      for (int b = 0; b < 4; ++b) bits = bits << 8 | static_cast<unsigned char>(bytes[4 * i + b]);
      float v = 0;
      std::memcpy(&v, &bits, 4);
      EXPECT_EQ(v, f.values[i]) << i;
    }
    fs::remove(plain);
    fs::remove(dir / "plain.raw");
    const RunResult mm = run({"teem-unu", "minmax", out.string()});
    EXPECT_NE(mm.out.find("min: -1.2999999523162842"), std::string::npos) << mm.out;
    // And volsig reads its own file back identically.
    const Dataset back = io::read(out);
    EXPECT_EQ(back.steps[0].values, f.values);
    EXPECT_EQ(back.steps[0].name, "density");
    EXPECT_EQ(back.grid().spacing, g.spacing);
    EXPECT_EQ(back.grid().origin, g.origin);
  }
  // No temporary is left beside the outputs.
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) files += e.is_regular_file();
  EXPECT_EQ(files, 2u);
}

TEST(NrrdWrite, RefusesMeshesAndMissingSteps) {
  TempDir dir;
  Dataset mesh;
  TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.tets = {{0, 1, 2, 3}};
  mesh.geometry = m;
  mesh.steps.push_back(ScalarField{"s", {1, 2, 3, 4}});
  EXPECT_THROW(io::write(mesh, dir / "m.nrrd"), Error);
  io::WriteOptions wo;
  wo.step = 3;
  Dataset grid;
  grid.geometry = GridGeometry{{1, 1, 1}};
  grid.steps.push_back(ScalarField{"s", {1}});
  EXPECT_THROW(io::write(grid, dir / "g.nrrd", wo), Error);
  EXPECT_FALSE(fs::exists(dir / "m.nrrd"));
}

// Broken headers: each is a volsig::Error naming the file and the field; never a crash.
struct Broken {
  std::string name, text, field;
};

TEST(NrrdBroken, EveryBadHeaderNamesFileAndField) {
  TempDir dir;
  const std::string ok_head = "NRRD0004\ntype: uchar\ndimension: 3\n";
  const std::vector<Broken> cases{
      {"sizes2.nrrd", ok_head + "sizes: 5 6\nencoding: raw\n\n" + std::string(30, 'x'), "sizes"},
      {"type.nrrd", "NRRD0004\ntype: quaternion\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n12345678",
       "type"},
      {"negsp.nrrd", ok_head + "sizes: 2 2 2\nspacings: 1 -2 1\nencoding: raw\n\n12345678",
       "spacings"},
      {"zerosp.nrrd", ok_head + "sizes: 2 2 2\nspacings: 1 0 1\nencoding: raw\n\n12345678",
       "spacings"},
      {"huge.nrrd", ok_head + "sizes: 100000 100000 100000\nencoding: raw\n\n12345678", "sizes"},
      {"trunc.nrrd", ok_head + "sizes: 4 4 4\nencoding: raw\n\n1234567", "data"},
      {"gzbad.nrrd", ok_head + "sizes: 4 4 4\nencoding: gzip\n\nnot gzip at all", "data"},
      {"garbage.nrrd", "\x89PNG\r\n garbage bytes", "magic"},
      {"zerosize.nrrd", ok_head + "sizes: 4 0 4\nencoding: raw\n\n", "sizes"},
      {"encoding.nrrd", ok_head + "sizes: 2 2 2\nencoding: bogus\n\n12345678", "encoding"},
      {"dirs.nrrd", ok_head + "sizes: 2 2 2\nspace: RAS\nspace directions: (1,0,0) (0,1)\n"
                    "encoding: raw\n\n12345678", "space directions"},
      {"noendian.nrrd", "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n",
       "endian"},
      {"nodata.nhdr", ok_head + "sizes: 2 2 2\nencoding: raw\ndata file: missing.raw\n", "data"},
  };
  for (const Broken& b : cases) {
    SCOPED_TRACE(b.name);
    const fs::path p = dir / b.name;
    write_text(p, b.text);
    try {
      io::read(p);
      FAIL() << "accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.file(), p.string()) << e.what();
      EXPECT_EQ(e.field(), b.field) << e.what();
      EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos);
    }
  }
}

TEST(NrrdBroken, HugeHeaderRefusedBeforeTeemAllocates) {
  // 100000³ bytes would be 10¹⁵: only the header pass may have run.
  TempDir dir;
  const fs::path p = dir / "huge.nhdr";
  write_text(dir / "huge.raw", "x");
  write_text(p, "NRRD0004\ntype: double\ndimension: 3\nsizes: 100000 100000 100000\nendian: little\n"
                "encoding: raw\ndata file: huge.raw\n");
  try {
    io::detail::read_nrrd(p, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("refused before allocating"), std::string::npos)
        << e.what();
  }
  io::ReadOptions small;
  small.max_samples = 7;
  EXPECT_THROW(io::read(p, small), Error);
}

TEST(NrrdBroken, TruncatedOrOneByteDroppedAtEveryOffset) {
  // Every prefix, and every copy with one byte dropped, of a small gzip and a raw file: either
  // it still reads or it is a volsig::Error; nothing else escapes (and ASan stays quiet).
  TempDir dir;
  Dataset d;
  d.geometry = GridGeometry{{3, 2, 2}};
  d.steps.push_back(ScalarField{"v", {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}});
  for (const bool compress : {true, false}) {
    io::WriteOptions wo;
    wo.compress = compress;
    io::write(d, dir / "ok.nrrd", wo);
    const std::string bytes = read_text(dir / "ok.nrrd");
    for (std::size_t len = 0; len <= bytes.size(); ++len) {
      std::string variant = bytes.substr(0, len);
      if (len < bytes.size()) variant += bytes.substr(len + 1);  // also: one byte dropped
      for (const std::string& v : {bytes.substr(0, len), variant}) {
        write_text(dir / "t.nrrd", v);
        try {
          io::read(dir / "t.nrrd");
        } catch (const Error& e) {
          EXPECT_EQ(e.file(), (dir / "t.nrrd").string());
        }
      }
    }
  }
}

TEST(NrrdSharedData, ToothMatchesManifest) {
  VOLSIG_REQUIRE_SHARED_DATA();
  const Dataset d = io::read(shared_data() / "tooth" / "tooth.nrrd");
  EXPECT_EQ(d.grid().dims, (Index3{103, 94, 161}));
  EXPECT_EQ(d.grid().spacing, (Vec3{1, 1, 1}));
  EXPECT_EQ(d.steps[0].original_type, ScalarType::u8);
  EXPECT_EQ(d.steps[0].original.min, 0);
  EXPECT_EQ(d.steps[0].original.max, 255);
  EXPECT_NEAR(d.steps[0].original.mean, 103.2, 0.05);
}

TEST(NrrdSharedData, HeadsqDetachedSliceListMatchesManifest) {
  VOLSIG_REQUIRE_SHARED_DATA();
  const Dataset d = io::read(shared_data() / "headsq" / "quarter.nhdr");
  EXPECT_EQ(d.grid().dims, (Index3{64, 64, 93}));
  EXPECT_EQ(d.grid().spacing, (Vec3{3.2, 3.2, 1.5}));
  EXPECT_EQ(d.steps[0].original_type, ScalarType::i16);
  EXPECT_EQ(d.steps[0].original.min, 0);
  EXPECT_EQ(d.steps[0].original.max, 3926);
  EXPECT_NEAR(d.steps[0].original.mean, 507.7, 0.05);
  // Slice 1 of the series is quarter.1: compare its first values to the raw bytes.
  const std::string slice = read_text(shared_data() / "headsq" / "quarter.1");
  ASSERT_EQ(slice.size(), 64u * 64u * 2u);
  for (std::size_t i = 0; i < 64 * 64; ++i) {
    const auto lo = static_cast<unsigned char>(slice[2 * i]),
               hi = static_cast<unsigned char>(slice[2 * i + 1]);
    ASSERT_EQ(d.steps[0].values[i], static_cast<float>(static_cast<std::int16_t>(lo | hi << 8)));
  }
}

}  // namespace
}  // namespace volsig::test
