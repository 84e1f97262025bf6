// SPDX-License-Identifier: MIT
// `volsig synth shells` against the profile computed by numpy from the file VTK reads back,
// and `volsig arcs` on it: its JSON in the data's units, the overlay picture, the TF
// document of `tf auto --from-arcs`, bad input.
#include <nlohmann/json.hpp>

#include <cmath>

#include "support/test_support.hpp"

namespace volsig {
namespace {

using nlohmann::json;
using test::run_cli;
using test::run_python;
using test::TempDir;

// The nested shells' value at every node of the .vti, from the definition (erf profile),
// against the file: prints the largest difference.
const char* kShellsCheck = R"(
import sys, math, numpy as np, vtk
from vtk.util.numpy_support import vtk_to_numpy
r = vtk.vtkXMLImageDataReader(); r.SetFileName(sys.argv[1]); r.Update()
img = r.GetOutput(); n = img.GetDimensions()[0]
f = vtk_to_numpy(img.GetPointData().GetArray(0)).astype(np.float64)
radii, values, widths = [0.2, 0.35], [10.0, 110.0, 410.0], [0.02, 0.03]
worst = 0.0
for idx in range(0, f.size, 7):
    i, j, k = idx % n, (idx // n) % n, idx // (n * n)
    p = np.array([i, j, k]) / (n - 1.0)
    rr = math.dist(p, (0.5, 0.5, 0.5))
    v = values[0] + sum((values[b + 1] - values[b]) * 0.5 * math.erfc(-(rr - radii[b]) / (widths[b] * math.sqrt(2))) for b in range(2))
    worst = max(worst, abs(v - f[idx]))
print(worst)
)";

TEST(ArcsCmd, ShellsAreTheProfileAndTheirArcsAreFoundInDataUnits) {
  TempDir dir;
  const std::string f = (dir / "shells.vti").string();
  ASSERT_EQ(run_cli({"synth", "shells", "--grid", "96", "--radii", "0.2,0.35", "--values", "10,110,410", "--widths",
                     "0.02,0.03", "-o", f, "-q"})
                .exit_code,
            0);
  if (test::python_vtk_available()) {
    const auto py = run_python(kShellsCheck, {f});
    ASSERT_EQ(py.exit_code, 0) << py.err;
    EXPECT_LT(std::stod(py.out), 1e-4 * 400);  // float32 storage of values up to 410
  }
  const std::string png = (dir / "arcs.png").string();
  const auto r = run_cli({"arcs", f, "--json", "-o", png, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["arcs"].size(), 2u) << r.out;
  for (const auto& [v1, v2, sigma] : {std::tuple{10.0, 110.0, 0.02}, std::tuple{110.0, 410.0, 0.03}}) {
    bool matched = false;
    for (const auto& a : j["arcs"]) {
      if (std::abs(a["v1"].get<double>() - v1) > 0.03 * 400 || std::abs(a["v2"].get<double>() - v2) > 0.03 * 400)
        continue;
      matched = true;
      EXPECT_EQ(a["model"], "blurred_step");
      EXPECT_NEAR(a["sigma"].get<double>(), sigma, 0.2 * sigma);
      EXPECT_GE(a["confidence"].get<double>(), 0.6);
      EXPECT_GT(a["samples"].get<std::uint64_t>(), 0u);
      EXPECT_TRUE(a.contains("residuals") && a.contains("height") && a.contains("width"));
    }
    EXPECT_TRUE(matched) << "no arc for " << v1 << " to " << v2 << ": " << r.out;
  }
  const std::string bytes = test::read_text(png);
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  // The same boundaries as a TF document: one TF per arc, an ensemble of them, valid.
  const std::string doc = (dir / "arcs_tf.json").string();
  const auto t = run_cli({"tf", "auto", f, "--from-arcs", "-o", doc, "-q"});
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_EQ(run_cli({"tf", "check", doc, "-q"}).exit_code, 0);
  const json d = json::parse(test::read_text(doc));
  EXPECT_EQ(d["tfs"].size(), 2u);
  EXPECT_EQ(d["output"], "arcs");
}

TEST(ArcsCmd, BadInputIsOneLineAndExitTwo) {
  TempDir dir;
  const std::string f = (dir / "s.vti").string();
  ASSERT_EQ(run_cli({"synth", "shells", "--grid", "24", "-o", f, "-q"}).exit_code, 0);
  const std::string flat = (dir / "flat.vti").string();  // one value everywhere: no boundary
  ASSERT_EQ(run_cli({"synth", "shells", "--grid", "16", "--values", "5,5,5,5", "-o", flat, "-q"}).exit_code, 0);
  struct Case {
    std::vector<std::string> args;
    const char* names;
  };
  const std::string jpg = (dir / "x.jpg").string();
  for (const Case& c : {Case{{"arcs", f, "-o", jpg}, "--output"},
                        Case{{"arcs", f, "--bins", "4"}, "--bins"},
                        Case{{"arcs", f, "--min-confidence", "1.5"}, "--min-confidence"},
                        Case{{"arcs", (dir / "missing.vti").string()}, "missing.vti"},
                        Case{{"synth", "shells", "--grid", "24", "--radii", "0.3,0.2", "--widths", "0.02,0.02", "--values", "0,1,2", "-o", f},
                             "radii"},
                        Case{{"synth", "shells", "--grid", "24", "--values", "0,1", "-o", f}, "values"},
                        Case{{"synth", "shells", "--grid", "24", "--profile", "square", "-o", f}, "--profile"},
                        Case{{"tf", "auto", flat, "--from-arcs", "-o", (dir / "t.json").string()}, "arcs"}}) {
    const auto r = run_cli(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.names << ": " << r.err;
    EXPECT_NE(r.err.find(c.names), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(jpg));
  EXPECT_FALSE(std::filesystem::exists(dir / "t.json"));
}

}  // namespace
}  // namespace volsig
