// SPDX-License-Identifier: MIT
// .vti/.vtu writers checked by reading the files back with VTK itself (python3-vtk9) and
// with volsig; .pvd series written by VTK's conventions and read by volsig.
#include <gtest/gtest.h>

#include "io/formats.hpp"
#include "io/vtk_test_util.hpp"
#include "volsig/io.hpp"

namespace volsig::test {
namespace {

using namespace io::detail;

Dataset small_grid() {
  Dataset d;
  GridGeometry g;
  g.dims = {4, 3, 2};
  g.origin = {1, -2, 0.5};
  g.spacing = {0.5, 2, 3};
  g.direction = {0, -1, 0, 1, 0, 0, 0, 0, 1};
  d.geometry = g;
  ScalarField f;
  f.name = "density";
  for (int n = 0; n < 24; ++n) f.values.push_back(static_cast<float>(n) * 0.25f - 1);
  update_stats(f);
  d.steps.push_back(f);
  f.name = "density";
  for (float& v : f.values.own()) v *= 2;  // a second step: only the chosen one is written
  d.steps.push_back(f);
  d.source = "memory";
  return d;
}

// Prints dims/spacing/origin/direction (vti) or counts (vtu), then every array's values.
const char* kDump = R"PY(
import sys, vtk
f = sys.argv[1]
r = vtk.vtkXMLImageDataReader() if f.endswith(".vti") else vtk.vtkXMLUnstructuredGridReader()
r.SetFileName(f); r.Update(); o = r.GetOutput()
if f.endswith(".vti"):
    print(*o.GetDimensions(), *o.GetSpacing(), *o.GetOrigin(), *[o.GetDirectionMatrix().GetElement(i // 3, i % 3) for i in range(9)])
else:
    print(o.GetNumberOfPoints(), o.GetNumberOfCells(), int(all(o.GetCellType(c) == vtk.VTK_TETRA for c in range(o.GetNumberOfCells()))))
pd = o.GetPointData()
for i in range(pd.GetNumberOfArrays()):
    a = pd.GetArray(i)
    print(a.GetName(), a.GetNumberOfComponents(), " ".join(repr(a.GetValue(k)) for k in range(a.GetNumberOfTuples())))
)PY";

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}

TEST(VtkWriters, VtiReadBackByVtkAndVolsig) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  const Dataset d = small_grid();
  for (bool compress : {true, false}) {
    SCOPED_TRACE(compress);
    io::WriteOptions o;
    o.compress = compress;
    o.step = 1;
    ScalarField extra;
    extra.name = "gm";
    extra.values = std::vector<float>(24, 7.5f);
    o.extra_arrays.push_back(extra);
    const fs::path f = dir / "g.vti";
    write_vti(d, f, o);
    const std::string text = read_text(f);
    EXPECT_NE(text.find("appended"), std::string::npos);
    EXPECT_EQ(text.find("vtkZLibDataCompressor") != std::string::npos, compress);
    const auto out = lines(python_ok(kDump, {f.string()}));
    ASSERT_EQ(out.size(), 3u);
    const std::vector<double> head = numbers(out[0]);
    const std::vector<double> want{4, 3, 2, 0.5, 2, 3, 1, -2, 0.5, 0, -1, 0, 1, 0, 0, 0, 0, 1};
    EXPECT_EQ(head, want);
    EXPECT_EQ(out[1].rfind("density 1 ", 0), 0u);
    const std::vector<double> vals = numbers(out[1].substr(10));
    ASSERT_EQ(vals.size(), 24u);
    for (std::size_t n = 0; n < 24; ++n) EXPECT_FLOAT_EQ(static_cast<float>(vals[n]), d.steps[1].values[n]);
    EXPECT_EQ(out[2].rfind("gm 1 7.5 7.5", 0), 0u);
    // Round trip through volsig.
    const Dataset back = read_vti(f, {});
    EXPECT_EQ(back.grid().dims, d.grid().dims);
    EXPECT_EQ(back.grid().origin, d.grid().origin);
    EXPECT_EQ(back.grid().spacing, d.grid().spacing);
    EXPECT_EQ(back.grid().direction, d.grid().direction);
    EXPECT_EQ(back.steps[0].name, "density");
    EXPECT_EQ(back.steps[0].values, d.steps[1].values);
  }
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find("volsig-tmp"), std::string::npos) << e.path();
}

TEST(VtkWriters, VtuReadBackByVtkAndVolsig) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  Dataset grid = small_grid();
  grid.grid().direction = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const fs::path f = dir / "g.vtu";
  write_vtu(grid, f, {});  // a structured dataset: 5 tets per cell
  const auto out = lines(python_ok(kDump, {f.string()}));
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(numbers(out[0]), (std::vector<double>{24, 5 * 3 * 2 * 1, 1}));
  const Dataset mesh = read_vtu(f, {});
  EXPECT_EQ(mesh.mesh().tets, grid_to_tets(grid.grid()).tets);
  EXPECT_EQ(mesh.steps[0].values, grid.steps[0].values);
  const fs::path f2 = dir / "again.vtu";  // vtu → vtu
  write_vtu(mesh, f2, {});
  const Dataset again = read_vtu(f2, {});
  EXPECT_EQ(again.mesh().points, mesh.mesh().points);
  EXPECT_EQ(again.mesh().tets, mesh.mesh().tets);
  EXPECT_EQ(again.steps[0].values, mesh.steps[0].values);
  const std::string vti = (dir / "m.vti").string();
  expect_error_naming([&] { write_vti(mesh, vti, {}); }, vti,
                      "cannot write an unstructured dataset as .vti");
  EXPECT_FALSE(fs::exists(vti));
  io::WriteOptions bad;
  bad.step = 5;
  const std::string out_file = (dir / "x.vtu").string();
  expect_error_naming([&] { write_vtu(mesh, out_file, bad); }, out_file, "step");
  EXPECT_FALSE(fs::exists(out_file));
}

// Vector arrays: interleaved components come back tuple by tuple in VTK, the first
// 3-component one is the active vectors, and formats holding one scalar refuse them.
TEST(VtkWriters, VectorArraysReadBackByVtk) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  const Dataset d = small_grid();
  io::WriteOptions o;
  io::VectorField uv{.name = "uv", .components = 2};
  io::VectorField velocity{.name = "velocity", .components = 3};
  for (int n = 0; n < 24; ++n) {
    uv.values.insert(uv.values.end(), {static_cast<float>(-n), 0.5f});
    for (int c = 0; c < 3; ++c) velocity.values.push_back(static_cast<float>(n) + 0.25f * static_cast<float>(c));
  }
  o.vector_arrays = {uv, velocity};  // the 2-component one first: it cannot be the vectors
  for (const char* name : {"v.vti", "v.vtu"}) {
    SCOPED_TRACE(name);
    const fs::path f = dir / name;
    io::write(d, f, o);
    const auto out = lines(python_ok(R"PY(
import sys, vtk
f = sys.argv[1]
r = vtk.vtkXMLImageDataReader() if f.endswith(".vti") else vtk.vtkXMLUnstructuredGridReader()
r.SetFileName(f); r.Update(); pd = r.GetOutput().GetPointData()
print(pd.GetVectors().GetName() if pd.GetVectors() else "none")
for name in ("uv", "velocity"):
    a = pd.GetArray(name)
    print(a.GetNumberOfComponents(), a.GetNumberOfTuples(), *[repr(x) for t in range(a.GetNumberOfTuples()) for x in a.GetTuple(t)])
)PY", {f.string()}));
    ASSERT_EQ(out.size(), 3u);
    EXPECT_EQ(out[0], "velocity");
    std::vector<double> want{2, 24};
    want.insert(want.end(), uv.values.begin(), uv.values.end());
    EXPECT_EQ(numbers(out[1]), want);
    want = {3, 24};
    want.insert(want.end(), velocity.values.begin(), velocity.values.end());
    EXPECT_EQ(numbers(out[2]), want);
  }
  for (const char* name : {"v.nrrd", "v.off"}) {
    const std::string f = (dir / name).string();
    expect_error_naming([&] { io::write(d, f, o); }, f, "uv: a 2-component array cannot be written to .");
    EXPECT_FALSE(fs::exists(f));
  }
  const std::string f = (dir / "bad.vti").string();
  io::WriteOptions bad;
  bad.vector_arrays = {velocity};
  bad.vector_arrays[0].values.pop_back();
  expect_error_naming([&] { io::write(d, f, bad); }, f, "velocity: expected 72 values (3 per sample), got 71");
  bad.vector_arrays[0] = {.name = "density", .components = 1, .values = std::vector<float>(24, 1.0f)};
  expect_error_naming([&] { io::write(d, f, bad); }, f, "density: extra and vector arrays need distinct");
  bad.vector_arrays[0] = {.name = "none", .components = 0};
  expect_error_naming([&] { io::write(d, f, bad); }, f, "none: expected at least 1 component, got 0");
  EXPECT_FALSE(fs::exists(f));
}

TEST(VtkWriters, PvdSeries) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  fs::create_directories(dir / "steps");
  python_ok(R"PY(
import sys, vtk
out = sys.argv[1]
for n, t in ((0, 2.5), (1, 0.5), (2, 1.5)):
    im = vtk.vtkImageData(); im.SetDimensions(3, 3, 3 if n != 2 else 3)
    a = vtk.vtkFloatArray(); a.SetName("v"); a.SetNumberOfTuples(27); a.Fill(10 * n)
    im.GetPointData().AddArray(a)
    w = vtk.vtkXMLImageDataWriter(); w.SetInputData(im); w.SetFileName("%s/steps/s%d.vti" % (out, n)); w.Write()
im = vtk.vtkImageData(); im.SetDimensions(3, 3, 4)
a = vtk.vtkFloatArray(); a.SetName("v"); a.SetNumberOfTuples(36); im.GetPointData().AddArray(a)
w = vtk.vtkXMLImageDataWriter(); w.SetInputData(im); w.SetFileName(out + "/steps/odd.vti"); w.Write()
)PY", {dir.path().string()});
  auto pvd = [](const std::vector<std::pair<double, std::string>>& e) {
    std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
    for (const auto& [t, f] : e)
      s += "<DataSet timestep=\"" + std::to_string(t) + "\" group=\"\" part=\"0\" file=\"" + f + "\"/>\n";
    return s + "</Collection>\n</VTKFile>\n";
  };
  const fs::path p = dir / "series.pvd";
  write_text(p, pvd({{2.5, "steps/s0.vti"}, {0.5, "steps/s1.vti"}, {1.5, "steps/s2.vti"}}));
  const Dataset d = read_pvd(p, {});
  ASSERT_EQ(d.steps.size(), 3u);
  const std::vector<double> times{0.5, 1.5, 2.5};
  const std::vector<float> values{10, 20, 0};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(d.steps[i].time, times[i]);
    EXPECT_EQ(d.steps[i].values[0], values[i]);
  }
  write_text(p, pvd({{0, "steps/s0.vti"}, {1, "steps/odd.vti"}}));
  expect_error_naming([&] { read_pvd(p, {}); }, "odd.vti", "dims");
  write_text(p, pvd({{0, "steps/s0.vti"}, {1, "steps/missing.vti"}}));
  expect_error_naming([&] { read_pvd(p, {}); }, "missing.vti");
  write_text(p, "<VTKFile type=\"Collection\"><Collection></Collection>");
  expect_error_naming([&] { read_pvd(p, {}); }, p.string());
  write_text(p, pvd({}));
  expect_error_naming([&] { read_pvd(p, {}); }, p.string(), "no DataSet");
}

}  // namespace
}  // namespace volsig::test
