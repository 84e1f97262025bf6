// SPDX-License-Identifier: MIT
// `volsig simplify` as a user runs it: the simplified .vtu read back by VTK (every cell a
// tet of positive volume by vtkMeshQuality, the kept values those of the input), the JSON
// report, the picture, `--compare`, and bad input (exit 2, no output file).
#include <nlohmann/json.hpp>

#include <filesystem>

#include "support/test_support.hpp"

namespace volsig {
namespace {

using nlohmann::json;
using test::run_cli;
using test::run_python;
using test::TempDir;

// Prints: cells, tets, smallest |volume|, smallest volume × the sign of the first one (> 0
// when all turn the same way), and the largest difference of f at points both files have.
const char* kCheck = R"(
import sys, vtk, numpy as np
from vtk.util.numpy_support import vtk_to_numpy
def read(p):
    r = vtk.vtkXMLUnstructuredGridReader(); r.SetFileName(p); r.Update(); return r.GetOutput()
a, b = read(sys.argv[1]), read(sys.argv[2])
q = vtk.vtkMeshQuality(); q.SetInputData(b); q.SetTetQualityMeasureToVolume(); q.Update()
vol = vtk_to_numpy(q.GetOutput().GetCellData().GetArray("Quality"))
tets = sum(1 for i in range(b.GetNumberOfCells()) if b.GetCellType(i) == vtk.VTK_TETRA)
pa = {tuple(p): i for i, p in enumerate(vtk_to_numpy(a.GetPoints().GetData()).tolist())}
fa = vtk_to_numpy(a.GetPointData().GetArray(0)); fb = vtk_to_numpy(b.GetPointData().GetArray(0))
worst = max(abs(float(fb[j]) - float(fa[pa[tuple(p)]])) for j, p in enumerate(vtk_to_numpy(b.GetPoints().GetData()).tolist()))
print(b.GetNumberOfCells(), tets, float(np.abs(vol).min()), float((vol * np.sign(vol[0])).min()), worst)
)";

TEST(SimplifyCmd, SimplifiedMeshIsValidForVtkAndReported) {
  TempDir dir;
  const std::string in = (dir / "sphere.vtu").string(), out = (dir / "small.vtu").string(),
                    png = (dir / "compare.png").string();
  ASSERT_EQ(run_cli({"synth", "sphere", "--points", "3000", "--distribution", "boundary", "-o", in, "-q"}).exit_code, 0);
  const auto r = run_cli({"simplify", in, "--target", "0.25", "-o", out, "--picture", png, "--json", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  const auto before = j["tets_before"].get<std::size_t>(), after = j["tets_after"].get<std::size_t>();
  EXPECT_LE(after, static_cast<std::size_t>(0.25 * static_cast<double>(before)) + 1);
  EXPECT_TRUE(j["reached_target"].get<bool>());
  for (const char* key : {"l1", "emd", "feature_samples_before", "feature_samples_after", "collapses", "zone",
                          "interpolation_error_removed", "interpolation_error_original_points", "min_quality", "seconds"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_GE(j["l1"].get<double>(), 0.0);
  EXPECT_LE(j["l1"].get<double>(), 2.0);
  EXPECT_TRUE(std::filesystem::exists(png));
  if (test::python_vtk_available()) {
    const auto py = run_python(kCheck, {in, out});
    ASSERT_EQ(py.exit_code, 0) << py.err;
    std::size_t cells = 0, tets = 0;
    double smallest = 0, signed_smallest = 0, worst = 1;
    std::istringstream(py.out) >> cells >> tets >> smallest >> signed_smallest >> worst;
    EXPECT_EQ(cells, after);
    EXPECT_EQ(tets, after);
    EXPECT_GT(smallest, 0.0);
    EXPECT_EQ(worst, 0.0);  // a kept vertex keeps its value
  }
  // --compare measures another mesh the same way: the input against itself changes nothing.
  const auto same = run_cli({"simplify", in, "--compare", in, "--json", "-q"});
  ASSERT_EQ(same.exit_code, 0) << same.err;
  const json s = json::parse(same.out);
  EXPECT_EQ(s["l1"].get<double>(), 0.0);
  EXPECT_EQ(s["emd"].get<double>(), 0.0);
  EXPECT_LT(s["interpolation_error_original_points"]["max"].get<double>(), 1e-12);  // rounding only
}

TEST(SimplifyCmd, BadInputIsOneLineAndNoOutput) {
  TempDir dir;
  const std::string in = (dir / "sphere.vtu").string(), out = (dir / "small.vtu").string();
  ASSERT_EQ(run_cli({"synth", "sphere", "--points", "500", "-o", in, "-q"}).exit_code, 0);
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"simplify", in, "--target", "0", "-o", out},
        {"simplify", in, "--target", "0.5", "-o", out, "--box", "1:0,0:1"},
        {"simplify", in, "--target", "0.5", "-o", out, "--gradient", "prewitt"},
        {"simplify", in, "--target", "0.5", "-o", out, "--box", "0:1", "--no-features"},
        {"simplify", (dir / "missing.vtu").string(), "-o", out}}) {
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << args[3] << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

}  // namespace
}  // namespace volsig
