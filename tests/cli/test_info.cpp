// SPDX-License-Identifier: MIT
// `volsig info --json` on every dataset in ../shared/data, checked against the counts and
// ranges its MANIFEST.md states (which were measured by verify_datasets.py, an
// independent stdlib-only parser). Values are printed there with 6 significant digits,
// so floating ranges are compared to a relative 1e-5; integer-typed data exactly.
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "cli/manifest.hpp"
#include "support/test_support.hpp"

namespace volsig {
namespace {

using nlohmann::json;
using test::run_cli;
using test::shared_data;
using test::Expected;
using test::manifest;

bool close(double got, double want) {
  return std::abs(got - want) <= 1e-5 * std::max(1.0, std::abs(want));
}

class SharedDataInfo : public ::testing::TestWithParam<Expected> {};

TEST_P(SharedDataInfo, MatchesManifest) {
  VOLSIG_REQUIRE_SHARED_DATA();
  const Expected& e = GetParam();
  std::vector<std::string> args{"info", "--json", "--quiet"};
  for (const auto& a : test::input_args(e, shared_data())) args.push_back(a);
  const auto r = run_cli(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["kind"], e.kind);
  if (!e.dims.empty()) { EXPECT_EQ(j["dims"].get<std::vector<std::int64_t>>(), e.dims); }
  else { EXPECT_TRUE(j["dims"].is_null()); }
  EXPECT_EQ(j["points"].get<std::size_t>(), e.points);
  EXPECT_EQ(j["cells"].get<std::size_t>(), e.cells);
  EXPECT_EQ(j["time_steps"].get<std::size_t>(), e.steps);
  EXPECT_TRUE(close(j["range"][0].get<double>(), e.min)) << j["range"];
  EXPECT_TRUE(close(j["range"][1].get<double>(), e.max)) << j["range"];
  if (!std::isnan(e.mean)) { EXPECT_NEAR(j["mean"].get<double>(), e.mean, e.mean_tol); }
  for (std::size_t a = 0; a < e.spacing.size(); ++a)
    EXPECT_NEAR(j["spacing"][a].get<double>(), e.spacing[a], 1e-5 * e.spacing[a]);
  if (e.array) { EXPECT_EQ(j["array"], e.array); }
  EXPECT_EQ(j["nonfinite"].get<std::size_t>(), 0u);
  EXPECT_GT(j["mean_edge"].get<double>(), 0);
  EXPECT_GE(j["max_edge"].get<double>(), j["mean_edge"].get<double>());
}

INSTANTIATE_TEST_SUITE_P(Manifest, SharedDataInfo, ::testing::ValuesIn(manifest()),
                         [](const auto& info) {
                           std::string n = info.param.name;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(InfoCommand, BoundsOfPlot3dGridMatchManifest) {
  VOLSIG_REQUIRE_SHARED_DATA();
  const auto r = run_cli({"info", "--json", (shared_data() / "bluntfin/bluntfinxyz.bin").string(), "--q",
                          (shared_data() / "bluntfin/bluntfinq.bin").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto b = json::parse(r.out)["bounds"].get<std::vector<double>>();
  const double want[6] = {-7.816, 14.36, 0, 8.328, 0, 5.724};
  // MANIFEST prints 4 significant digits: half a unit of the last one.
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(b[i], want[i], std::max(5e-4, 5e-4 * std::abs(want[i]))) << i;
}

TEST(InfoCommand, CarotidOriginShowsInBounds) {
  VOLSIG_REQUIRE_SHARED_DATA();
  const auto r = run_cli({"info", "--json", (shared_data() / "carotid/carotid.vtk").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto b = json::parse(r.out)["bounds"].get<std::vector<double>>();
  EXPECT_EQ(b, (std::vector<double>{100, 175, 80, 128, 1, 45}));
}

TEST(InfoCommand, TextOutputNamesTheEssentials) {
  test::TempDir dir;
  const auto f = (dir / "s.nrrd").string();
  ASSERT_EQ(run_cli({"synth", "sphere", "--grid", "9", "-o", f, "--quiet"}).exit_code, 0);
  const auto r = run_cli({"info", f});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* key : {"kind", "structured", "9 x 9 x 9", "spacing", "0.125", "range", "time steps",
                          "mean edge", "max edge"})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << "\n" << r.out;
}

TEST(InfoCommand, NonFiniteSamplesAreCountedNotErrors) {
  // A raw float32 volume with two NaNs and one +Inf among known values.
  test::TempDir dir;
  std::vector<float> v(2 * 3 * 4);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = float(i) - 5;
  v[2] = std::nanf("");
  v[7] = std::nanf("");
  v[23] = INFINITY;
  std::vector<unsigned char> bytes(v.size() * 4);
  std::memcpy(bytes.data(), v.data(), bytes.size());
  const auto f = (dir / "v.raw").string();
  test::write_bytes(f, bytes);
  const auto r = run_cli({"info", "--json", f, "--dims", "2x3x4", "--type", "float32", "--spacing", "1,1,2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["nonfinite"], 3);
  EXPECT_EQ(j["range"][0], -5.0);
  EXPECT_EQ(j["range"][1], 17.0);  // v[22] = 17; v[23] = Inf is excluded
  EXPECT_EQ(j["spacing"][2], 2.0);
}

}  // namespace
}  // namespace volsig
