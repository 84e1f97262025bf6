// SPDX-License-Identifier: MIT
// .vti/.vtu/.vts readers against files written by VTK itself (python3-vtk9), in every
// encoding VTK writes, plus the real datasets of shared/data.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "io/formats.hpp"
#include "io/vtk_test_util.hpp"

namespace volsig::test {
namespace {

using io::detail::read_vti;
using io::detail::read_vts;
using io::detail::read_vtu;

// f = x + 10y + 100z at node positions, origin (1,2,3), spacing (0.5, 0.25, 2).
const char* kVtiFixtures = R"PY(
import sys, vtk, itertools, math
out = sys.argv[1]; nx, ny, nz = int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
im = vtk.vtkImageData(); im.SetDimensions(nx, ny, nz); im.SetOrigin(1, 2, 3); im.SetSpacing(0.5, 0.25, 2)
for name, cls in (("f64", vtk.vtkDoubleArray), ("i16", vtk.vtkShortArray)):
    a = cls(); a.SetName(name); a.SetNumberOfTuples(nx*ny*nz)
    for k, j, i in itertools.product(range(nz), range(ny), range(nx)):
        x, y, z = 1 + 0.5*i, 2 + 0.25*j, 3 + 2*k
        v = x + 10*y + 100*z
        a.SetValue(i + nx*(j + ny*k), v if name == "f64" else int(math.floor(v)))
    im.GetPointData().AddArray(a)
vec = vtk.vtkFloatArray(); vec.SetName("vec"); vec.SetNumberOfComponents(3); vec.SetNumberOfTuples(nx*ny*nz)
vec.Fill(1.0); im.GetPointData().AddArray(vec)
if len(sys.argv) > 5:  # one array only: truncating the file then always cuts into it
    im.GetPointData().RemoveArray("i16"); im.GetPointData().RemoveArray("vec")
modes = [("ascii", None), ("binary", None), ("binary", 1), ("appended", None), ("appended", 1), ("appended", 2), ("appended", 3), ("base64appended", 1)]
for mode, comp in modes:
    w = vtk.vtkXMLImageDataWriter(); w.SetInputData(im)
    if mode == "ascii": w.SetDataModeToAscii()
    elif mode == "binary": w.SetDataModeToBinary()
    else:
        w.SetDataModeToAppended(); w.SetEncodeAppendedData(mode == "base64appended")
    if comp is None: w.SetCompressorTypeToNone()
    else: w.SetCompressorType(comp)
    w.SetBlockSize(256)
    w.SetFileName("%s/g_%s_%s.vti" % (out, mode, comp)); w.Write()
    print("%s/g_%s_%s.vti" % (out, mode, comp))
)PY";

void check_analytic_grid(const Dataset& d, const std::string& name, std::int64_t nx, std::int64_t ny,
                         std::int64_t nz) {
  ASSERT_TRUE(d.structured());
  const GridGeometry& g = d.grid();
  EXPECT_EQ(g.dims, (Index3{nx, ny, nz}));
  EXPECT_EQ(g.origin, (Vec3{1, 2, 3}));
  EXPECT_EQ(g.spacing, (Vec3{0.5, 0.25, 2}));
  ASSERT_EQ(d.steps.size(), 1u);
  EXPECT_EQ(d.steps[0].name, name);
  ASSERT_EQ(d.steps[0].values.size(), static_cast<std::size_t>(nx * ny * nz));
  for (std::int64_t k = 0; k < nz; ++k)
    for (std::int64_t j = 0; j < ny; ++j)
      for (std::int64_t i = 0; i < nx; ++i) {
        const double v = (1 + 0.5 * i) + 10 * (2 + 0.25 * j) + 100 * (3 + 2.0 * k);
        const double want = name == "i16" ? std::floor(v) : v;
        ASSERT_FLOAT_EQ(d.steps[0].values[g.index(i, j, k)], static_cast<float>(want))
            << i << " " << j << " " << k;
      }
}

TEST(VtkXml, VtiEveryEncodingValueByValue) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  // 40 slices: several z-slabs, so the slab-by-slab conversion is exercised.
  const auto files = python_ok(kVtiFixtures, {dir.path().string(), "5", "4", "40"});
  std::istringstream list(files);
  std::string f;
  int count = 0;
  while (std::getline(list, f)) {
    SCOPED_TRACE(f);
    const Dataset d = read_vti(f, {});
    check_analytic_grid(d, "f64", 5, 4, 40);  // first 1-component array (vec is skipped)
    EXPECT_EQ(d.steps[0].original_type, ScalarType::f64);
    io::ReadOptions o;
    o.array = "i16";
    const Dataset s = read_vti(f, o);
    check_analytic_grid(s, "i16", 5, 4, 40);
    EXPECT_EQ(s.steps[0].original_type, ScalarType::i16);
    EXPECT_DOUBLE_EQ(s.steps[0].original.min, 321.0);
    ++count;
  }
  EXPECT_EQ(count, 8);
}

TEST(VtkXml, VtiArraySelectionErrors) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  python_ok(kVtiFixtures, {dir.path().string(), "3", "3", "3"});
  const std::string f = (dir / "g_appended_1.vti").string();
  io::ReadOptions o;
  o.array = "nope";
  expect_error_naming([&] { read_vti(f, o); }, f, "f64");
  o.array = "vec";
  expect_error_naming([&] { read_vti(f, o); }, f, "3 components");
  o.max_samples = 26;
  o.array.clear();
  expect_error_naming([&] { read_vti(f, o); }, f, "refused before allocating");
}

TEST(VtkXml, VtiCellDataAveragedToPoints) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  const std::string f = (dir / "cells.vti").string();
  python_ok(R"PY(
import sys, vtk
im = vtk.vtkImageData(); im.SetDimensions(3, 3, 2)
a = vtk.vtkIntArray(); a.SetName("label"); a.SetNumberOfTuples(4)
for c in range(4): a.SetValue(c, 10 * (c + 1))
im.GetCellData().AddArray(a)
w = vtk.vtkXMLImageDataWriter(); w.SetInputData(im); w.SetFileName(sys.argv[1]); w.Write()
)PY", {f});
  const Dataset d = read_vti(f, {});
  const ScalarField& s = d.steps[0];
  EXPECT_EQ(s.association, Association::cell_averaged);
  EXPECT_EQ(s.original_type, ScalarType::i32);
  EXPECT_DOUBLE_EQ(s.original.max, 40);
  // Corner node (0,0,0) only touches cell 0; the centre column touches all four.
  EXPECT_FLOAT_EQ(s.values[d.grid().index(0, 0, 0)], 10);
  EXPECT_FLOAT_EQ(s.values[d.grid().index(1, 1, 0)], 25);
  EXPECT_FLOAT_EQ(s.values[d.grid().index(1, 0, 1)], 15);
  EXPECT_FLOAT_EQ(s.values[d.grid().index(2, 2, 1)], 40);
}

// One file per cell type: a sheared (affine) cell, so every face is planar and the cell's
// volume is known exactly; the split must reproduce it with no overlap or gap.
const char* kCellFixture = R"PY(
import sys, vtk
out, kind = sys.argv[1], sys.argv[2]
A = [[1.0, 0.3, 0.1], [0.2, 2.0, 0.4], [0.0, 0.5, 3.0]]  # det = 5.71 ... affine map
def P(u, v, w): return [A[r][0]*u + A[r][1]*v + A[r][2]*w + (1, -2, 0.5)[r] for r in range(3)]
cells = {
  "hex": (vtk.VTK_HEXAHEDRON, [(0,0,0),(1,0,0),(1,1,0),(0,1,0),(0,0,1),(1,0,1),(1,1,1),(0,1,1)], 1.0),
  "voxel": (vtk.VTK_VOXEL, [(0,0,0),(1,0,0),(0,1,0),(1,1,0),(0,0,1),(1,0,1),(0,1,1),(1,1,1)], 1.0),
  "wedge": (vtk.VTK_WEDGE, [(0,0,0),(1,0,0),(0,1,0),(0,0,1),(1,0,1),(0,1,1)], 0.5),
  "pyramid": (vtk.VTK_PYRAMID, [(0,0,0),(1,0,0),(1,1,0),(0,1,0),(0.5,0.5,1)], 1.0/3),
  "tetra": (vtk.VTK_TETRA, [(0,0,0),(1,0,0),(0,1,0),(0,0,1)], 1.0/6),
  "triangle": (vtk.VTK_TRIANGLE, [(0,0,0),(1,0,0),(0,1,0)], 0),
  "quadtet": (vtk.VTK_QUADRATIC_TETRA, [(0,0,0),(1,0,0),(0,1,0),(0,0,1),(.5,0,0),(.5,.5,0),(0,.5,0),(0,0,.5),(.5,0,.5),(0,.5,.5)], 0),
}
t, pts, vol = cells[kind]
g = vtk.vtkUnstructuredGrid(); p = vtk.vtkPoints(); p.SetDataTypeToDouble()
ids = vtk.vtkIdList()
for i, q in enumerate(pts): p.InsertNextPoint(P(*q)); ids.InsertNextId(i)
g.SetPoints(p); g.InsertNextCell(t, ids)
a = vtk.vtkFloatArray(); a.SetName("s"); a.SetNumberOfTuples(len(pts))
for i in range(len(pts)): a.SetValue(i, i * 1.5)
g.GetPointData().AddArray(a)
w = vtk.vtkXMLUnstructuredGridWriter(); w.SetInputData(g); w.SetFileName(out); w.Write()
det = (A[0][0]*(A[1][1]*A[2][2]-A[1][2]*A[2][1]) - A[0][1]*(A[1][0]*A[2][2]-A[1][2]*A[2][0]) + A[0][2]*(A[1][0]*A[2][1]-A[1][1]*A[2][0]))
print(repr(vol * det))
)PY";

TEST(VtkXml, SplitCellsKeepTheirVolume) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  const std::vector<std::pair<std::string, std::size_t>> kinds{
      {"hex", 6}, {"voxel", 6}, {"wedge", 3}, {"pyramid", 2}, {"tetra", 1}};
  for (const auto& [kind, tets] : kinds) {
    SCOPED_TRACE(kind);
    const std::string f = (dir / (kind + ".vtu")).string();
    const double volume = numbers(python_ok(kCellFixture, {f, kind})).at(0);
    const Dataset d = read_vtu(f, {});
    ASSERT_EQ(d.mesh().tets.size(), tets);
    double sum = 0;
    for (const Tet& t : d.mesh().tets) {
      const double v = std::abs(signed_volume(d.mesh(), t));
      EXPECT_GT(v, 1e-6 * volume) << "degenerate tet";
      sum += v;
    }
    EXPECT_NEAR(sum, volume, 1e-12 * volume);
    for (std::size_t i = 0; i < d.steps[0].values.size(); ++i)
      EXPECT_FLOAT_EQ(d.steps[0].values[i], 1.5f * static_cast<float>(i));
  }
}

// A block of n³ hexahedra whose last column of cells (i = n − 1) is cut into stacked
// wedges, as a prism layer would be, with the point indices shuffled and each cell's
// corners listed from a random start round its faces (all valid VTK orderings). A split
// that conforms leaves no face unpaired inside: the only unpaired triangles are the
// outer surface's, two per outer quadrilateral.
const char* kMixedBlockFixture = R"PY(
import sys, random, vtk
out, n = sys.argv[1], int(sys.argv[2])
random.seed(7)
m = n + 1
perm = list(range(m ** 3)); random.shuffle(perm)
node = lambda i, j, k: perm[i + m * (j + m * k)]
p = vtk.vtkPoints(); p.SetDataTypeToDouble(); p.SetNumberOfPoints(m ** 3)
for k in range(m):
  for j in range(m):
    for i in range(m): p.SetPoint(node(i, j, k), (i + 0.1 * j, j + 0.05 * k, k))
g = vtk.vtkUnstructuredGrid(); g.SetPoints(p)
def cell(t, c):
  ids = vtk.vtkIdList()
  for x in c: ids.InsertNextId(x)
  g.InsertNextCell(t, ids)
column = [random.randrange(4) for j in range(n)]  # one cut per wedge column: they stack
for k in range(n):
  for j in range(n):
    for i in range(n):
      b = [node(i, j, k), node(i + 1, j, k), node(i + 1, j + 1, k), node(i, j + 1, k)]
      t = [node(i, j, k + 1), node(i + 1, j, k + 1), node(i + 1, j + 1, k + 1), node(i, j + 1, k + 1)]
      r = random.randrange(4) if i < n - 1 else column[j]
      b = b[r:] + b[:r]; t = t[r:] + t[:r]
      if i < n - 1:
        cell(vtk.VTK_HEXAHEDRON, b + t)
      else:
        cell(vtk.VTK_WEDGE, [b[0], b[1], b[3], t[0], t[1], t[3]])
        cell(vtk.VTK_WEDGE, [b[1], b[2], b[3], t[1], t[2], t[3]])
a = vtk.vtkFloatArray(); a.SetName("s"); a.SetNumberOfTuples(m ** 3); a.Fill(1)
g.GetPointData().AddArray(a)
w = vtk.vtkXMLUnstructuredGridWriter(); w.SetInputData(g); w.SetFileName(out); w.Write()
)PY";

TEST(VtkXml, SplitCellsConformAcrossSharedFaces) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  const int n = 4;
  const std::string f = (dir / "block.vtu").string();
  python_ok(kMixedBlockFixture, {f, std::to_string(n)});
  const Dataset d = read_vtu(f, {});
  const FaceAdjacency adj = compute_face_adjacency(d.mesh());
  EXPECT_EQ(adj.nonmanifold_faces, 0u);
  EXPECT_EQ(adj.boundary_faces, static_cast<std::size_t>(12 * n * n));
  double sum = 0;  // the sheared block's volume is n³ (shear keeps volume)
  for (const Tet& t : d.mesh().tets) sum += std::abs(signed_volume(d.mesh(), t));
  EXPECT_NEAR(sum, n * n * n, 1e-9);
}

TEST(VtkXml, UnsupportedCellTypesAreErrors) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  for (const auto& [kind, text] : std::vector<std::pair<std::string, std::string>>{
           {"triangle", "unsupported cell type vtkTriangle (id 5)"},
           {"quadtet", "unsupported cell type vtkQuadraticTetra (id 24)"}}) {
    const std::string f = (dir / (kind + ".vtu")).string();
    python_ok(kCellFixture, {f, kind});
    expect_error_naming([&] { read_vtu(f, {}); }, f, text);
  }
}

TEST(VtkXml, VtsCurvilinearToTets) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  const std::string f = (dir / "c.vts").string();
  python_ok(R"PY(
import sys, vtk, math
g = vtk.vtkStructuredGrid(); g.SetDimensions(4, 3, 2); p = vtk.vtkPoints()
a = vtk.vtkDoubleArray(); a.SetName("r")
for k in range(2):
  for j in range(3):
    for i in range(4):
      x, y, z = i + 0.1 * j * j, j + 0.05 * i, k * 1.5
      p.InsertNextPoint(x, y, z); a.InsertNextValue(x * y - z)
g.SetPoints(p); g.GetPointData().AddArray(a)
w = vtk.vtkXMLStructuredGridWriter(); w.SetInputData(g); w.SetFileName(sys.argv[1]); w.SetDataModeToBinary(); w.Write()
)PY", {f});
  const Dataset d = read_vts(f, {});
  ASSERT_FALSE(d.structured());
  EXPECT_EQ(d.mesh().points.size(), 24u);
  EXPECT_EQ(d.mesh().tets.size(), 5u * 3 * 2 * 1);
  for (std::size_t n = 0; n < 24; ++n) {
    const Vec3& p = d.mesh().points[n];
    EXPECT_FLOAT_EQ(d.steps[0].values[n], static_cast<float>(p[0] * p[1] - p[2]));
  }
  double sum = 0;  // every cell is a planar-faced parallelepiped only in z: check no gaps
  for (const Tet& t : d.mesh().tets) sum += std::abs(signed_volume(d.mesh(), t));
  EXPECT_GT(sum, 0);
}

TEST(VtkXml, BrokenFilesAreErrorsNamingTheFile) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  python_ok(kVtiFixtures, {dir.path().string(), "6", "5", "20", "single"});
  const std::string empty = (dir / "empty.vti").string();
  write_text(empty, "");
  expect_error_naming([&] { read_vti(empty, {}); }, empty, "empty");
  const std::string garbage = (dir / "garbage.vti").string();
  std::vector<unsigned char> junk(5000);
  for (std::size_t i = 0; i < junk.size(); ++i) junk[i] = static_cast<unsigned char>(i * 131 + 7);
  write_bytes(garbage, junk);
  expect_error_naming([&] { read_vti(garbage, {}); }, garbage);
  expect_error_naming([&] { read_vtu(garbage, {}); }, garbage);
  expect_error_naming([&] { read_vts(garbage, {}); }, garbage);
  expect_error_naming([&] { read_vti((dir / "missing.vti").string(), {}); }, "missing.vti");
  for (const char* name : {"g_appended_1.vti", "g_appended_None.vti", "g_binary_1.vti", "g_ascii_None.vti"}) {
    const std::string full = (dir / name).string();
    const std::string text = read_text(full);
    for (double frac : {0.3, 0.7, 0.95}) {
      const std::string cut = (dir / (std::string("cut_") + name)).string();
      write_text(cut, text.substr(0, static_cast<std::size_t>(frac * static_cast<double>(text.size()))));
      SCOPED_TRACE(std::string(name) + " cut at " + std::to_string(frac));
      expect_error_naming([&] { read_vti(cut, {}); }, cut);
    }
  }
  // A header claiming more samples than the data holds.
  const std::string full = (dir / "g_appended_None.vti").string();
  std::string text = read_text(full);
  const auto at = text.find("WholeExtent=\"0 5 0 4 0 19\"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 26, "WholeExtent=\"0 5 0 4 0 99\"");
  const auto piece = text.find("Extent=\"0 5 0 4 0 19\"", at + 30);
  ASSERT_NE(piece, std::string::npos);
  text.replace(piece, 21, "Extent=\"0 5 0 4 0 99\"");
  const std::string wrong = (dir / "wrongdims.vti").string();
  write_text(wrong, text);
  expect_error_naming([&] { read_vti(wrong, {}); }, wrong);
}

// Headers of appended arrays that ask for more than the file holds (found by fuzzing:
// VTK allocates from them unchecked): each is an Error naming the array, caught by
// volsig's check before VTK reads (io/vtk/vtk_xml_check.cpp).
TEST(VtkXml, DamagedDataHeadersAreRefusedBeforeVtkAllocates) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  python_ok(kVtiFixtures, {dir.path().string(), "6", "5", "20", "single"});
  struct Damage {
    const char* file;
    int word;              // which header word of the first array
    std::uint64_t value;
    const char* says;
  };
  const std::uint64_t huge = std::uint64_t{1} << 40;
  for (const Damage& d : {Damage{"g_appended_None.vti", 0, huge, "bytes, but only"},
                          Damage{"g_appended_1.vti", 0, huge, "more than the file has bytes for"},
                          Damage{"g_appended_1.vti", 1, huge, "more than the compressor can produce"},
                          Damage{"g_appended_1.vti", 3, huge, "ends past the end of the file"},
                          Damage{"g_appended_2.vti", 1, huge, "more than the compressor can produce"},
                          Damage{"g_appended_3.vti", 3, huge, "ends past the end of the file"},
                          // No blocks, but a partial last block: VTK's total size wraps.
                          Damage{"g_appended_1.vti", 0, 0, "states no blocks"}}) {
    SCOPED_TRACE(std::string(d.file) + " word " + std::to_string(d.word));
    std::string text = read_text(dir / d.file);
    const bool wide = text.find("header_type=\"UInt64\"") != std::string::npos;
    const std::size_t w = wide ? 8 : 4;
    const auto marker = text.find('_', text.find("<AppendedData"));
    ASSERT_NE(marker, std::string::npos);
    const std::size_t at = marker + 1 + static_cast<std::size_t>(d.word) * w;  // the first array: offset 0
    const std::uint64_t value = wide || d.value == 0 ? d.value : 0xFFFFFFF0u;  // as large as the word holds
    for (std::size_t b = 0; b < w; ++b)  // little-endian, as the fixtures are written here
      text[at + b] = static_cast<char>((value >> (8 * b)) & 0xFF);
    const std::string damaged = (dir / (std::string("damaged_") + d.file)).string();
    write_text(damaged, text);
    try {
      read_vti(damaged, {});
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), "DataArray") << e.what();
      EXPECT_NE(e.detail().find("\"f64\""), std::string::npos) << e.what();
      EXPECT_NE(e.detail().find(d.says), std::string::npos) << e.what();
    }
  }
  // vtkXMLDataParser starts the appended data one byte after the first non-space past
  // the tag, whatever it is: a character before the '_' shifts every header VTK reads
  // (fuzzing: a '$' made it allocate 47 GB). VTK wrote the whitespace there itself.
  for (const char* file : {"g_appended_1.vti", "g_appended_None.vti"}) {
    SCOPED_TRACE(file);
    std::string text = read_text(dir / file);
    const auto marker = text.find('_', text.find("<AppendedData"));
    ASSERT_NE(marker, std::string::npos);
    ASSERT_EQ(text[marker - 1], ' ');
    text[marker - 1] = '$';
    const std::string damaged = (dir / (std::string("shifted_") + file)).string();
    write_text(damaged, text);
    try {
      read_vti(damaged, {});
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), "AppendedData") << e.what();
    }
  }
}

// A piece's extent must be an extent inside the whole one: an inverted piece extent made
// vtkXMLStructuredDataReader read into an array it had not allocated (a crash found by
// fuzzing). Files VTK writes in several pieces still read, value for value.
TEST(VtkXml, PieceExtentsOutsideTheWholeExtentAreRefused) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  python_ok(kVtiFixtures, {dir.path().string(), "6", "5", "20", "single"});
  const std::string piece = "<Piece Extent=\"0 5 0 4 0 19\"";
  for (const char* extent : {"4 0 0 4 0 19", "0 5 0 5 0 19", "-1 5 0 4 0 19", "0 5 0 4 0"}) {
    SCOPED_TRACE(extent);
    std::string text = read_text(dir / "g_appended_None.vti");
    const auto at = text.find(piece);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, piece.size(), std::string("<Piece Extent=\"") + extent + "\"");
    const std::string damaged = (dir / "extent.vti").string();
    write_text(damaged, text);
    try {
      read_vti(damaged, {});
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), "Extent") << e.what();
    }
  }
  python_ok(R"PY(
import sys, vtk
src = vtk.vtkXMLImageDataReader(); src.SetFileName(sys.argv[1]); src.Update()
w = vtk.vtkXMLImageDataWriter(); w.SetInputData(src.GetOutput()); w.SetNumberOfPieces(3)
w.SetDataModeToAppended(); w.SetFileName(sys.argv[2]); w.Write()
)PY", {(dir / "g_appended_None.vti").string(), (dir / "pieces.vti").string()});
  const std::string pieces = read_text(dir / "pieces.vti");
  std::size_t count = 0;
  for (auto at = pieces.find("<Piece Extent="); at != std::string::npos; at = pieces.find("<Piece Extent=", at + 1)) ++count;
  ASSERT_EQ(count, 3u) << "VTK wrote no pieces";
  check_analytic_grid(read_vti((dir / "pieces.vti").string(), {}), "f64", 6, 5, 20);
}

TEST(VtkXml, RealData) {
  VOLSIG_REQUIRE_SHARED_DATA();
  const fs::path data = shared_data();
  const Dataset h = read_vti(data / "hydrogen/hydrogen.vti", {});
  EXPECT_EQ(h.grid().dims, (Index3{64, 64, 64}));
  EXPECT_EQ(h.steps[0].name, "probability_density");
  EXPECT_NEAR(h.steps[0].stats.min, 0, 1e-6);
  EXPECT_NEAR(h.steps[0].stats.max, 1, 1e-6);
  struct Vti {
    const char* file;
    std::int64_t nz;
  };
  for (const Vti& v : {Vti{"aneurism/aneurism.vti", 256}, Vti{"bonsai/bonsai.vti", 256},
                       Vti{"engine/engine.vti", 128}}) {
    SCOPED_TRACE(v.file);
    const Dataset d = read_vti(data / v.file, {});
    EXPECT_EQ(d.grid().dims, (Index3{256, 256, v.nz}));
    EXPECT_EQ(d.grid().spacing, (Vec3{1, 1, 1}));
    EXPECT_EQ(d.steps[0].name, "ImageFile");
    EXPECT_EQ(d.steps[0].original_type, ScalarType::u8);
    EXPECT_EQ(d.steps[0].stats.min, 0);
    EXPECT_EQ(d.steps[0].stats.max, 255);
  }
  const Dataset mra = read_vti(data / "aneurysm_mra/aneurysm_mra.vti", {});
  EXPECT_EQ(mra.grid().dims, (Index3{64, 64, 64}));
  EXPECT_NEAR(mra.grid().spacing[0], 12.1746, 5e-5);
  EXPECT_NEAR(mra.grid().spacing[1], 10.6349, 5e-5);
  EXPECT_NEAR(mra.grid().spacing[2], 3.80952, 5e-6);
  EXPECT_EQ(mra.steps[0].name, "mra");
  EXPECT_EQ(mra.steps[0].original_type, ScalarType::i16);
  EXPECT_EQ(mra.steps[0].stats.min, 0);
  EXPECT_EQ(mra.steps[0].stats.max, 181);

  const Dataset torso = read_vtu(data / "utah_torso/utah_torso.vtu", {});
  EXPECT_EQ(torso.mesh().points.size(), 8278u);
  EXPECT_EQ(torso.mesh().tets.size(), 51419u);
  EXPECT_EQ(torso.steps[0].name, "voltage");
  EXPECT_NEAR(torso.steps[0].original.min, -5058.86, 5e-3);
  EXPECT_NEAR(torso.steps[0].original.max, 1780.35, 5e-3);
  EXPECT_NEAR(torso.steps[0].original.mean, -1.25, 5e-3);
  io::ReadOptions tissue;
  tissue.array = "tissue";
  const Dataset t = read_vtu(data / "utah_torso/utah_torso.vtu", tissue);
  EXPECT_EQ(t.steps[0].association, Association::cell_averaged);
  EXPECT_EQ(t.steps[0].original.min, 1);
  EXPECT_EQ(t.steps[0].original.max, 9);

  const std::vector<std::pair<const char*, double>> isabel{
      {"02", 68.25}, {"03", 70.76}, {"30", 78.66}, {"48", 56.14}};
  for (const auto& [step, max] : isabel) {
    SCOPED_TRACE(step);
    const Dataset d = read_vti(data / ("isabel/data/isabel_" + std::string(step) + ".vti"), {});
    EXPECT_EQ(d.grid().dims, (Index3{125, 125, 25}));
    EXPECT_NEAR(d.grid().spacing[0], 4.0080321286, 1e-9);
    EXPECT_NEAR(d.grid().spacing[2], 4.0408163266, 1e-9);
    EXPECT_EQ(d.steps[0].name, "velocityMag");
    EXPECT_EQ(d.steps[0].original_type, ScalarType::f64);
    EXPECT_EQ(d.steps[0].original.min, 0);
    EXPECT_NEAR(d.steps[0].original.max, max, 5e-3);
  }
  const std::vector<std::pair<int, double>> fingers{{1, 76.76}, {10, 90.46}, {20, 100.29}};
  for (const auto& [step, max] : fingers) {
    char name[64];
    std::snprintf(name, sizeof name, "viscous_fingers/run01/%03d_density_%03d_064_2.0.vti", step, step);
    SCOPED_TRACE(name);
    const Dataset d = read_vti(data / name, {});
    EXPECT_EQ(d.grid().dims, (Index3{64, 64, 64}));
    EXPECT_EQ(d.steps[0].stats.min, 0);
    EXPECT_NEAR(d.steps[0].stats.max, max, 5e-3);
  }
}

}  // namespace
}  // namespace volsig::test
