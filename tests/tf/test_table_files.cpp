// SPDX-License-Identifier: MIT
// Baked tables as files (tf/picture.hpp): NRRD round trips bit for bit, Teem's own `unu`
// reads the header we promise (type, sizes, kinds, ranges, labels) and the data range;
// PNGs read back through VTK's vtkPNGReader hold round(255·c) in the promised layout (y
// upwards: VTK's reader puts the image's bottom row at j = 0, so entry (i, j) must come
// back at VTK's (i, j)); 3D PNGs and NRRDs that are not TF tables are rejected.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/tf/picture.hpp"

namespace volsig::tf {
namespace {

using test::TempDir;

// A table with awkward floats (not multiples of 1/255, some outside [0, 1] for the PNG
// clamp), over the given axes.
Table random_table(std::vector<SpaceAxis> axes, unsigned seed, bool in_unit = false) {
  Table t = make_table(std::move(axes));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> d(in_unit ? 0.0f : -0.2f, in_unit ? 1.0f : 1.2f);
  for (Rgba& c : t.rgba) c = {d(rng), d(rng), d(rng), d(rng)};
  return t;
}

const std::vector<SpaceAxis> kAxes2{{.quantity = Quantity::value, .min = -1.5, .max = 3.25, .bins = 5},
                                    {.quantity = Quantity::gradmag, .min = 0, .max = 10, .bins = 3}};

bool teem_available() {
  static const bool ok = test::run({"teem-unu", "about"}).exit_code == 0;
  return ok;
}

std::string header_line(const std::string& head, const std::string& key) {
  std::istringstream in(head);
  std::string prefix = key;
  prefix.append(": ");
  for (std::string line; std::getline(in, line);)
    if (line.compare(0, prefix.size(), prefix) == 0) return line.substr(prefix.size());
  std::string missing = "(missing ";
  missing.append(key).append(")");
  return missing;
}

TEST(TableNrrd, RoundTripIsExact) {
  TempDir dir;
  const std::vector<std::vector<SpaceAxis>> shapes{
      {{.quantity = Quantity::value, .min = 0.1, .max = 0.7, .bins = 7}},
      kAxes2,
      {{.quantity = Quantity::value, .min = -1000, .max = 3000, .bins = 4},
       {.quantity = Quantity::gradmag, .min = 0, .max = 1.0 / 3.0, .bins = 3},
       {.quantity = Quantity::d2, .min = -7, .max = 7, .bins = 2}}};
  unsigned seed = 1;
  for (const auto& axes : shapes) {
    const Table t = random_table(axes, seed++);
    const char* names[] = {"", "t1.nrrd", "t2.nrrd", "t3.nrrd"};
    const auto path = dir / names[axes.size()];
    write_table_nrrd(t, path);
    const Table back = read_table_nrrd(path);
    EXPECT_EQ(back.axes, t.axes);  // doubles exactly (Teem prints 17 digits)
    ASSERT_EQ(back.rgba.size(), t.rgba.size());
    EXPECT_EQ(std::memcmp(back.rgba.data(), t.rgba.data(), t.rgba.size() * sizeof(Rgba)), 0);
  }
}

TEST(TableNrrd, TeemReadsTheHeaderWePromise) {
  if (!teem_available()) GTEST_SKIP() << "teem-unu is absent";
  TempDir dir;
  const Table t = random_table(kAxes2, 3);
  const auto path = dir / "table.nrrd";
  write_table_nrrd(t, path);
  const test::RunResult head = test::run({"teem-unu", "head", path.string()});
  ASSERT_EQ(head.exit_code, 0) << head.err;
  EXPECT_EQ(header_line(head.out, "type"), "float");
  EXPECT_EQ(header_line(head.out, "dimension"), "3");
  EXPECT_EQ(header_line(head.out, "sizes"), "4 5 3");
  EXPECT_EQ(header_line(head.out, "kinds"), "RGBA-color domain domain");
  EXPECT_EQ(header_line(head.out, "centerings"), "??? cell cell") << head.out;
  EXPECT_EQ(header_line(head.out, "axis mins"), "nan -1.5 0");
  EXPECT_EQ(header_line(head.out, "axis maxs"), "nan 3.25 10");
  EXPECT_EQ(header_line(head.out, "labels"), "\"\" \"value\" \"gradmag\"");
  EXPECT_EQ(header_line(head.out, "content"), "volsig TF table");
  EXPECT_EQ(header_line(head.out, "encoding"), "raw");
  // The data: unu's min and max over every channel of every entry.
  float lo = t.rgba[0].r, hi = lo;
  for (const Rgba& c : t.rgba)
    for (float v : {c.r, c.g, c.b, c.a}) lo = std::min(lo, v), hi = std::max(hi, v);
  const test::RunResult mm = test::run({"teem-unu", "minmax", path.string()});
  ASSERT_EQ(mm.exit_code, 0) << mm.err;
  double umin = NAN, umax = NAN;
  ASSERT_EQ(std::sscanf(mm.out.c_str(), "min: %lf max: %lf", &umin, &umax), 2) << mm.out;
  EXPECT_NEAR(umin, lo, 1e-6);
  EXPECT_NEAR(umax, hi, 1e-6);
}

TEST(TableNrrd, RejectsFilesThatAreNotTables) {
  TempDir dir;
  const auto write_nrrd = [&](const std::string& name, const std::string& type, const std::string& kinds,
                              const std::string& labels) {
    const auto path = dir / name;
    std::string text = "NRRD0004\ntype: " + type + "\ndimension: 2\nsizes: 4 2\nkinds: " + kinds +
                       "\nlabels: " + labels + "\naxis mins: NaN 0\naxis maxs: NaN 1\n" +
                       "centers: ??? cell\nencoding: ascii\n\n";
    for (int i = 0; i < 8; ++i) text += std::to_string(i / 8.0) + "\n";
    test::write_text(path, text);
    return path;
  };
  const struct {
    std::string name, type, kinds, labels, field;
  } cases[] = {
      {"double.nrrd", "double", "RGBA-color domain", "\"\" \"value\"", "type"},
      {"vector.nrrd", "float", "4-vector domain", "\"\" \"value\"", "kinds"},
      {"label.nrrd", "float", "RGBA-color domain", "\"\" \"density\"", "labels"},
      {"time.nrrd", "float", "RGBA-color domain", "\"\" \"time\"", "labels"},  // no TF over time
  };
  for (const auto& c : cases) {
    const auto path = write_nrrd(c.name, c.type, c.kinds, c.labels);
    try {
      read_table_nrrd(path);
      ADD_FAILURE() << "accepted " << c.name;
    } catch (const Error& e) {
      EXPECT_EQ(e.file(), path.string());
      EXPECT_EQ(e.field(), c.field) << e.what();
    }
  }
  // The control: the same file with the right type, kind and label reads.
  const auto good = write_nrrd("good.nrrd", "float", "RGBA-color domain", "\"\" \"value\"");
  const Table t = read_table_nrrd(good);
  ASSERT_EQ(t.rgba.size(), 2u);
  EXPECT_FLOAT_EQ(t.rgba[1].g, 5 / 8.0f);
  try {
    read_table_nrrd(dir / "absent.nrrd");
    ADD_FAILURE() << "read a missing file";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), (dir / "absent.nrrd").string());
  }
}

// vtkPNGReader's view of a PNG: "W H C" then the bytes, x fastest, VTK row order.
std::vector<int> vtk_png(const std::filesystem::path& path, int& w, int& h, int& comps) {
  const test::RunResult r = test::run_python(R"(
import sys, vtk
from vtk.util.numpy_support import vtk_to_numpy
rd = vtk.vtkPNGReader(); rd.SetFileName(sys.argv[1]); rd.Update()
img = rd.GetOutput(); d = img.GetDimensions()
a = vtk_to_numpy(img.GetPointData().GetScalars())
print(d[0], d[1], a.shape[1] if a.ndim > 1 else 1)
print(*a.ravel().tolist())
)", {path.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::istringstream in(r.out);
  in >> w >> h >> comps;
  std::vector<int> bytes;
  for (int v; in >> v;) bytes.push_back(v);
  return bytes;
}

int byte(float c) { return static_cast<int>(std::lround(255.0 * std::clamp(c, 0.0f, 1.0f))); }

TEST(TablePng, TwoDimensionalTableReadByVtk) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  const Table t = random_table(kAxes2, 5);
  const auto path = dir / "table.png";
  write_table_png(t, path);
  int w = 0, h = 0, comps = 0;
  const std::vector<int> bytes = vtk_png(path, w, h, comps);
  ASSERT_EQ(w, 5);
  ASSERT_EQ(h, 3);
  ASSERT_EQ(comps, 4);
  ASSERT_EQ(bytes.size(), 5u * 3u * 4u);
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 5; ++i) {
      const Rgba& c = t.rgba[i + 5 * j];  // VTK (i, j) = table (i, j): y upwards
      const int* px = &bytes[4 * (i + 5 * j)];
      EXPECT_EQ(px[0], byte(c.r)) << i << "," << j;
      EXPECT_EQ(px[1], byte(c.g)) << i << "," << j;
      EXPECT_EQ(px[2], byte(c.b)) << i << "," << j;
      EXPECT_EQ(px[3], byte(c.a)) << i << "," << j;
    }
}

TEST(TablePng, OneDimensionalTableIsAStrip) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  const Table t = random_table({{.quantity = Quantity::value, .min = 0, .max = 1, .bins = 9}}, 8);
  const auto path = dir / "strip.png";
  write_table_png(t, path, 4);
  int w = 0, h = 0, comps = 0;
  const std::vector<int> bytes = vtk_png(path, w, h, comps);
  ASSERT_EQ(w, 9);
  ASSERT_EQ(h, 4);
  ASSERT_EQ(comps, 4);
  ASSERT_EQ(bytes.size(), 9u * 4u * 4u);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 9; ++i) {
      EXPECT_EQ(bytes[4 * (i + 9 * j) + 0], byte(t.rgba[i].r));
      EXPECT_EQ(bytes[4 * (i + 9 * j) + 3], byte(t.rgba[i].a));
    }
}

TEST(TablePng, ThreeDimensionalTablesNeedNrrd) {
  TempDir dir;
  const Table t = random_table({kAxes2[0], kAxes2[1], {.quantity = Quantity::d2, .min = -1, .max = 1, .bins = 2}}, 9);
  const auto path = dir / "t3.png";
  try {
    write_table_png(t, path);
    ADD_FAILURE() << "wrote a 3D table as PNG";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_NE(std::string(e.what()).find("NRRD"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace volsig::tf
