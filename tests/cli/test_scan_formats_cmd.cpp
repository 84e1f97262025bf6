// SPDX-License-Identifier: MIT
// Every command on the scan and simulation formats, as a user runs them: a NIfTI
// series, a DICOM CT folder (written by pydicom), the OpenFOAM flange as a folder and as
// its .foam marker, its EnSight export, and an Exodus II file written by VTK's own
// writer. Each must answer info, hist, tf auto, render, convert and the study's real-data
// sections; what convert writes must read back (in volsig and in VTK) with the same
// samples. The values themselves are checked against the files in
// tests/python/test_scan_and_simulation_formats.py.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace volsig {
namespace {

using nlohmann::json;
using test::run;
using test::run_cli;
using test::TempDir;
namespace fs = std::filesystem;

struct Input {
  std::string name;
  std::string path;
  bool mesh;
};

bool pydicom_available() {
  return run({"/usr/bin/python3", "-c", "import pydicom"}).exit_code == 0;
}

// The inputs that exist here: shared/data's, and the two written at test time.
std::vector<Input> inputs(const TempDir& dir) {
  std::vector<Input> out;
  const fs::path data = test::shared_data();
  if (data.empty()) return out;
  out.push_back({"nifti", (data / "nifti" / "example4d.nii.gz").string(), false});
  out.push_back({"openfoam folder", (data / "openfoam_flange").string(), true});
  out.push_back({"openfoam marker", (data / "openfoam_flange" / "flange.foam").string(), true});
  out.push_back({"ensight", (data / "openfoam_flange" / "EnSight" / "flange.case").string(), true});
  if (pydicom_available()) {
    const fs::path ct = dir / "ct";
    const auto r = run({"/usr/bin/python3", (volsig::test::source_dir() / "scripts" / "volume-to-dicom").string(),
                        (data / "headmr" / "HeadMRVolume.mhd").string(), ct.string(), "--shuffle", "3"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    out.push_back({"dicom", ct.string(), false});
  }
  if (test::python_vtk_available()) {
    const std::string exo = (dir / "mesh.exo").string();
    const auto r = test::run_python(R"PY(
import sys, vtk
r = vtk.vtkUnstructuredGridReader(); r.SetFileName(sys.argv[1]); r.Update()
w = vtk.vtkExodusIIWriter(); w.SetInputData(r.GetOutput()); w.SetFileName(sys.argv[2]); w.Write()
)PY", {(data / "tetramesh_small" / "tetraMesh.vtk").string(), exo});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    out.push_back({"exodus", exo, true});
  }
  return out;
}

json info_of(const std::string& path) {
  const auto r = run_cli({"info", "--json", path});
  EXPECT_EQ(r.exit_code, 0) << path << ": " << r.err;
  return r.exit_code == 0 ? json::parse(r.out) : json();
}

TEST(ScanFormatsCmd, EveryCommandOpensEveryFormat) {
  VOLSIG_REQUIRE_SHARED_DATA();
  TempDir dir;
  const std::vector<Input> all = inputs(dir);
  ASSERT_GE(all.size(), 4u);
  for (const Input& in : all) {
    SCOPED_TRACE(in.name);
    const fs::path out = dir / ("out_" + std::to_string(&in - all.data()));
    fs::create_directories(out);
    const json info = info_of(in.path);
    ASSERT_FALSE(info.is_null());
    EXPECT_EQ(info["kind"], in.mesh ? "unstructured" : "structured");
    const std::size_t points = info["points"].get<std::size_t>();

    auto ok = [&](const std::vector<std::string>& args) {
      const auto r = run_cli(args);
      EXPECT_EQ(r.exit_code, 0) << args[0] << ": " << r.err;
    };
    ok({"hist", in.path, "--bins", "64x64", "-o", (out / "h.png").string(), "--quiet"});
    ok({"tf", "auto", in.path, "-o", (out / "tf.json").string(), "--quiet"});
    ok({"render", in.path, "--tf", (out / "tf.json").string(), "--size", "64x64", "-o",
        (out / "r.png").string(), "--quiet"});
    for (const char* png : {"h.png", "r.png"})
      EXPECT_EQ(test::read_text(out / png).substr(0, 4), "\x89PNG") << png;

    // A series converts to a .pvd of its steps; one step to .vti (grids) or .vtu.
    const std::size_t steps = info["time_steps"].get<std::size_t>();
    const fs::path converted = out / (steps > 1 ? "c.pvd" : in.mesh ? "c.vtu" : "c.vti");
    ok({"convert", in.path, "-o", converted.string(), "--quiet"});
    const json back = info_of(converted.string());
    EXPECT_EQ(back["points"], points);
    EXPECT_EQ(back["time_steps"], steps);
    EXPECT_EQ(back["range"], info["range"]);
    if (!in.mesh) {
      EXPECT_EQ(back["origin"], info["origin"]);
      EXPECT_EQ(back["direction"], info["direction"]) << "the orientation survives for ParaView";
    }
  }
}

TEST(ScanFormatsCmd, TheStudysRealDataSectionsTakeEveryFormat) {
  VOLSIG_REQUIRE_SHARED_DATA();
  TempDir dir;
  const std::vector<Input> all = inputs(dir);
  const Input* grid = nullptr;
  for (const Input& in : all)
    if (!in.mesh && (grid == nullptr || in.name == "dicom")) grid = &in;
  ASSERT_NE(grid, nullptr);
  for (const Input& in : all) {
    if (!in.mesh) continue;
    SCOPED_TRACE(in.name);
    const fs::path report = dir / ("study_" + std::to_string(&in - all.data()));
    const auto r = run_cli({"study", "sphere", "--quick", "--only", "8,9", "--real", grid->path,
                            "--real-mesh", in.path, "-o", report.string(), "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json summary = json::parse(test::read_text(report / "summary.json"));
    EXPECT_EQ(summary["real_mesh"], in.path);
    bool real_figures = false;
    for (const auto& s : summary["sections"])
      for (const auto& f : s["figures"])
        real_figures = real_figures || f["id"].get<std::string>().find("_real") != std::string::npos;
    EXPECT_TRUE(real_figures) << "sections 8-9 drew the real data";
  }
}

}  // namespace
}  // namespace volsig
