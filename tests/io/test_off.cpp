// SPDX-License-Identifier: MIT
// The tetrahedral .off format ("npoints ntets", points "x y z s", tets "i j k l",
// 0-based): round trips, strict parse errors with line numbers, sizes refused up front.
#include <cmath>
#include <limits>

#include "io/formats.hpp"
#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/io.hpp"

namespace volsig::test {
namespace {

const std::string kTwoTets =
    "5 2\n"
    "0 0 0 1.5\n"
    "1 0 0 2\n"
    "0 1 0 -3.25\n"
    "0 0 1 4\n"
    "1 1 1 1e-3\n"
    "0 1 2 3\n"
    "1 2 3 4\n";

TEST(OffRead, ParsesTheLayout) {
  TempDir dir;
  write_text(dir / "m.off", kTwoTets);
  const Dataset d = io::read(dir / "m.off");
  ASSERT_FALSE(d.structured());
  ASSERT_EQ(d.mesh().points.size(), 5u);
  ASSERT_EQ(d.mesh().tets.size(), 2u);
  EXPECT_EQ(d.mesh().points[4], (Vec3{1, 1, 1}));
  EXPECT_EQ(d.mesh().tets[1], (Tet{1, 2, 3, 4}));
  EXPECT_EQ(d.steps[0].values, (std::vector<float>{1.5f, 2, -3.25f, 4, 1e-3f}));
  EXPECT_EQ(d.steps[0].original.min, -3.25);
  EXPECT_EQ(d.steps[0].original.max, 4);
}

TEST(OffRead, AcceptsBlankLinesCrLfAndUpperCaseExtension) {
  TempDir dir;
  std::string crlf;
  for (char c : "\n" + kTwoTets + "\n\n") {
    if (c == '\0') break;
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  write_text(dir / "M.OFF", crlf);
  const Dataset d = io::read(dir / "M.OFF");
  EXPECT_EQ(d.mesh().tets.size(), 2u);
}

TEST(OffRead, AcceptsAnOffOrToffKeywordLine) {
  TempDir dir;
  for (const std::string kw : {"OFF", "TOFF"}) {
    write_text(dir / "k", kw + "\n" + kTwoTets);  // no extension: sniffed by the keyword
    const Dataset d = io::read(dir / "k");
    EXPECT_EQ(d.mesh().tets.size(), 2u);
    EXPECT_EQ(d.steps[0].values[2], -3.25f);
  }
}

TEST(OffRoundTrip, MeshKeepsEveryBit) {
  TempDir dir;
  Dataset d;
  TetMesh m;
  m.points = {{0.1, 1e-300, -7}, {1.0 / 3.0, 0, 0}, {0, std::nextafter(1.0, 2.0), 0}, {0, 0, 1}};
  m.tets = {{3, 2, 1, 0}};
  d.geometry = m;
  ScalarField f;
  f.values = {0.1f, 1.0f / 3.0f, -std::numeric_limits<float>::denorm_min(), 3.4e38f};
  d.steps.push_back(f);
  io::write(d, dir / "m.off");
  const Dataset back = io::read(dir / "m.off");
  EXPECT_EQ(back.mesh().points, m.points);
  EXPECT_EQ(back.mesh().tets, m.tets);
  EXPECT_EQ(back.steps[0].values, f.values);
}

TEST(OffRoundTrip, GridIsTetrahedralised) {
  TempDir dir;
  Dataset d;
  GridGeometry g;
  g.dims = {3, 2, 2};
  g.spacing = {0.5, 1, 2};
  g.origin = {1, 0, 0};
  d.geometry = g;
  ScalarField f;
  for (int i = 0; i < 12; ++i) f.values.push_back(static_cast<float>(i * i));
  d.steps.push_back(f);
  io::write(d, dir / "g.off");
  const Dataset back = io::read(dir / "g.off");
  const TetMesh expected = grid_to_tets(g);
  EXPECT_EQ(back.mesh().tets.size(), 2u * 5u);  // 2 hexes, 5 tets each
  EXPECT_EQ(back.mesh().points, expected.points);
  EXPECT_EQ(back.mesh().tets, expected.tets);
  EXPECT_EQ(back.steps[0].values, f.values);
}

struct Bad {
  std::string text, field, message;
};

TEST(OffBroken, ErrorsNameTheLine) {
  TempDir dir;
  const std::vector<Bad> cases{
      {"5 2\n0 0 0 1\n1 0 0 2\n0 1 0 3\n0 0 1 4\n1 1 1 5\n0 1 2 3\n1 2 3\n", "line 8",
       "expected 4 point indices, got 3"},
      {"5 2\n0 0 0 1\n1 0 0 2\n0 1 0 3\n0 0 1 4\n1 1 1 5\n0 1 2 3\n1 2 3 99\n", "line 8",
       "tetrahedron 1 indexes point 99, only 5 points"},
      {"4 1\n0 0 0 1\n1 0 0\n0 1 0 3\n0 0 1 4\n0 1 2 3\n", "line 3", "expected 4 numbers"},
      {"4 1\n0 0 0 1\n1 0 zero 2\n0 1 0 3\n0 0 1 4\n0 1 2 3\n", "line 3", "expected a number"},
      {"4 1\n0 0 \x1b[31m 1\n1 0 0 2\n0 1 0 3\n0 0 1 4\n0 1 2 3\n", "line 2",
       "expected a number, got \"?[31m\""},
      {"4 1\n0 0 0 1\n1 0 nan 2\n0 1 0 3\n0 0 1 4\n0 1 2 3\n", "line 3", "non-finite"},
      {"4 1\n0 0 0 1\n1 0 0 2\n0 1 0 3\n0 0 1 4\n0 1 -2 3\n", "line 6", "non-negative integer"},
      {"4 1\n0 0 0 1\n1 0 0 2\n0 1 0 3\n0 0 1 4\n0 1 2 3\n7\n", "line 7", "after the last"},
      {"4 2\n0 0 0 1\n1 0 0 2\n0 1 0 3\n0 0 1 4\n0 1 2 3\n", "tetrahedra", "ended after 1 of 2"},
      {"4 1\n0.0000 0 0 1.0000\n1.0000 0 0 2.0000\n", "points", "ended after 2 of 4"},
      {"OFF\n4 4 6\n0 0 0\n", "line 2", "Geomview"},
      {"TOFF\n", "", "nothing after the keyword"},
      {"-4 1\n", "line 1", "npoints ntets"},
      {"4\n", "line 1", "npoints ntets"},
      {"0 0\n", "npoints", "at least one sample"},
      {"1000000000 1000000000\n0 0 0 0\n", "npoints", "refused before allocating"},
      {"10 18446744073709551615\n0 0 0 0\n", "npoints", "refused before allocating"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].text.substr(0, 30));
    const fs::path p = dir / ("bad" + std::to_string(i) + ".off");
    write_text(p, cases[i].text);
    try {
      io::read(p);
      FAIL() << "accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.file(), p.string());
      EXPECT_EQ(e.field(), cases[i].field) << e.what();
      EXPECT_NE(std::string(e.what()).find(cases[i].message), std::string::npos) << e.what();
    }
  }
}

TEST(OffBroken, TruncatedAtEveryByte) {
  TempDir dir;
  for (std::size_t len = 0; len < kTwoTets.size(); ++len) {
    write_text(dir / "t.off", kTwoTets.substr(0, len));
    try {
      const Dataset d = io::read(dir / "t.off");
      EXPECT_EQ(d.mesh().tets.size(), 2u);  // only a cut inside the last number can pass
    } catch (const Error& e) {
      EXPECT_EQ(e.file(), (dir / "t.off").string());
    }
  }
}

TEST(OffBroken, EmptyAndMissingFiles) {
  TempDir dir;
  write_text(dir / "empty.off", "");
  EXPECT_THROW(io::read(dir / "empty.off"), Error);
  EXPECT_THROW(io::detail::read_off(dir / "empty.off", {}), Error);
  EXPECT_THROW(io::read(dir / "none.off"), Error);
  io::ReadOptions tiny;
  tiny.max_samples = 3;
  write_text(dir / "m.off", kTwoTets);
  EXPECT_THROW(io::read(dir / "m.off", tiny), Error);
}

TEST(OffWrite, RefusesAMissingStep) {
  TempDir dir;
  Dataset d;
  d.geometry = GridGeometry{{1, 1, 1}};
  d.steps.push_back(ScalarField{"s", {1}});
  io::WriteOptions wo;
  wo.step = 1;
  EXPECT_THROW(io::write(d, dir / "x.off", wo), Error);
  EXPECT_FALSE(fs::exists(dir / "x.off"));
}

}  // namespace
}  // namespace volsig::test
