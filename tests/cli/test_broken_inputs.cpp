// SPDX-License-Identifier: MIT
// The broken-input corpus: each file must give exit code 2 and one line
// "volsig: error: FILE: ..." naming the problem; none may crash (this suite also runs
// under ASan + UBSan, with the sanitized volsig binary).
#include <fstream>
#include <random>

#include "support/test_support.hpp"

namespace volsig {
namespace {

using test::run_cli;
using test::TempDir;

struct Broken {
  std::string name;      // file name (its extension picks the reader)
  std::string content;   // file bytes
  std::string expect;    // a phrase the message must contain (case-sensitive), may be empty
  std::vector<std::string> args = {};  // extra CLI arguments
};

void PrintTo(const Broken& b, std::ostream* os) { *os << b.name; }

std::string garbage(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng() & 0xff);
  return s;
}

std::string nrrd_header(const std::string& body) { return "NRRD0004\n" + body + "\n"; }

std::vector<Broken> corpus() {
  const std::string ok_fields = "type: uchar\ndimension: 3\nsizes: 4 4 4\nencoding: raw\n";
  std::vector<Broken> c = {
      {"empty.nrrd", "", ""},
      {"empty.vtk", "", ""},
      {"empty.vti", "", ""},
      {"empty.vtu", "", ""},
      {"empty.off", "", ""},
      {"empty.mha", "", ""},
      {"empty.slc", "", ""},
      {"truncated.nrrd", nrrd_header(ok_fields) + std::string(20, 'x'), ""},
      {"two_sizes.nrrd", nrrd_header("type: uchar\ndimension: 3\nsizes: 4 4\nencoding: raw") + std::string(64, 'x'),
       "sizes"},
      {"bad_type.nrrd", nrrd_header("type: floaty\ndimension: 3\nsizes: 4 4 4\nencoding: raw") + std::string(64, 'x'),
       "type"},
      {"negative_spacing.nrrd", nrrd_header(ok_fields + "spacings: 1 -1 1") + std::string(64, 'x'), "spacing"},
      {"zero_spacing.nrrd", nrrd_header(ok_fields + "spacings: 1 0 1") + std::string(64, 'x'), "spacing"},
      {"absurd.nrrd", nrrd_header("type: float\ndimension: 3\nsizes: 100000 100000 100000\nencoding: raw") + "xx",
       ""},
      {"absurd.vtu",
       "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n<UnstructuredGrid>\n"
       "<Piece NumberOfPoints=\"100000000000\" NumberOfCells=\"1\">\n</Piece></UnstructuredGrid></VTKFile>\n",
       "NumberOfPoints"},
      {"absurd.off", "1000000000 2000000000\n0 0 0 1\n", ""},
      {"garbage.nrrd", garbage(4096, 1), ""},
      {"garbage.vtk", garbage(4096, 2), ""},
      {"garbage.vti", garbage(4096, 3), ""},
      {"garbage.vtu", garbage(4096, 4), ""},
      {"garbage.off", garbage(4096, 5), ""},
      {"garbage.mha", garbage(4096, 6), ""},
      {"garbage.slc", garbage(4096, 7), ""},
      {"garbage.xyz", garbage(4096, 8), ""},
      {"garbage.unknownext", garbage(512, 9), "unknown format"},
      {"missing_point.off", "4 1\n0 0 0 1\n1 0 0 2\n0 1 0 3\n0 0 1 4\n0 1 2 9\n", "9"},
      {"short_tet.off", "4 1\n0 0 0 1\n1 0 0 2\n0 1 0 3\n0 0 1 4\n0 1 2\n", ""},
      {"missing_point.vtk",
       "# vtk DataFile Version 3.0\nbad\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\n"
       "CELLS 1 5\n4 0 1 2 7\nCELL_TYPES 1\n10\nPOINT_DATA 4\nSCALARS s float 1\nLOOKUP_TABLE default\n1 2 3 4\n",
       ""},
      {"truncated_points.vtk",
       "# vtk DataFile Version 3.0\nbad\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 4 4 4\nSPACING 1 1 1\n"
       "ORIGIN 0 0 0\nPOINT_DATA 64\nSCALARS s float 1\nLOOKUP_TABLE default\n1 2 3 4 5\n",
       ""},
      {"zero_spacing.vtk",
       "# vtk DataFile Version 3.0\nbad\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nSPACING 1 0 1\n"
       "ORIGIN 0 0 0\nPOINT_DATA 8\nSCALARS s float 1\nLOOKUP_TABLE default\n1 2 3 4 5 6 7 8\n",
       "spacing"},
      {"triangles.vtk",
       "# vtk DataFile Version 3.0\nbad\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\n"
       "CELLS 1 4\n3 0 1 2\nCELL_TYPES 1\n5\nPOINT_DATA 3\nSCALARS s float 1\nLOOKUP_TABLE default\n1 2 3\n",
       "cell type"},
      {"not_xml.vti", "<VTKFile type=\"ImageData\"><ImageData WholeExtent=\"0 3 0 3", ""},
      {"bad_header.mhd", "ObjectType = Image\nNDims = 3\nDimSize = 4 4\nElementType = MET_UCHAR\nElementDataFile = x.raw\n",
       ""},
      {"wrong_size.raw", std::string(100, 'x'), "needs 64", {"--dims", "4x4x4", "--type", "uint8"}},
      {"bad_type.raw", std::string(64, 'x'), "--type", {"--dims", "4x4x4", "--type", "floaty"}},
      {"bad_dims.raw", std::string(64, 'x'), "--dims", {"--dims", "4x0x4", "--type", "uint8"}},
      {"empty.nii", "", ""},
      {"garbage.nii", garbage(4096, 10), "sizeof_hdr"},
      {"garbage.nii.gz", garbage(4096, 11), ""},
      {"lonely.foam", "", "constant/polyMesh"},
      {"garbage.case", garbage(4096, 12), "FORMAT"},
      {"no_geometry.case", "FORMAT\ntype: ensight gold\nGEOMETRY\nmodel: missing.geo\n", ""},
      {"garbage.exo", garbage(4096, 13), "Exodus"},
      {"fake_netcdf.e", "CDF\x01" + garbage(4096, 14), ""},
      {"garbage.dcm", garbage(4096, 15), ""},
      {"fake_preamble.dcm", std::string(128, '\0') + "DICM" + garbage(4096, 16), ""},
  };
  return c;
}

class BrokenInput : public ::testing::TestWithParam<Broken> {};

TEST_P(BrokenInput, ExitsTwoWithOneClearLine) {
  const Broken& b = GetParam();
  TempDir dir;
  const auto path = (dir / b.name).string();
  test::write_text(path, b.content);
  std::vector<std::string> args{"info", path};
  args.insert(args.end(), b.args.begin(), b.args.end());
  const auto r = run_cli(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  ASSERT_FALSE(r.err.empty());
  // Exactly one line, the CLI's own: VTK/Teem output is captured into the message.
  EXPECT_EQ(r.err.rfind("volsig: error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  if (b.args.empty() || b.expect.empty() || b.expect[0] != '-') {
    EXPECT_NE(r.err.find(b.name), std::string::npos) << "message must name the file: " << r.err;
  }
  if (!b.expect.empty()) { EXPECT_NE(r.err.find(b.expect), std::string::npos) << r.err; }
  EXPECT_TRUE(r.out.empty()) << r.out;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BrokenInput, ::testing::ValuesIn(corpus()), [](const auto& info) {
  std::string n = info.param.name;
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
});

TEST(BrokenInputs, MissingFileAndBadUsage) {
  auto r = run_cli({"info", "/nonexistent/volume.nrrd"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/volume.nrrd"), std::string::npos) << r.err;
  r = run_cli({"info"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("volsig: error: ", 0), 0u) << r.err;
  r = run_cli({"frobnicate"});
  EXPECT_EQ(r.exit_code, 2);
}

TEST(BrokenInputs, MaxMemoryRefusesWhatWouldNotFit) {
  TempDir dir;
  const std::string nrrd = (dir / "cube.nrrd").string();  // 16³ floats: 16 KiB
  ASSERT_EQ(run_cli({"synth", "sphere", "--grid", "16", "-o", nrrd, "-q"}).exit_code, 0);
  auto r = run_cli({"info", nrrd, "--max-memory", "8K"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  for (const char* word : {"cube.nrrd", "sizes", "--max-memory", "refused before allocating"})
    EXPECT_NE(r.err.find(word), std::string::npos) << word << ": " << r.err;
  EXPECT_EQ(run_cli({"info", nrrd, "--max-memory", "16K"}).exit_code, 0);
  // A raw volume's sizes come from the command line: the same limit holds.
  const std::string raw = (dir / "cube.raw").string();
  test::write_text(raw, std::string(16 * 16 * 16, '\x01'));
  r = run_cli({"info", raw, "--dims", "16x16x16", "--type", "uint8", "--max-memory", "4K"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("dims"), std::string::npos) << r.err;
  r = run_cli({"info", nrrd, "--max-memory", "lots"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--max-memory"), std::string::npos) << r.err;
}

TEST(BrokenInputs, TruncatedRealFilesAreRefusedNotCrashed) {
  // Every writer's output, cut in half: a partial download or a full disk.
  TempDir dir;
  const std::string base = (dir / "s").string();
  for (const char* ext : {".nrrd", ".vti", ".vtu", ".off"}) {
    const std::string full = base + ext;
    ASSERT_EQ(run_cli({"synth", "sphere", "--grid", "12", "-o", full, "--quiet"}).exit_code, 0) << ext;
    const std::string bytes = test::read_text(full);
    const std::string cut = base + "_cut" + ext;
    test::write_text(cut, bytes.substr(0, bytes.size() / 2));
    const auto r = run_cli({"info", cut});
    EXPECT_EQ(r.exit_code, 2) << ext << ": " << r.err;
    EXPECT_NE(r.err.find("_cut"), std::string::npos) << r.err;
  }
}

TEST(BrokenInputs, TruncatedScansAreRefusedNotCrashed) {
  VOLSIG_REQUIRE_SHARED_DATA();
  TempDir dir;
  for (const char* file : {"nifti/anatomical.nii", "nifti/functional.nii", "nifti/example4d.nii.gz"}) {
    const std::string bytes = test::read_text(test::shared_data() / file);
    const std::string name = std::filesystem::path(file).filename().string();
    const std::string cut = (dir / ("cut_" + name)).string();
    test::write_text(cut, bytes.substr(0, bytes.size() / 2));
    const auto r = run_cli({"info", cut});
    EXPECT_EQ(r.exit_code, 2) << file << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("cut_"), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace volsig
