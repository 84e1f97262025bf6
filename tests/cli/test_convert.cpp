// SPDX-License-Identifier: MIT
// `volsig convert`: values survive every writer/reader pair, grids become conforming tet
// meshes, impossible conversions are refused, and series go to a pattern or a .pvd.
#include <cmath>
#include <nlohmann/json.hpp>

#include "support/test_support.hpp"
#include "volsig/io.hpp"

namespace volsig {
namespace {

using test::run_cli;
using test::TempDir;

void expect_same_values(const Dataset& a, const Dataset& b) {
  ASSERT_EQ(a.sample_count(), b.sample_count());
  const auto& va = a.steps.at(0).values;
  const auto& vb = b.steps.at(0).values;
  for (std::size_t i = 0; i < va.size(); ++i) ASSERT_EQ(va[i], vb[i]) << "sample " << i;
}

TEST(ConvertCommand, GridSurvivesNrrdVtiNrrd) {
  TempDir dir;
  const auto a = (dir / "a.nrrd").string(), b = (dir / "b.vti").string(), c = (dir / "c.nrrd").string();
  ASSERT_EQ(run_cli({"synth", "sphere", "--grid", "17", "-o", a, "-q"}).exit_code, 0);
  ASSERT_EQ(run_cli({"convert", a, "-o", b, "-q"}).exit_code, 0);
  ASSERT_EQ(run_cli({"convert", b, "-o", c, "-q"}).exit_code, 0);
  const Dataset da = io::read(a), dc = io::read(c);
  expect_same_values(da, dc);
  EXPECT_EQ(da.grid().dims, dc.grid().dims);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(da.grid().spacing[i], dc.grid().spacing[i], 1e-12);
}

TEST(ConvertCommand, GridToMeshKeepsNodesAndSplitsCells) {
  TempDir dir;
  const auto a = (dir / "a.nrrd").string(), v = (dir / "a.vtu").string(), o = (dir / "a.off").string();
  ASSERT_EQ(run_cli({"synth", "sphere", "--grid", "9", "-o", a, "-q"}).exit_code, 0);
  ASSERT_EQ(run_cli({"convert", a, "-o", v, "-q"}).exit_code, 0);
  ASSERT_EQ(run_cli({"convert", v, "-o", o, "-q"}).exit_code, 0);
  const Dataset grid = io::read(a), mesh = io::read(v), off = io::read(o);
  ASSERT_FALSE(mesh.structured());
  EXPECT_EQ(mesh.mesh().tets.size(), 5u * 8 * 8 * 8);
  expect_same_values(grid, mesh);
  expect_same_values(mesh, off);
  // Node positions are the grid's.
  const Vec3 p = grid.grid().position(3, 5, 7);
  const Vec3 q = mesh.mesh().points[grid.grid().index(3, 5, 7)];
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p[i], q[i], 1e-6);
}

TEST(ConvertCommand, MeshToGridFormatIsRefused) {
  TempDir dir;
  const auto v = (dir / "m.vtu").string();
  ASSERT_EQ(run_cli({"synth", "sphere", "--points", "300", "--distribution", "random", "-o", v, "-q"}).exit_code,
            0);
  for (const char* out : {"m.nrrd", "m.vti"}) {
    const auto r = run_cli({"convert", v, "-o", (dir / out).string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_TRUE(r.err.find("unstructured") != std::string::npos || r.err.find("mesh") != std::string::npos)
        << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / out));
  }
}

TEST(ConvertCommand, UnknownOutputFormatIsRefusedWithoutLeavingFiles) {
  TempDir dir;
  const auto a = (dir / "a.nrrd").string();
  ASSERT_EQ(run_cli({"synth", "sphere", "--grid", "5", "-o", a, "-q"}).exit_code, 0);
  const auto r = run_cli({"convert", a, "-o", (dir / "a.xyz").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);
}

TEST(ConvertCommand, SeriesThroughPvdAndPattern) {
  TempDir dir;
  const auto pvd = (dir / "pulse.pvd").string();
  ASSERT_EQ(run_cli({"synth", "pulse", "--grid", "12", "--steps", "4", "-o", pvd, "-q"}).exit_code, 0);
  auto r = run_cli({"info", "--json", pvd});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["time_steps"], 4);
  const auto pattern = (dir / "copy_%02d.nrrd").string();
  ASSERT_EQ(run_cli({"convert", pvd, "-o", pattern, "-q"}).exit_code, 0) << r.err;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(std::filesystem::exists(dir / ("copy_0" + std::to_string(i) + ".nrrd")));
  r = run_cli({"info", "--json", pattern});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["time_steps"], 4);
  // The steps differ (the field moves) and each equals its source step.
  const Dataset src = io::read(pvd), copy = io::read_series(io::expand_pattern(pattern));
  ASSERT_EQ(copy.steps.size(), 4u);
  for (std::size_t s = 0; s < 4; ++s) EXPECT_EQ(src.steps[s].values, copy.steps[s].values) << s;
  EXPECT_NE(copy.steps[0].values, copy.steps[2].values);
}

TEST(ConvertCommand, Plot3dToTetrahedralVtu) {
  VOLSIG_REQUIRE_SHARED_DATA();
  TempDir dir;
  const auto out = (dir / "comb.vtu").string();
  const auto d = test::shared_data();
  auto r = run_cli({"convert", (d / "comb/combxyz.bin").string(), "--q", (d / "comb/combq.bin").string(), "-o",
                    out, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli({"info", "--json", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["cells"], 215040);
  EXPECT_EQ(j["points"], 47025);
}

}  // namespace
}  // namespace volsig
