// SPDX-License-Identifier: MIT
// PLOT3D: the three NASA grids of shared/data (counts and ranges as MANIFEST.md states),
// a small hand-written grid with known values, and broken input.
#include <gtest/gtest.h>

#include <cstring>

#include "io/formats.hpp"
#include "io/vtk_test_util.hpp"

namespace volsig::test {
namespace {

using io::detail::read_plot3d;

Dataset plot3d(const std::string& dir, const std::string& xyz, const std::string& q,
               const std::string& array = {}) {
  io::ReadOptions o;
  o.q_file = shared_data() / dir / q;
  o.array = array;
  return read_plot3d(shared_data() / dir / xyz, o);
}

TEST(Plot3d, RealGridsCountsAndRanges) {
  VOLSIG_REQUIRE_SHARED_DATA();
  const Dataset blunt = plot3d("bluntfin", "bluntfinxyz.bin", "bluntfinq.bin");
  EXPECT_EQ(blunt.mesh().points.size(), 40u * 32 * 32);
  EXPECT_EQ(blunt.mesh().tets.size(), 187395u);
  EXPECT_EQ(blunt.steps[0].name, "Density");
  EXPECT_NEAR(blunt.steps[0].stats.min, 0.1926, 5e-5);
  EXPECT_NEAR(blunt.steps[0].stats.max, 4.9775, 5e-5);
  const auto b = blunt.bounds();
  EXPECT_NEAR(b[0], -7.816, 5e-4);
  EXPECT_NEAR(b[1], 14.36, 5e-3);
  EXPECT_NEAR(b[3], 8.328, 5e-4);
  EXPECT_NEAR(b[5], 5.724, 5e-4);
  const Dataset be = plot3d("bluntfin", "bluntfinxyz.bin", "bluntfinq.bin", "Energy");
  EXPECT_NEAR(be.steps[0].stats.min, 0.769, 5e-4);
  EXPECT_NEAR(be.steps[0].stats.max, 25.16, 5e-3);
  const Dataset bx = plot3d("bluntfin", "bluntfinxyz.bin", "bluntfinq.bin", "MomentumX");
  EXPECT_NEAR(bx.steps[0].stats.min, -2.18, 5e-3);
  EXPECT_NEAR(bx.steps[0].stats.max, 5.79, 5e-3);

  const Dataset comb = plot3d("comb", "combxyz.bin", "combq.bin");
  EXPECT_EQ(comb.mesh().points.size(), 57u * 33 * 25);
  EXPECT_EQ(comb.mesh().tets.size(), 215040u);
  EXPECT_NEAR(comb.steps[0].stats.min, 0.1978, 5e-5);
  EXPECT_NEAR(comb.steps[0].stats.max, 0.7104, 5e-5);
  const Dataset ce = plot3d("comb", "combxyz.bin", "combq.bin", "Energy");
  EXPECT_EQ(ce.steps[0].stats.min, 0);
  EXPECT_EQ(ce.steps[0].stats.max, 0);
  for (const char* m : {"MomentumX", "MomentumY", "MomentumZ"}) {
    const Dataset c = plot3d("comb", "combxyz.bin", "combq.bin", m);
    EXPECT_LE(std::max(-c.steps[0].stats.min, c.steps[0].stats.max), 393) << m;
  }

  const Dataset post = plot3d("loxpost", "postxyz.bin", "postq.bin", "Energy");
  EXPECT_EQ(post.mesh().points.size(), 38u * 76 * 38);
  EXPECT_EQ(post.mesh().tets.size(), 513375u);
  EXPECT_NEAR(post.steps[0].stats.min, -0.5415, 5e-5);
  EXPECT_NEAR(post.steps[0].stats.max, 4.3958, 5e-5);
  const auto pb = post.bounds();
  EXPECT_NEAR(pb[0], -14.99, 5e-3);
  EXPECT_NEAR(pb[5], 4.821, 5e-4);
  const Dataset pd = plot3d("loxpost", "postxyz.bin", "postq.bin");
  EXPECT_EQ(pd.steps[0].stats.min, 1);
  EXPECT_EQ(pd.steps[0].stats.max, 1);
  double lo = 1e9, hi = -1e9;
  for (const char* m : {"MomentumX", "MomentumY", "MomentumZ"}) {
    const Dataset c = plot3d("loxpost", "postxyz.bin", "postq.bin", m);
    lo = std::min(lo, c.steps[0].stats.min);
    hi = std::max(hi, c.steps[0].stats.max);
  }
  EXPECT_NEAR(lo, -0.676, 5e-4);
  EXPECT_NEAR(hi, 1.362, 5e-4);
  // Density is 1, so momentum and velocity magnitudes agree.
  const Dataset mm = plot3d("loxpost", "postxyz.bin", "postq.bin", "MomentumMagnitude");
  const Dataset vm = plot3d("loxpost", "postxyz.bin", "postq.bin", "VelocityMagnitude");
  for (std::size_t i = 0; i < mm.steps[0].values.size(); i += 97)
    EXPECT_NEAR(mm.steps[0].values[i], vm.steps[0].values[i], 1e-5);
}

void put_be(std::string& s, const void* p) {
  unsigned char b[4];
  std::memcpy(b, p, 4);
  for (int i = 3; i >= 0; --i) s.push_back(static_cast<char>(b[i]));
}

// A 3×2×2 grid: x = i, y = j, z = k·2; density = 1 + i + 10j + 100k, momentum (ρ, 2ρ, 0).
void write_small(const fs::path& xyz, const fs::path& q, std::size_t q_padding = 0) {
  const std::int32_t d[3] = {3, 2, 2};
  std::string gx, gq;
  for (std::int32_t v : d) put_be(gx, &v), put_be(gq, &v);
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 3; ++i) {
          const float v = static_cast<float>(c == 0 ? i : c == 1 ? j : 2 * k);
          put_be(gx, &v);
        }
  const float head[4] = {0.5f, 0, 100, 7};
  for (float v : head) put_be(gq, &v);
  for (int c = 0; c < 5; ++c)
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 3; ++i) {
          const float rho = static_cast<float>(1 + i + 10 * j + 100 * k);
          const float v = c == 0 ? rho : c == 1 ? rho : c == 2 ? 2 * rho : c == 3 ? 0.0f : 3.0f;
          put_be(gq, &v);
        }
  write_text(xyz, gx);
  write_text(q, gq + std::string(q_padding, '\0'));
}

TEST(Plot3d, SmallGridKnownValues) {
  TempDir dir;
  write_small(dir / "g.xyz", dir / "g.q", 100);
  io::ReadOptions o;
  o.q_file = dir / "g.q";
  const Dataset d = read_plot3d(dir / "g.xyz", o);
  ASSERT_EQ(d.mesh().points.size(), 12u);
  EXPECT_EQ(d.mesh().tets.size(), 10u);
  for (std::size_t n = 0; n < 12; ++n) {
    const Vec3& p = d.mesh().points[n];
    EXPECT_FLOAT_EQ(d.steps[0].values[n], static_cast<float>(1 + p[0] + 10 * p[1] + 50 * p[2]));
  }
  o.array = "MomentumMagnitude";
  const Dataset m = read_plot3d(dir / "g.xyz", o);
  for (std::size_t n = 0; n < 12; ++n)
    EXPECT_NEAR(m.steps[0].values[n], std::sqrt(5.0) * d.steps[0].values[n], 1e-4);
  o.array = "VelocityMagnitude";
  const Dataset v = read_plot3d(dir / "g.xyz", o);
  for (std::size_t n = 0; n < 12; ++n) EXPECT_NEAR(v.steps[0].values[n], std::sqrt(5.0), 1e-5);
  o.array = "Nope";
  expect_error_naming([&] { read_plot3d(dir / "g.xyz", o); }, (dir / "g.xyz").string(), "MomentumX");
}

TEST(Plot3d, BrokenInput) {
  TempDir dir;
  write_small(dir / "g.xyz", dir / "g.q");
  const std::string xyz = (dir / "g.xyz").string();
  expect_error_naming([&] { read_plot3d(xyz, {}); }, xyz, "--q FILE is required for PLOT3D grids");
  io::ReadOptions o;
  o.q_file = dir / "g.q";
  const std::string grid = read_text(xyz), q = read_text(dir / "g.q");
  write_text(xyz, grid.substr(0, grid.size() - 5));
  expect_error_naming([&] { read_plot3d(xyz, o); }, xyz);
  write_text(xyz, grid);
  write_text(dir / "g.q", q.substr(0, q.size() - 9));
  expect_error_naming([&] { read_plot3d(xyz, o); }, xyz);
  write_text(dir / "g.q", "");
  expect_error_naming([&] { read_plot3d(xyz, o); }, (dir / "g.q").string(), "empty");
  write_text(xyz, std::string(200, '\x7f'));
  write_text(dir / "g.q", q);
  expect_error_naming([&] { read_plot3d(xyz, o); }, xyz);
}

}  // namespace
}  // namespace volsig::test
