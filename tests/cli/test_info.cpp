// SPDX-License-Identifier: MIT
// `volsig info --json` on every dataset in ../shared/data, checked against the counts and
// ranges its MANIFEST.md states (which were measured by verify_datasets.py, an
// independent stdlib-only parser). Values are printed there with 6 significant digits,
// so floating ranges are compared to a relative 1e-5; integer-typed data exactly.
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace volsig {
namespace {

using nlohmann::json;
using test::run_cli;
using test::shared_data;

struct Expected {
  const char* name;
  std::vector<std::string> files;  // relative to shared/data
  std::vector<std::string> extra;  // extra CLI arguments (paths relative to shared/data after --q)
  const char* kind;
  std::vector<std::int64_t> dims;  // empty for meshes
  std::size_t points;
  std::size_t cells;
  double min, max;
  double mean = NAN;         // where MANIFEST.md states one
  double mean_tol = 0;       // half a unit of the last printed digit
  std::size_t steps = 1;
  std::vector<double> spacing = {};
  const char* array = nullptr;
};

std::vector<std::string> numbered(const std::string& fmt, std::vector<int> ids) {
  std::vector<std::string> out;
  for (int i : ids) {
    char buf[256];
    std::snprintf(buf, sizeof buf, fmt.c_str(), i, i);
    out.push_back(buf);
  }
  return out;
}

std::vector<Expected> manifest() {
  std::vector<int> fingers;
  for (int i = 1; i <= 20; ++i) fingers.push_back(i);
  return {
      {"ironprot", {"ironprot/ironProt.vtk"}, {}, "structured", {68, 68, 68}, 314432, 67 * 67 * 67, 0, 255},
      {"neghip", {"neghip/neghip.slc"}, {}, "structured", {66, 66, 66}, 287496, 65 * 65 * 65, 0, 255},
      {"hydrogen", {"hydrogen/hydrogen.vti"}, {}, "structured", {64, 64, 64}, 262144, 63 * 63 * 63, 0, 1,
       NAN, 0, 1, {1, 1, 1}, "probability_density"},
      {"headsq", {"headsq/quarter.nhdr"}, {}, "structured", {64, 64, 93}, 64 * 64 * 93, 63 * 63 * 92, 0, 3926,
       507.7, 0.05, 1, {3.2, 3.2, 1.5}},
      {"headmr", {"headmr/HeadMRVolume.mhd"}, {}, "structured", {48, 62, 42}, 48 * 62 * 42, 47 * 61 * 41, 0,
       255, 24.5, 0.05, 1, {4, 4, 4}},
      {"carotid", {"carotid/carotid.vtk"}, {}, "structured", {76, 49, 45}, 167580, 75 * 48 * 44, 0, 580},
      {"embryo", {"embryo/embryo.slc"}, {}, "structured", {256, 256, 256}, 256 * 256 * 256, 255 * 255 * 255,
       0, 197},
      {"aneurism", {"aneurism/aneurism.vti"}, {}, "structured", {256, 256, 256}, 256 * 256 * 256,
       255 * 255 * 255, 0, 255, NAN, 0, 1, {1, 1, 1}, "ImageFile"},
      {"bonsai", {"bonsai/bonsai.vti"}, {}, "structured", {256, 256, 256}, 256 * 256 * 256, 255 * 255 * 255,
       0, 255},
      {"engine", {"engine/engine.vti"}, {}, "structured", {256, 256, 128}, 256 * 256 * 128, 255 * 255 * 127,
       0, 255},
      {"tooth", {"tooth/tooth.nrrd"}, {}, "structured", {103, 94, 161}, 103 * 94 * 161, 102 * 93 * 160, 0,
       255, 103.2, 0.05},
      {"lidc2", {"lidc2/LIDC2.mha"}, {}, "structured", {256, 256, 133}, 256 * 256 * 133, 255 * 255 * 132, 0,
       255, 7.05, 0.005, 1, {1.40625, 1.40625, 2.5}},
      {"aneurysm_mra", {"aneurysm_mra/aneurysm_mra.vti"}, {}, "structured", {64, 64, 64}, 262144,
       63 * 63 * 63, 0, 181, 30.3, 0.05, 1, {12.1746, 10.6349, 3.80952}, "mra"},
      {"bluntfin", {"bluntfin/bluntfinxyz.bin"}, {"--q", "bluntfin/bluntfinq.bin"}, "unstructured", {}, 40960,
       187395, 0.1926, 4.9775},
      {"comb", {"comb/combxyz.bin"}, {"--q", "comb/combq.bin"}, "unstructured", {}, 47025, 215040, 0.197813,
       0.710419},
      {"loxpost", {"loxpost/postxyz.bin"}, {"--q", "loxpost/postq.bin"}, "unstructured", {}, 109744, 513375,
       1, 1},
      {"loxpost energy", {"loxpost/postxyz.bin"}, {"--q", "loxpost/postq.bin", "--array", "Energy"},
       "unstructured", {}, 109744, 513375, -0.541506, 4.39584},
      {"loxpost_tets", {"loxpost_tets/post.vtk"}, {}, "unstructured", {}, 2288, 8750, 0.355368, 1.64124,
       NAN, 0, 1, {}, "Pressure"},
      {"cylinder_tets", {"cylinder_tets/CylinderLinear.vtk"}, {}, "unstructured", {}, 465, 1522, 0, 1.0044,
       NAN, 0, 1, {}, "vel_norm"},
      {"tetramesh_small", {"tetramesh_small/tetraMesh.vtk"}, {}, "unstructured", {}, 55, 160, 0, 4},
      {"utah_torso", {"utah_torso/utah_torso.vtu"}, {}, "unstructured", {}, 8278, 51419, -5058.86, 1780.35,
       NAN, 0, 1, {}, "voltage"},
      {"isabel", numbered("isabel/data/isabel_%02d.vti", {2, 3, 4, 5, 30, 31, 32, 33, 45, 46, 47, 48}), {},
       "structured", {125, 125, 25}, 390625, 124 * 124 * 24, 0, 78.6594, NAN, 0, 12,
       {4.0080321286, 4.0080321286, 4.0408163266}, "velocityMag"},
      {"viscous_fingers", numbered("viscous_fingers/run01/%03d_density_%03d_064_2.0.vti", fingers), {},
       "structured", {64, 64, 64}, 262144, 63 * 63 * 63, 0, 100.289, NAN, 0, 20},
  };
}

void PrintTo(const Expected& e, std::ostream* os) { *os << e.name; }

bool close(double got, double want) {
  return std::abs(got - want) <= 1e-5 * std::max(1.0, std::abs(want));
}

class SharedDataInfo : public ::testing::TestWithParam<Expected> {};

TEST_P(SharedDataInfo, MatchesManifest) {
  VOLSIG_REQUIRE_SHARED_DATA();
  const Expected& e = GetParam();
  std::vector<std::string> args{"info", "--json", "--quiet"};
  for (const auto& f : e.files) args.push_back((shared_data() / f).string());
  for (std::size_t i = 0; i < e.extra.size(); ++i) {
    args.push_back(e.extra[i]);
    if (e.extra[i] == "--q") args.push_back((shared_data() / e.extra[++i]).string());
  }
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
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(b[i], want[i], 1e-3) << i;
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
