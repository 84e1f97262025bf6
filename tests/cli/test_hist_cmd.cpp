// SPDX-License-Identifier: MIT
// `volsig hist` against an independent computation: numpy's histogram2d over the arrays
// that `volsig derive` writes (read back by VTK), bin for bin. On grids `hist` takes the
// fused one-pass path and `derive` the array path, so the two implementations check
// each other as well as numpy checks the binning.
#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace volsig {
namespace {

using nlohmann::json;
using test::run_cli;
using test::run_python;
using test::TempDir;

// numpy.histogram2d of (main array, gradmag) of a .vti/.vtu written by `volsig derive`,
// printed as CSV rows of y (the layout `--counts x.csv` uses: one row per y bin).
const char* kNumpyHistogram = R"(
import sys, numpy as np, vtk
from vtk.util.numpy_support import vtk_to_numpy
path, array, bx, by, x0, x1, y0, y1 = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), *map(float, sys.argv[5:9])
r = vtk.vtkXMLImageDataReader() if path.endswith('.vti') else vtk.vtkXMLUnstructuredGridReader()
r.SetFileName(path); r.Update()
pd = r.GetOutput().GetPointData()
x = vtk_to_numpy(pd.GetArray(array)).astype(np.float64)
y = vtk_to_numpy(pd.GetArray('gradmag')).astype(np.float64)
h, _, _ = np.histogram2d(x, y, bins=[bx, by], range=[[x0, x1], [y0, y1]])
for row in h.T.astype(np.int64):
    print(','.join(map(str, row)))
)";

std::vector<std::vector<long>> parse_csv(const std::string& text) {
  std::vector<std::vector<long>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<long> row;
    std::istringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) row.push_back(std::stol(c));
    rows.push_back(row);
  }
  return rows;
}

void expect_same_as_numpy(const std::string& input, const std::string& derived, const std::string& array,
                          const std::vector<std::string>& extra) {
  TempDir dir;
  const auto counts = (dir / "h.csv").string();
  std::vector<std::string> args{"hist", input, "--bins", "64x48", "--range-x", "0:1", "--range-y", "0:9",
                                "-o", (dir / "h.png").string(), "--counts", counts, "-q", "--json"};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto h = run_cli(args);
  ASSERT_EQ(h.exit_code, 0) << h.err;
  const auto py = run_python(kNumpyHistogram, {derived, array, "64", "48", "0", "1", "0", "9"});
  ASSERT_EQ(py.exit_code, 0) << py.err;
  const auto ours = parse_csv(test::read_text(counts)), theirs = parse_csv(py.out);
  ASSERT_EQ(ours.size(), 48u);
  ASSERT_EQ(theirs.size(), 48u);
  long differing = 0, total = 0;
  for (std::size_t y = 0; y < 48; ++y) {
    ASSERT_EQ(ours[y].size(), 64u);
    for (std::size_t x = 0; x < 64; ++x) {
      differing += ours[y][x] != theirs[y][x];
      total += ours[y][x];
    }
  }
  EXPECT_EQ(differing, 0) << "bins that differ from numpy";
  EXPECT_EQ(static_cast<std::uint64_t>(total), json::parse(h.out)["samples"].get<std::uint64_t>());
}

TEST(HistCommand, GridMatchesNumpyOverDerivedArrays) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  const auto s = (dir / "s.nrrd").string(), d = (dir / "d.vti").string();
  ASSERT_EQ(run_cli({"synth", "sphere", "--grid", "40", "-o", s, "-q"}).exit_code, 0);
  const auto r = run_cli({"derive", s, "--gradient", "prewitt", "-o", d, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_same_as_numpy(s, d, "sphere", {"--gradient", "prewitt"});
}

TEST(HistCommand, MeshMatchesNumpyOverDerivedArrays) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  const auto s = (dir / "s.vtu").string(), d = (dir / "d.vtu").string();
  ASSERT_EQ(run_cli({"synth", "sphere", "--points", "4000", "--distribution", "boundary", "-o", s, "-q"}).exit_code,
            0);
  const auto r = run_cli({"derive", s, "--gradient", "knn-wls", "-o", d, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_same_as_numpy(s, d, "sphere", {"--gradient", "knn-wls"});
}

TEST(HistCommand, FusedAndArrayPathsGiveTheSameHistogram) {
  // An outlier filter that drops nothing sends the same request down the array path
  // (derivative volumes, then binning) instead of the fused one-pass path: automatic
  // ranges and every count must agree. Marschner–Lobb has no flat region, so its smallest
  // |∇f| is above 0: the automatic |∇f| axis must still start at 0 on both paths.
  TempDir dir;
  const auto s = (dir / "s.nrrd").string();
  ASSERT_EQ(run_cli({"synth", "marschner-lobb", "--grid", "33", "-o", s, "-q"}).exit_code, 0);
  const auto run = [&](const std::string& name, std::vector<std::string> extra) {
    std::vector<std::string> args{"hist", s, "--bins", "96x80", "-o", (dir / (name + ".png")).string(), "--counts",
                                  (dir / (name + ".csv")).string(), "--json", "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return json::parse(r.out);
  };
  const json fused = run("fused", {}), arrays = run("arrays", {"--outlier", "1000"});
  ASSERT_TRUE(fused["fused"].get<bool>());
  ASSERT_FALSE(arrays["fused"].get<bool>());
  EXPECT_EQ(arrays["outliers"], 0);
  EXPECT_EQ(fused["range_x"], arrays["range_x"]);
  EXPECT_EQ(fused["range_y"], arrays["range_y"]);
  EXPECT_EQ(fused["range_y"][0], 0.0);
  EXPECT_EQ(parse_csv(test::read_text(dir / "fused.csv")), parse_csv(test::read_text(dir / "arrays.csv")));
}

TEST(HistCommand, JsonSummaryHasEveryField) {
  TempDir dir;
  const auto s = (dir / "s.nrrd").string();
  ASSERT_EQ(run_cli({"synth", "sphere", "--grid", "24", "-o", s, "-q"}).exit_code, 0);
  const auto r = run_cli({"hist", s, "--y", "d2", "--bins", "128x64", "--smooth", "1", "--outlier", "10", "-o",
                          (dir / "h.png").string(), "--json", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* key : {"samples", "outliers", "degenerate", "range_x", "range_y", "bins", "timings"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"read", "smooth", "derivatives", "histogram", "write", "compute"})
    EXPECT_TRUE(j["timings"].contains(key)) << key;
  EXPECT_EQ(j["bins"], (std::vector<int>{128, 64}));
  EXPECT_EQ(j["samples"].get<std::uint64_t>() + j["outliers"].get<std::uint64_t>() +
                j["out_of_range"].get<std::uint64_t>() + j["nonfinite"].get<std::uint64_t>(),
            24u * 24 * 24);
  EXPECT_TRUE(std::filesystem::exists(dir / "h.png"));
}

TEST(HistCommand, TimeSeriesHistograms) {
  TempDir dir;
  const auto pvd = (dir / "p.pvd").string();
  ASSERT_EQ(run_cli({"synth", "pulse", "--grid", "20", "--steps", "6", "-o", pvd, "-q"}).exit_code, 0);
  for (const std::vector<std::string>& axes :
       {std::vector<std::string>{"--y", "cov"}, {"--y", "time"}, {"--x", "cov", "--y", "none"},
        {"--all-steps"}, {"--time", "3", "--y", "d2"}}) {
    std::vector<std::string> args{"hist", pvd, "-o", (dir / "h.png").string(), "--json", "-q", "--bins", "64x64"};
    args.insert(args.end(), axes.begin(), axes.end());
    const auto r = run_cli(args);
    ASSERT_EQ(r.exit_code, 0) << axes[0] << " " << axes[1 % axes.size()] << ": " << r.err;
    const json j = json::parse(r.out);
    EXPECT_GT(j["samples"].get<std::uint64_t>(), 0u);
  }
  // The time histogram has one row per step.
  const auto r = run_cli({"hist", pvd, "--y", "time", "--bins", "32", "-o", (dir / "t.png").string(), "--counts",
                          (dir / "t.csv").string(), "--json", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(parse_csv(test::read_text(dir / "t.csv")).size(), 6u);
  const json j = json::parse(r.out);
  EXPECT_EQ(j["samples"], 6 * 20 * 20 * 20);
  // The pulse's sphere grows and its region oscillates: a dynamic series.
  EXPECT_FALSE(j["dynamics"]["static"].get<bool>());
  EXPECT_GT(j["dynamics"]["value"].get<double>(), j["dynamics"]["threshold"].get<double>());
}

TEST(HistCommand, StaticSeriesIsReportedStatic) {
  // The same step three times: every row of the time histogram is identical.
  TempDir dir;
  const auto s = (dir / "s.nrrd").string();
  ASSERT_EQ(run_cli({"synth", "sphere", "--grid", "16", "-o", s, "-q"}).exit_code, 0);
  const auto r = run_cli({"hist", s, s, s, "--y", "time", "-o", (dir / "t.png").string(), "--json", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_TRUE(j["dynamics"]["static"].get<bool>());
  EXPECT_EQ(j["dynamics"]["value"].get<double>(), 0.0);
}

TEST(HistCommand, HistogramVolumeCountsEverySample) {
  TempDir dir;
  const auto s = (dir / "s.nrrd").string(), counts = (dir / "v.nrrd").string();
  ASSERT_EQ(run_cli({"synth", "sphere", "--grid", "20", "-o", s, "-q"}).exit_code, 0);
  const auto r = run_cli({"hist", s, "--z", "d2", "--bins", "32x24x16", "-o", (dir / "v.png").string(), "--counts",
                          counts, "--json", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["bins"], (std::vector<int>{32, 24, 16}));
  EXPECT_EQ(j["samples"], 20 * 20 * 20);
  // Teem reads the counts volume: 3 axes of the asked sizes.
  const auto head = test::run({"teem-unu", "head", counts});
  ASSERT_EQ(head.exit_code, 0) << head.err;
  EXPECT_NE(head.out.find("sizes: 32 24 16"), std::string::npos) << head.out;
}

TEST(HistCommand, BadRequestsExitTwo) {
  TempDir dir;
  const auto s = (dir / "s.nrrd").string();
  ASSERT_EQ(run_cli({"synth", "sphere", "--grid", "8", "-o", s, "-q"}).exit_code, 0);
  const auto png = (dir / "h.png").string();
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"--y", "cov"}, {"--gradient", "knn-wls"}, {"--gradient", "nonsense"},
        {"--bins", "5000"}, {"--range-x", "3:1"}, {"--d2", "cubic"}, {"--x", "time"}}) {
    std::vector<std::string> args{"hist", s, "-o", png};
    args.insert(args.end(), bad.begin(), bad.end());
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << bad[0] << " " << bad[1] << ": " << r.err;
    EXPECT_EQ(r.err.rfind("volsig: error: ", 0), 0u) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(png));
}

}  // namespace
}  // namespace volsig
