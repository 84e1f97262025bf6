// SPDX-License-Identifier: MIT
// MetaImage (VTK-written .mhd/.mha fixtures and real files) and SLC (our decoder checked
// against vtkSLCReader, hand-made RLE, the embryo quirk, broken input).
#include <gtest/gtest.h>

#include "io/formats.hpp"
#include "io/vtk_test_util.hpp"

namespace volsig::test {
namespace {

using io::detail::read_metaimage;
using io::detail::read_slc;

TEST(VtkImageFormats, MetaImageFixtures) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  python_ok(R"PY(
import sys, vtk
out = sys.argv[1]
im = vtk.vtkImageData(); im.SetDimensions(5, 4, 3); im.SetOrigin(1, -2, 3); im.SetSpacing(0.5, 1.5, 2)
a = vtk.vtkShortArray(); a.SetName("s"); a.SetNumberOfTuples(60)
for n in range(60): a.SetValue(n, n * n - 900)
im.GetPointData().SetScalars(a)
for name, comp in (("a.mhd", 0), ("b.mha", 1)):
    w = vtk.vtkMetaImageWriter(); w.SetInputData(im); w.SetFileName(out + "/" + name); w.SetCompression(comp); w.Write()
)PY", {dir.path().string()});
  for (const char* name : {"a.mhd", "b.mha"}) {
    SCOPED_TRACE(name);
    const Dataset d = read_metaimage(dir / name, {});
    EXPECT_EQ(d.grid().dims, (Index3{5, 4, 3}));
    EXPECT_EQ(d.grid().origin, (Vec3{1, -2, 3}));
    EXPECT_EQ(d.grid().spacing, (Vec3{0.5, 1.5, 2}));
    EXPECT_EQ(d.steps[0].original_type, ScalarType::i16);
    for (std::size_t n = 0; n < 60; ++n)
      ASSERT_FLOAT_EQ(d.steps[0].values[n], static_cast<float>(n * n) - 900.0f);
  }
  // Broken: truncated raw data, garbage header, empty.
  const std::string text = read_text(dir / "a.mhd");
  const std::string raw = read_text(dir / "a.raw");
  write_text(dir / "a.raw", raw.substr(0, raw.size() / 2));
  const std::string cut = (dir / "a.mhd").string();
  expect_error_naming([&] { read_metaimage(cut, {}); }, cut);
  const std::string mha = read_text(dir / "b.mha");
  const std::string cutmha = (dir / "c.mha").string();
  write_text(cutmha, mha.substr(0, mha.size() - 20));
  expect_error_naming([&] { read_metaimage(cutmha, {}); }, cutmha);
  const std::string junk = (dir / "j.mha").string();
  write_text(junk, "hello world\n");
  expect_error_naming([&] { read_metaimage(junk, {}); }, junk, "Key = Value");
  write_text(junk, "ObjectType = Image\nNDims = 3\n");
  expect_error_naming([&] { read_metaimage(junk, {}); }, junk, "ElementDataFile");
  // Binary bytes in the header: MetaIO would copy them into its fixed buffers.
  write_text(junk, "ObjectType = Image\nNDims = 3\nComp\xff\xff\xffressedData = True\nElementDataFile = LOCAL\n");
  expect_error_naming([&] { read_metaimage(junk, {}); }, junk, "not text");
  // Lines MetaIO reads otherwise than they look: a type of two words (its first word
  // alone is a type) and a line without '=' (fuzzing: together they made MetaIO allocate
  // 2^63 bytes).
  const auto type_at = text.find("ElementType = MET_SHORT");
  ASSERT_NE(type_at, std::string::npos);
  for (const auto& [replacement, field] : {std::pair<std::string, std::string>{"ElementType =MET_SHORT MET_FL", "ElementType"},
                                           {"ElementType = MET_SHORT\nOAT", "OAT"}}) {
    SCOPED_TRACE(replacement);
    std::string t = text;
    t.replace(type_at, 23, replacement);
    write_text(junk, t);
    expect_error_naming([&] { read_metaimage(junk, {}); }, junk, field);
  }
  // A string value longer than MetaIO's 255-byte members (fuzzing: strcpy overran one).
  {
    std::string t = text;
    t.replace(t.find("ObjectType = Image"), 18, "ObjectType = Image" + std::string(300, 'x'));
    write_text(junk, t);
    expect_error_naming([&] { read_metaimage(junk, {}); }, junk, "ObjectType");
  }
  const std::string big = (dir / "big.mhd").string();
  std::string huge = text;
  huge.replace(huge.find("DimSize = 5 4 3"), 15, "DimSize = 50000 40000 3000");
  write_text(big, huge);
  expect_error_naming([&] { read_metaimage(big, {}); }, big, "refused before allocating");
}

// "ElementDataFile = slice%03d.raw 1 3 1" and "ElementDataFile = LIST" with a name a line:
// one file per slice, read by MetaIO, and the patterns and lists it would divide by zero,
// loop for ever, crash or misread on (fuzzing found a zero step and empty list lines),
// refused first.
TEST(VtkImageFormats, MetaImageFilePatterns) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  python_ok(R"PY(
import sys, vtk
im = vtk.vtkImageData(); im.SetDimensions(5, 4, 3)
a = vtk.vtkShortArray(); a.SetName("s"); a.SetNumberOfTuples(60)
for n in range(60): a.SetValue(n, n * n - 900)
im.GetPointData().SetScalars(a)
w = vtk.vtkMetaImageWriter(); w.SetInputData(im); w.SetFileName(sys.argv[1] + "/a.mhd"); w.SetCompression(0); w.Write()
)PY", {dir.path().string()});
  const std::string text = read_text(dir / "a.mhd"), raw = read_text(dir / "a.raw");
  ASSERT_EQ(raw.size(), 120u);
  for (int k = 0; k < 3; ++k) write_text(dir / ("slice00" + std::to_string(k + 1) + ".raw"), raw.substr(40 * k, 40));
  const auto at = text.find("ElementDataFile = a.raw");
  ASSERT_NE(at, std::string::npos);
  auto header = [&](const std::string& value) {
    const std::string f = (dir / "p.mhd").string();
    write_text(f, text.substr(0, at) + "ElementDataFile = " + value + "\n");
    return f;
  };
  const Dataset d = read_metaimage(header("slice%03d.raw 1 3 1"), {});
  EXPECT_EQ(d.grid().dims, (Index3{5, 4, 3}));
  for (std::size_t n = 0; n < 60; ++n) ASSERT_FLOAT_EQ(d.steps[0].values[n], static_cast<float>(n * n) - 900.0f);
  for (const char* bad : {"slice%03d.raw 1 3 0", "slice%03d.raw 1 3", "slice%03d.raw", "slice%s.raw 1 3 1",
                          "slice%03d%d.raw 1 3 1", "slice%03d.raw 1 4 1", "slice%03d.raw 3 1 1", "slice%03d.raw 1 x 1"}) {
    SCOPED_TRACE(bad);
    const std::string f = header(bad);
    expect_error_naming([&] { read_metaimage(f, {}); }, f, "ElementDataFile");
  }
  // An element type MetaIO does not know is of size 0 to it, which it divides by.
  {
    std::string t = text;
    t.replace(t.find("MET_SHORT"), 9, "METBinaryDataByte_ULONG");
    const std::string f = (dir / "q.mhd").string();
    write_text(f, t.substr(0, t.find("ElementDataFile")) + "ElementDataFile = slice%03d.raw 1 3 1\n");
    expect_error_naming([&] { read_metaimage(f, {}); }, f, "ElementType");
  }
  // A list: one name a line. MetaIO takes empty lines for names too (fuzzing: a crash).
  const Dataset l = read_metaimage(header("LIST\nslice001.raw\nslice002.raw\nslice003.raw"), {});
  for (std::size_t n = 0; n < 60; ++n) ASSERT_FLOAT_EQ(l.steps[0].values[n], static_cast<float>(n * n) - 900.0f);
  for (const char* bad : {"LIST\nslice001.raw\n\nslice003.raw", "LIST\nslice001.raw\nslice002.raw", "LIST 1\nslice001.raw",
                          "LISTED\nslice001.raw", "LIST\nslice001.raw\nslice002.raw\nmissing.raw"}) {
    SCOPED_TRACE(bad);
    const std::string f = header(bad);
    expect_error_naming([&] { read_metaimage(f, {}); }, f, "ElementDataFile");
  }
  std::filesystem::remove(dir / "slice002.raw");
  const std::string f = header("slice%03d.raw 1 3 1");
  expect_error_naming([&] { read_metaimage(f, {}); }, f, "slice002.raw");
}

TEST(VtkImageFormats, MetaImageRealData) {
  VOLSIG_REQUIRE_SHARED_DATA();
  const Dataset head = read_metaimage(shared_data() / "headmr/HeadMRVolume.mhd", {});
  EXPECT_EQ(head.grid().dims, (Index3{48, 62, 42}));
  EXPECT_EQ(head.grid().spacing, (Vec3{4, 4, 4}));
  EXPECT_EQ(head.steps[0].original_type, ScalarType::u8);
  EXPECT_EQ(head.steps[0].stats.min, 0);
  EXPECT_EQ(head.steps[0].stats.max, 255);
  EXPECT_NEAR(head.steps[0].stats.mean, 24.5, 0.05);
  const Dataset lidc = read_metaimage(shared_data() / "lidc2/LIDC2.mha", {});
  EXPECT_EQ(lidc.grid().dims, (Index3{256, 256, 133}));
  EXPECT_NEAR(lidc.grid().spacing[0], 1.40625, 1e-9);
  EXPECT_NEAR(lidc.grid().spacing[2], 2.5, 1e-9);
  EXPECT_NEAR(lidc.grid().origin[1], 360, 1e-9);
  EXPECT_NEAR(lidc.grid().origin[2], 332.5, 1e-9);
  const std::array<double, 9> dir{1, 0, 0, 0, -1, 0, 0, 0, -1};
  for (std::size_t i = 0; i < 9; ++i) EXPECT_NEAR(lidc.grid().direction[i], dir[i], 1e-12);
  EXPECT_EQ(lidc.steps[0].stats.max, 255);
  EXPECT_NEAR(lidc.steps[0].stats.mean, 7.05, 0.005);
}

// Builds an SLC file: header, icon, and per slice "size X" + RLE bytes.
std::string slc_file(int nx, int ny, int nz, const std::vector<std::string>& slices) {
  std::string s = "11111\n" + std::to_string(nx) + " " + std::to_string(ny) + " " +
                  std::to_string(nz) + " 8\n0.5 1 2\n1 6 0 1\n2 1 X";
  s += std::string(6, '\x07');
  for (const std::string& rle : slices) s += std::to_string(rle.size()) + " X" + rle;
  return s;
}

TEST(VtkImageFormats, SlcDecoderOnHandMadeRle) {
  TempDir dir;
  // Slice 0: run of 5 × 9, literal 1 2 3; slice 1: literal 8 values.
  const std::string s0 = std::string("\x05\x09\x83\x01\x02\x03\x00", 7);
  const std::string s1 = std::string("\x88\x0a\x0b\x0c\x0d\x0e\x0f\x10\x11\x00", 10);
  const std::string f = (dir / "t.slc").string();
  write_text(f, slc_file(4, 2, 2, {s0, s1}));
  const Dataset d = read_slc(f, {});
  EXPECT_EQ(d.grid().dims, (Index3{4, 2, 2}));
  EXPECT_EQ(d.grid().spacing, (Vec3{0.5, 1, 2}));
  const std::vector<float> want{9, 9, 9, 9, 9, 1, 2, 3, 10, 11, 12, 13, 14, 15, 16, 17};
  ASSERT_EQ(d.steps[0].values.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(d.steps[0].values[i], want[i]) << i;
  // One byte short: padded with 0 (the embryo quirk).
  write_text(f, slc_file(4, 2, 1, {std::string("\x05\x09\x82\x01\x02\x00", 6)}));
  EXPECT_EQ(read_slc(f, {}).steps[0].values[7], 0.0f);
  // Broken: overlong run, run past the data, far too short, truncated, garbage, empty.
  for (const std::string& bad :
       {slc_file(4, 2, 1, {std::string("\x7f\x09\x00", 3)}),
        slc_file(4, 2, 1, {std::string("\x88\x01\x02", 3)}),
        slc_file(4, 2, 1, {std::string("\x02\x09\x00", 3)}),
        slc_file(4, 2, 2, {s0}), slc_file(4, 2, 1, {s0}).substr(0, 30),
        std::string("11111\n-4 2 1 8\n"), std::string("11111\n4 2 1 16\n1 1 1\n1 6 0 1\n"),
        std::string("\x89PNG garbage"), std::string()}) {
    write_text(f, bad);
    expect_error_naming([&] { read_slc(f, {}); }, f);
  }
}

TEST(VtkImageFormats, SlcRealDataAgainstVtk) {
  VOLSIG_REQUIRE_SHARED_DATA();
  VOLSIG_REQUIRE_PYTHON_VTK();
  const char* dump = R"PY(
import sys, vtk
r = vtk.vtkSLCReader(); r.SetFileName(sys.argv[1]); r.Update()
a = r.GetOutput().GetPointData().GetScalars()
sys.stdout.write(" ".join(str(int(a.GetValue(i))) for i in range(a.GetNumberOfTuples())))
)PY";
  struct Case {
    const char* file;
    std::int64_t n;
    double max;
  };
  for (const Case& c : {Case{"neghip/neghip.slc", 66, 255}, Case{"embryo/embryo.slc", 256, 197}}) {
    SCOPED_TRACE(c.file);
    const fs::path p = shared_data() / c.file;
    const Dataset d = read_slc(p, {});
    EXPECT_EQ(d.grid().dims, (Index3{c.n, c.n, c.n}));
    EXPECT_EQ(d.grid().spacing, (Vec3{1, 1, 1}));
    EXPECT_EQ(d.steps[0].original_type, ScalarType::u8);
    EXPECT_EQ(d.steps[0].stats.min, 0);
    EXPECT_EQ(d.steps[0].stats.max, c.max);
    const std::vector<double> vtk = numbers(python_ok(dump, {p.string()}));
    ASSERT_EQ(vtk.size(), d.steps[0].values.size());
    // VTK leaves the last voxel of each short embryo slice unset: compare the others.
    const std::size_t plane = static_cast<std::size_t>(c.n * c.n);
    std::size_t diff = 0;
    for (std::size_t i = 0; i < vtk.size(); ++i)
      if ((c.n == 66 || i % plane != plane - 1) && vtk[i] != d.steps[0].values[i]) ++diff;
    EXPECT_EQ(diff, 0u);
  }
}

}  // namespace
}  // namespace volsig::test
