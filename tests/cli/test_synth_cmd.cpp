// SPDX-License-Identifier: MIT
// `volsig synth`: outputs exist with the right sizes, are deterministic for a seed, and
// carry the analytic arrays when asked.
#include <nlohmann/json.hpp>

#include "support/test_support.hpp"
#include "volsig/io.hpp"

namespace volsig {
namespace {

using test::run_cli;
using test::TempDir;

TEST(SynthCommand, SphereGridIsTheAnalyticField) {
  TempDir dir;
  const auto f = (dir / "s.nrrd").string();
  ASSERT_EQ(run_cli({"synth", "sphere", "--grid", "33", "--width", "0.2", "-o", f, "-q"}).exit_code, 0);
  const Dataset d = io::read(f);
  ASSERT_EQ(d.grid().dims, (Index3{33, 33, 33}));
  // Centre node (0.5,0.5,0.5) is deep inside: f ≈ 0; a corner is outside: f ≈ 1.
  EXPECT_NEAR(d.steps[0].values[d.grid().index(16, 16, 16)], 0.0, 1e-6);
  EXPECT_NEAR(d.steps[0].values[0], 1.0, 1e-6);
}

TEST(SynthCommand, PointSetsAreDeterministicForASeed) {
  TempDir dir;
  const auto a = (dir / "a.off").string(), b = (dir / "b.off").string(), c = (dir / "c.off").string();
  for (const auto& [out, seed] : {std::pair{a, "5"}, std::pair{b, "5"}, std::pair{c, "6"}})
    ASSERT_EQ(run_cli({"synth", "sphere", "--points", "2000", "--distribution", "boundary", "--seed", seed, "-o",
                       out, "-q"})
                  .exit_code,
              0);
  EXPECT_EQ(test::read_text(a), test::read_text(b));
  EXPECT_NE(test::read_text(a), test::read_text(c));
  const Dataset d = io::read(a);
  EXPECT_EQ(d.sample_count(), 2008u);  // + the 8 box corners
}

TEST(SynthCommand, WithAnalyticWritesDerivativeArrays) {
  TempDir dir;
  const auto f = (dir / "s.vtu").string();
  ASSERT_EQ(run_cli({"synth", "sphere", "--points", "500", "--distribution", "random", "--with-analytic", "-o",
                     f, "-q"})
                .exit_code,
            0);
  for (const char* name : {"gradmag_analytic", "d2_analytic", "gradient_x_analytic"}) {
    io::ReadOptions o;
    o.array = name;
    const Dataset d = io::read(f, o);
    EXPECT_EQ(d.steps[0].name, name);
  }
  const auto r = run_cli({"synth", "sphere", "--grid", "5", "--with-analytic", "-o", (dir / "x.nrrd").string()});
  EXPECT_EQ(r.exit_code, 2);
}

TEST(SynthCommand, MarschnerLobbAndPulse) {
  TempDir dir;
  const auto ml = (dir / "ml.vti").string();
  ASSERT_EQ(run_cli({"synth", "marschner-lobb", "--grid", "41", "-o", ml, "-q"}).exit_code, 0);
  auto r = run_cli({"info", "--json", ml});
  ASSERT_EQ(r.exit_code, 0);
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["bounds"], (std::vector<double>{-1, 1, -1, 1, -1, 1}));
  EXPECT_GE(j["range"][0].get<double>(), 0.0);
  EXPECT_LE(j["range"][1].get<double>(), 1.0);

  const auto pvd = (dir / "p.pvd").string();
  ASSERT_EQ(run_cli({"synth", "pulse", "--grid", "16", "--steps", "5", "-o", pvd, "-q"}).exit_code, 0);
  r = run_cli({"info", "--json", pvd});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["time_steps"], 5);
  EXPECT_EQ(j["times"], (std::vector<double>{0, 1, 2, 3, 4}));
  EXPECT_EQ(run_cli({"synth", "pulse", "--grid", "16", "-o", (dir / "single.vti").string()}).exit_code, 2);
}

TEST(Cli, VersionAndHelp) {
  auto r = run_cli({"--version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("volsig "), std::string::npos);
  for (const char* cmd : {"info", "convert", "synth", "demo"}) {
    r = run_cli({cmd, "--help"});
    EXPECT_EQ(r.exit_code, 0) << cmd;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << cmd;
  }
}

}  // namespace
}  // namespace volsig
