// SPDX-License-Identifier: MIT
// Legacy .vtk reader: VTK-written fixtures (ASCII and BINARY, structured points,
// unstructured and structured grids), the real files of shared/data, broken input.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "io/formats.hpp"
#include "io/vtk_test_util.hpp"

namespace volsig::test {
namespace {

using io::detail::read_vtk_legacy;

const char* kLegacyFixtures = R"PY(
import sys, vtk
out = sys.argv[1]
im = vtk.vtkStructuredPoints(); im.SetDimensions(4, 3, 5); im.SetOrigin(-1, 0, 2); im.SetSpacing(1, 2, 0.5)
a = vtk.vtkUnsignedShortArray(); a.SetName("u16"); a.SetNumberOfTuples(60)
for n in range(60): a.SetValue(n, 1000 + 7 * n)
im.GetPointData().SetScalars(a)
b = vtk.vtkFloatArray(); b.SetName("half"); b.SetNumberOfTuples(60)
for n in range(60): b.SetValue(n, n * 0.5)
im.GetPointData().AddArray(b)
g = vtk.vtkUnstructuredGrid(); p = vtk.vtkPoints()
for q in [(0,0,0),(1,0,0),(0,1,0),(0,0,1),(1,1,1),(2,0,0),(2,1,0)]: p.InsertNextPoint(q)
g.SetPoints(p)
for ids in [(0,1,2,3),(1,2,3,4),(1,5,6,4)]: g.InsertNextCell(vtk.VTK_TETRA, 4, ids)
c = vtk.vtkDoubleArray(); c.SetName("cellval"); c.SetNumberOfTuples(3)
for n in range(3): c.SetValue(n, [2.0, 4.0, 9.0][n])
g.GetCellData().AddArray(c)
sg = vtk.vtkStructuredGrid(); sg.SetDimensions(3, 2, 2); sp = vtk.vtkPoints()
s = vtk.vtkFloatArray(); s.SetName("sum")
for k in range(2):
  for j in range(2):
    for i in range(3): sp.InsertNextPoint(i, j + 0.2 * i, k); s.InsertNextValue(i + j + k)
sg.SetPoints(sp); sg.GetPointData().SetScalars(s)
for obj, name, cls in ((im, "sp", vtk.vtkStructuredPointsWriter), (g, "ug", vtk.vtkUnstructuredGridWriter), (sg, "sg", vtk.vtkStructuredGridWriter)):
  for binary in (0, 1):
    w = cls(); w.SetInputData(obj); w.SetFileName("%s/%s_%d.vtk" % (out, name, binary))
    if binary: w.SetFileTypeToBinary()
    else: w.SetFileTypeToASCII()
    w.Write()
pd = vtk.vtkPolyData(); pd.SetPoints(p)
w = vtk.vtkPolyDataWriter(); w.SetInputData(pd); w.SetFileName(out + "/poly.vtk"); w.Write()
)PY";

TEST(VtkLegacy, FixturesAsciiAndBinary) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  python_ok(kLegacyFixtures, {dir.path().string()});
  for (int binary : {0, 1}) {
    SCOPED_TRACE(binary);
    const std::string b = std::to_string(binary);
    const Dataset sp = read_vtk_legacy(dir / ("sp_" + b + ".vtk"), {});
    ASSERT_TRUE(sp.structured());
    EXPECT_EQ(sp.grid().dims, (Index3{4, 3, 5}));
    EXPECT_EQ(sp.grid().origin, (Vec3{-1, 0, 2}));
    EXPECT_EQ(sp.grid().spacing, (Vec3{1, 2, 0.5}));
    EXPECT_EQ(sp.steps[0].name, "u16");
    EXPECT_EQ(sp.steps[0].original_type, ScalarType::u16);
    for (std::size_t n = 0; n < 60; ++n) ASSERT_FLOAT_EQ(sp.steps[0].values[n], 1000.0f + 7.0f * n);
    io::ReadOptions o;
    o.array = "half";
    const Dataset half = read_vtk_legacy(dir / ("sp_" + b + ".vtk"), o);
    for (std::size_t n = 0; n < 60; ++n) ASSERT_FLOAT_EQ(half.steps[0].values[n], 0.5f * n);

    const Dataset ug = read_vtk_legacy(dir / ("ug_" + b + ".vtk"), {});
    ASSERT_FALSE(ug.structured());
    EXPECT_EQ(ug.mesh().points.size(), 7u);
    EXPECT_EQ(ug.mesh().tets.size(), 3u);
    EXPECT_EQ(ug.steps[0].association, Association::cell_averaged);
    const std::vector<float> want{2, (2 + 4 + 9) / 3.0f, (2 + 4) / 2.0f, (2 + 4) / 2.0f,
                                  (4 + 9) / 2.0f, 9, 9};
    for (std::size_t n = 0; n < 7; ++n) EXPECT_FLOAT_EQ(ug.steps[0].values[n], want[n]) << n;

    const Dataset sg = read_vtk_legacy(dir / ("sg_" + b + ".vtk"), {});
    ASSERT_FALSE(sg.structured());
    EXPECT_EQ(sg.mesh().tets.size(), 5u * 2);
    for (std::size_t n = 0; n < 12; ++n) {
      const Vec3& p = sg.mesh().points[n];
      EXPECT_FLOAT_EQ(sg.steps[0].values[n],
                      static_cast<float>(p[0] + std::round(p[1] - 0.2 * p[0]) + p[2]));
    }
  }
  const std::string poly = (dir / "poly.vtk").string();
  expect_error_naming([&] { read_vtk_legacy(poly, {}); }, poly, "POLYDATA is not supported");
}

TEST(VtkLegacy, BrokenInputIsAnErrorNamingTheFile) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  python_ok(kLegacyFixtures, {dir.path().string()});
  const std::string empty = (dir / "empty.vtk").string();
  write_text(empty, "");
  expect_error_naming([&] { read_vtk_legacy(empty, {}); }, empty, "empty");
  const std::string junk = (dir / "junk.vtk").string();
  std::vector<unsigned char> bytes(3000);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<unsigned char>(i * 97 + 3);
  write_bytes(junk, bytes);
  expect_error_naming([&] { read_vtk_legacy(junk, {}); }, junk);
  for (const char* base : {"sp_0", "sp_1", "ug_0", "ug_1", "sg_0", "sg_1"}) {
    const std::string text = read_text(dir / (std::string(base) + ".vtk"));
    for (double frac : {0.2, 0.5, 0.8, 0.97}) {
      SCOPED_TRACE(std::string(base) + " " + std::to_string(frac));
      const std::string cut = (dir / (std::string("cut_") + base + ".vtk")).string();
      write_text(cut, text.substr(0, static_cast<std::size_t>(frac * static_cast<double>(text.size()))));
      expect_error_naming([&] { read_vtk_legacy(cut, {}); }, cut);
    }
    // Garbage in the middle of the data must not crash (an Error or, for ASCII, values).
    std::string mangled = text;
    for (std::size_t i = mangled.size() / 2; i < mangled.size() / 2 + 40 && i < mangled.size(); ++i)
      mangled[i] = static_cast<char>(i * 31);
    const std::string bad = (dir / (std::string("bad_") + base + ".vtk")).string();
    write_text(bad, mangled);
    try {
      read_vtk_legacy(bad, {});
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  // Wrong dimensions in the header: more samples than the file holds, and absurd ones.
  std::string text = read_text(dir / "sp_1.vtk");
  const auto at = text.find("DIMENSIONS 4 3 5");
  ASSERT_NE(at, std::string::npos);
  const std::string more = (dir / "more.vtk").string();
  write_text(more, std::string(text).replace(at, 16, "DIMENSIONS 4 3 9"));
  expect_error_naming([&] { read_vtk_legacy(more, {}); }, more);
  const std::string huge = (dir / "huge.vtk").string();
  write_text(huge, std::string(text).replace(at, 16, "DIMENSIONS 40000 30000 5000"));
  expect_error_naming([&] { read_vtk_legacy(huge, {}); }, huge, "refused before allocating");
  const std::string neg = (dir / "neg.vtk").string();
  write_text(neg, std::string(text).replace(at, 16, "DIMENSIONS 4 -3 5"));
  expect_error_naming([&] { read_vtk_legacy(neg, {}); }, neg);
  std::string ug = read_text(dir / "ug_1.vtk");
  const auto pts = ug.find("POINTS 7");
  ASSERT_NE(pts, std::string::npos);
  const std::string manypts = (dir / "manypts.vtk").string();
  write_text(manypts, ug.replace(pts, 8, "POINTS 700000000"));
  expect_error_naming([&] { read_vtk_legacy(manypts, {}); }, manypts, "POINTS");
}

TEST(VtkLegacy, RealData) {
  VOLSIG_REQUIRE_SHARED_DATA();
  const fs::path data = shared_data();
  const Dataset iron = read_vtk_legacy(data / "ironprot/ironProt.vtk", {});
  EXPECT_EQ(iron.grid().dims, (Index3{68, 68, 68}));
  EXPECT_EQ(iron.grid().spacing, (Vec3{1, 1, 1}));
  EXPECT_EQ(iron.steps[0].original_type, ScalarType::u8);
  EXPECT_EQ(iron.steps[0].original.min, 0);
  EXPECT_EQ(iron.steps[0].original.max, 255);

  const Dataset car = read_vtk_legacy(data / "carotid/carotid.vtk", {});
  EXPECT_EQ(car.grid().dims, (Index3{76, 49, 45}));
  EXPECT_EQ(car.grid().origin, (Vec3{100, 80, 1}));
  EXPECT_EQ(car.steps[0].name, "scalars");
  EXPECT_EQ(car.steps[0].stats.min, 0);
  EXPECT_EQ(car.steps[0].stats.max, 580);

  const Dataset post = read_vtk_legacy(data / "loxpost_tets/post.vtk", {});
  EXPECT_EQ(post.mesh().points.size(), 2288u);
  EXPECT_EQ(post.mesh().tets.size(), 8750u);
  EXPECT_EQ(post.steps[0].name, "Pressure");
  EXPECT_NEAR(post.steps[0].stats.min, 0.35537, 5e-6);
  EXPECT_NEAR(post.steps[0].stats.max, 1.64124, 5e-6);

  // velocity (3 components) comes first in the file; the first scalar is vel_norm.
  const Dataset cyl = read_vtk_legacy(data / "cylinder_tets/CylinderLinear.vtk", {});
  EXPECT_EQ(cyl.mesh().points.size(), 465u);
  EXPECT_EQ(cyl.mesh().tets.size(), 1522u);
  EXPECT_EQ(cyl.steps[0].name, "vel_norm");
  EXPECT_EQ(cyl.steps[0].original_type, ScalarType::f64);
  EXPECT_NEAR(cyl.steps[0].stats.min, 0, 5e-5);
  EXPECT_NEAR(cyl.steps[0].stats.max, 1.0044, 5e-5);

  const Dataset tm = read_vtk_legacy(data / "tetramesh_small/tetraMesh.vtk", {});
  EXPECT_EQ(tm.mesh().points.size(), 55u);
  EXPECT_EQ(tm.mesh().tets.size(), 160u);
  EXPECT_EQ(tm.steps[0].original_type, ScalarType::i32);
  EXPECT_EQ(tm.steps[0].stats.min, 0);
  EXPECT_EQ(tm.steps[0].stats.max, 4);
  std::size_t negative = 0;
  for (const Tet& t : tm.mesh().tets) negative += signed_volume(tm.mesh(), t) < 0;
  EXPECT_EQ(negative, 80u);  // orientation kept as in the file
}

// Real binary unstructured grids with bytes changed at random, in the cell list and
// anywhere: one file in five crashed VTK's reader (vtkCellArray::AppendLegacyFormat,
// vtkUnstructuredGridReader::ReadMeshSimple) before volsig walked the cells first. Each
// must now read, or be an Error naming the file; a crash ends this test.
TEST(VtkLegacy, DamagedCellListsAreErrorsNotCrashes) {
  VOLSIG_REQUIRE_SHARED_DATA();
  TempDir dir;
  std::mt19937 rng(20261217);
  int errors = 0, reads = 0;
  for (const char* name : {"cylinder_tets/CylinderLinear.vtk", "loxpost_tets/post.vtk"}) {
    const std::string bytes = read_text(shared_data() / name);
    const std::size_t cells = bytes.find("CELLS");
    ASSERT_NE(cells, std::string::npos);
    for (int trial = 0; trial < 150; ++trial) {
      std::string damaged = bytes;
      const std::size_t from = trial % 2 == 0 ? cells : 0;
      const int edits = 1 + static_cast<int>(rng() % 8);
      for (int e = 0; e < edits; ++e)
        damaged[from + rng() % (damaged.size() - from)] = static_cast<char>(rng() & 0xff);
      const std::string f = (dir / ("damaged_" + std::to_string(trial) + ".vtk")).string();
      write_text(f, damaged);
      try {
        read_vtk_legacy(f, {});
        ++reads;
      } catch (const Error& e) {
        ++errors;
        EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
      }
    }
  }
  EXPECT_GT(errors, 100) << "most damage is caught";
  EXPECT_GT(reads, 0) << "damage to the values alone still reads";
}

// A polyhedron's points are a face stream VTK decomposes as it reads the cells: one whose
// stream runs past its cell made vtkUnstructuredGrid::SetCells read beyond the array (a
// crash, found by fuzz_read_vtk). It is refused before VTK reads, as volsig reads no
// polyhedra; the message is the walk's (CELL_TYPES), not the converter's after VTK.
TEST(VtkLegacy, PolyhedraAreRefusedBeforeVtkDecomposesThem) {
  TempDir dir;
  std::string text = "# vtk DataFile Version 4.2\nvtk output\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 60 float\n";
  for (int i = 0; i < 60; ++i) text += std::to_string(i % 4) + " " + std::to_string(i / 4 % 4) + " " + std::to_string(i / 16) + "\n";
  // Faces: 59, the first of 59 points, in a cell of four values.
  text += "CELLS 1 5\n4 59 59 59 59\nCELL_TYPES 1\n42\n";
  const std::string f = (dir / "polyhedron.vtk").string();
  write_text(f, text);
  expect_error_naming([&] { read_vtk_legacy(f, {}); }, f, "CELL_TYPES: cell 0 is a polyhedron");
}

// The walk accepts what VTK 9.1 writes: the 5.1 layout (OFFSETS, CONNECTIVITY) and the
// 4.2 one (counts and points), ASCII and BINARY, with a FIELD block and METADATA.
TEST(VtkLegacy, EveryLayoutVtkWritesStillReads) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  for (const char* version : {"51", "42"})
    for (const char* encoding : {"ascii", "binary"}) {
      SCOPED_TRACE(std::string(version) + " " + encoding);
      const std::string f = (dir / (std::string("mesh_") + version + encoding + ".vtk")).string();
      python_ok(R"PY(
import sys, vtk
img = vtk.vtkImageData(); img.SetDimensions(4, 3, 3)
tets = vtk.vtkDataSetTriangleFilter(); tets.SetInputData(img); tets.Update()
g = tets.GetOutput()
f = vtk.vtkFloatArray(); f.SetName("f")
for i in range(g.GetNumberOfPoints()): f.InsertNextValue(g.GetPoint(i)[0])
g.GetPointData().AddArray(f)
v = vtk.vtkDoubleArray(); v.SetName("v"); v.SetNumberOfComponents(3); v.SetNumberOfTuples(g.GetNumberOfPoints()); v.Fill(1.0)
v.SetComponentName(0, "vx")  # written as METADATA
g.GetPointData().AddArray(v)
fd = vtk.vtkIntArray(); fd.SetName("Properties"); fd.InsertNextValue(7); g.GetFieldData().AddArray(fd)
w = vtk.vtkUnstructuredGridWriter(); w.SetInputData(g); w.SetFileName(sys.argv[1])
w.SetFileVersion(int(sys.argv[2]))
(w.SetFileTypeToBinary if sys.argv[3] == "binary" else w.SetFileTypeToASCII)()
w.Write()
)PY", {f, version, encoding});
      const Dataset d = read_vtk_legacy(f, {});
      EXPECT_EQ(d.mesh().points.size(), 36u);
      EXPECT_EQ(d.mesh().tets.size(), 12u * 5u);  // 3 × 2 × 2 voxels, 5 tets each
    }
}

// Grids VTK writes with a dataset-level FIELD block (and, in 4.2, a blank title line),
// ASCII and BINARY: the walk passes them, and the damaged ones are errors. A FIELD block
// that does not read made vtkStructuredPointsReader and vtkStructuredGridReader call
// Delete() on the null field data they got back (a crash, found by fuzzing).
TEST(VtkLegacy, GridFieldBlocksReadAndDamagedOnesAreErrorsNotCrashes) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  python_ok(R"PY(
import sys, vtk
out = sys.argv[1]
im = vtk.vtkStructuredPoints(); im.SetDimensions(4, 3, 2)
a = vtk.vtkFloatArray(); a.SetName("f"); a.SetNumberOfTuples(24)
for n in range(24): a.SetValue(n, n * 0.25)
im.GetPointData().SetScalars(a)
sg = vtk.vtkStructuredGrid(); sg.SetDimensions(4, 3, 2); sp = vtk.vtkPoints()
for k in range(2):
  for j in range(3):
    for i in range(4): sp.InsertNextPoint(i, j + 0.1 * i, k)
sg.SetPoints(sp); sg.GetPointData().SetScalars(a)
for obj in (im, sg):
  fd = vtk.vtkIntArray(); fd.SetName("Properties"); fd.SetNumberOfComponents(2)
  fd.InsertNextTuple2(7, 8); fd.InsertNextTuple2(9, 10); obj.GetFieldData().AddArray(fd)
  t = vtk.vtkDoubleArray(); t.SetName("TIME"); t.InsertNextValue(1.5); obj.GetFieldData().AddArray(t)
for obj, name, cls in ((im, "sp", vtk.vtkStructuredPointsWriter), (sg, "sg", vtk.vtkStructuredGridWriter)):
  for version in (51, 42):
    for binary in (0, 1):
      w = cls(); w.SetInputData(obj); w.SetFileVersion(version); w.SetHeader("")
      w.SetFileName("%s/%s_%d_%d.vtk" % (out, name, version, binary))
      (w.SetFileTypeToBinary if binary else w.SetFileTypeToASCII)()
      w.Write()
)PY", {dir.path().string()});
  for (const char* base : {"sp_51_0", "sp_51_1", "sp_42_0", "sp_42_1", "sg_51_0", "sg_51_1", "sg_42_0", "sg_42_1"}) {
    SCOPED_TRACE(base);
    const std::string text = read_text(dir / (std::string(base) + ".vtk"));
    const std::string good = (dir / (std::string(base) + ".vtk")).string();
    const Dataset d = read_vtk_legacy(good, {});
    EXPECT_EQ(d.sample_count(), 24u);
    const auto field = text.find("FIELD FieldData 2");
    ASSERT_NE(field, std::string::npos);
    const auto array = text.find("Properties 2 2 int", field);
    ASSERT_NE(array, std::string::npos);
    auto damaged = [&](const std::string& tag, std::string bytes, const std::string& expect) {
      const std::string f = (dir / (std::string(base) + "_" + tag + ".vtk")).string();
      write_text(f, bytes);
      expect_error_naming([&] { read_vtk_legacy(f, {}); }, f, expect);
    };
    // A type VTK's ReadArray does not know: it returns no array, and the field data is null.
    damaged("type", std::string(text).replace(array, 18, "Properties 2 2 ijk"), "FIELD");
    // One array more than the block holds: the next keyword is read as an array.
    damaged("count", std::string(text).replace(field, 17, "FIELD FieldData 3"), "FIELD");
    // A keyword the grid's reader does not know.
    damaged("keyword", std::string(text).replace(field, 5, "FIELX"), "FIELX");
    // Sizes behind the FIELD block are checked too.
    const auto dims = text.find("DIMENSIONS 4 3 2");
    ASSERT_NE(dims, std::string::npos);
    ASSERT_GT(dims, field);
    damaged("dims", std::string(text).replace(dims, 16, "DIMENSIONS 4000 3000 2000"), "DIMENSIONS");
    // Text after a keyword's values, which VTK reads as the next keyword (fuzzing: a FIELD
    // block begun inside the DIMENSIONS line).
    damaged("glued", std::string(text).replace(dims, 16, "DIMENSIONS 4 3 2FieldData 1 1"), "DIMENSIONS");
  }
}

}  // namespace
}  // namespace volsig::test
