// SPDX-License-Identifier: MIT
// NIfTI files built here byte by byte from the NIfTI-1 layout (so every value read back
// is known), and broken NIfTI, OpenFOAM, EnSight and Exodus inputs: each must be one
// clear Error naming the file and the field. The real files are checked against their
// headers and VTK in tests/python/test_scan_and_simulation_formats.py.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <vector>

#include "io/vtk_test_util.hpp"
#include "volsig/derivatives.hpp"
#include "volsig/io.hpp"

namespace volsig::test {
namespace {

namespace fs = std::filesystem;

struct NiftiSpec {
  std::vector<std::int16_t> dim{3, 2, 3, 4, 1, 1, 1, 1};
  std::int16_t datatype = 4;  // int16
  std::vector<float> pixdim{1, 0.5f, 2, 3, 1, 0, 0, 0};
  float slope = 0, inter = 0;
  char xyzt_units = 2;  // mm
  std::uint32_t data_bytes = 0;  // 0: what dim[] claims
  std::vector<float> floats;     // float32 voxels instead of int16 ones
  std::int16_t qform_code = 0;
  float quatern[3] = {0, 0, 0};  // b, c, d
  float qoffset[3] = {0, 0, 0};
};

std::string nifti_bytes(const NiftiSpec& s, std::int16_t first_value = 0) {
  std::string h(352, '\0');
  auto put = [&h](std::size_t at, const auto& v) { std::memcpy(h.data() + at, &v, sizeof v); };
  put(0, std::int32_t{348});
  for (int i = 0; i < 8; ++i) put(40 + 2 * static_cast<std::size_t>(i), s.dim[static_cast<std::size_t>(i)]);
  put(70, s.floats.empty() ? s.datatype : std::int16_t{16});
  put(72, s.floats.empty() ? std::int16_t{16} : std::int16_t{32});
  for (int i = 0; i < 8; ++i) put(76 + 4 * static_cast<std::size_t>(i), s.pixdim[static_cast<std::size_t>(i)]);
  put(108, 352.0f);
  put(112, s.slope);
  put(116, s.inter);
  h[123] = s.xyzt_units;
  put(252, s.qform_code);
  for (int i = 0; i < 3; ++i) {
    put(256 + 4 * static_cast<std::size_t>(i), s.quatern[i]);
    put(268 + 4 * static_cast<std::size_t>(i), s.qoffset[i]);
  }
  std::memcpy(h.data() + 344, "n+1\0", 4);
  if (!s.floats.empty()) {
    std::string data(4 * s.floats.size(), '\0');
    std::memcpy(data.data(), s.floats.data(), data.size());
    return h + data;
  }
  std::size_t n = 1;
  for (int i = 1; i <= s.dim[0]; ++i) n *= static_cast<std::size_t>(s.dim[static_cast<std::size_t>(i)]);
  const std::size_t bytes = s.data_bytes != 0 ? s.data_bytes : 2 * n;
  std::string data(bytes, '\0');
  for (std::size_t i = 0; 2 * i + 1 < bytes; ++i) {
    const auto v = static_cast<std::int16_t>(first_value + static_cast<std::int16_t>(i));
    std::memcpy(data.data() + 2 * i, &v, 2);
  }
  return h + data;
}

std::string write(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
  return p.string();
}

TEST(Nifti, StoredValuesAreScaledIntoRealUnits) {
  TempDir dir;
  NiftiSpec s;
  s.slope = 2.0f;
  s.inter = 10.0f;
  const std::string f = write(dir / "scaled.nii", nifti_bytes(s, -5));
  const Dataset d = io::read(f);
  ASSERT_TRUE(d.structured());
  EXPECT_EQ(d.grid().dims, (Index3{2, 3, 4}));
  EXPECT_EQ(d.grid().spacing, (Vec3{0.5, 2, 3}));
  EXPECT_TRUE(d.grid().axis_aligned());  // neither qform nor sform: the voxel grid itself
  const ScalarField& v = d.steps.at(0);
  EXPECT_EQ(v.original_type, ScalarType::i16);
  // Voxel n holds the stored value n − 5: real value 2(n − 5) + 10 = 2n.
  for (std::size_t n = 0; n < v.values.size(); ++n) EXPECT_FLOAT_EQ(v.values[n], 2.0f * n);
  EXPECT_DOUBLE_EQ(v.original.min, -5);
  EXPECT_DOUBLE_EQ(v.stats.max, 2.0 * 23);
}

TEST(Nifti, AZeroSlopeMeansUnscaled) {
  TempDir dir;
  NiftiSpec s;
  s.inter = 100.0f;  // ignored: scl_slope = 0 turns scaling off
  const Dataset d = io::read(write(dir / "raw.nii", nifti_bytes(s, 7)));
  EXPECT_FLOAT_EQ(d.steps.at(0).values[0], 7.0f);
}

TEST(Nifti, TheFourthDimensionIsTimeInSeconds) {
  TempDir dir;
  NiftiSpec s;
  s.dim = {4, 2, 2, 2, 3, 1, 1, 1};
  s.pixdim[4] = 250;      // ms per time point
  s.xyzt_units = 2 | 16;  // mm, ms
  const Dataset d = io::read(write(dir / "series.nii", nifti_bytes(s)));
  ASSERT_EQ(d.steps.size(), 3u);
  for (std::size_t t = 0; t < 3; ++t) {
    EXPECT_DOUBLE_EQ(d.steps[t].time, 0.25 * static_cast<double>(t));
    // Time point t is the t-th block of 8 voxels.
    EXPECT_FLOAT_EQ(d.steps[t].values[0], 8.0f * static_cast<float>(t));
    EXPECT_FLOAT_EQ(d.steps[t].values[7], 8.0f * static_cast<float>(t) + 7);
  }
}

// A qform that rotates the voxel grid and flips its third axis (qfac = −1), over a
// field linear in world coordinates, f = 1·x + 2·y + 3·z: the world positions come from
// the NIfTI-1 standard's formula (method 2) computed here, and the gradient volsig
// takes on the grid it read must be (1, 2, 3) in world coordinates. A reader that drops
// the orientation, or gets VTK's slice reversal wrong, gives another gradient.
TEST(Nifti, TheQformOrientsTheGridAndItsGradients) {
  TempDir dir;
  NiftiSpec s;
  s.dim = {3, 6, 7, 8, 1, 1, 1, 1};
  s.pixdim = {-1, 0.5f, 2, 3, 1, 0, 0, 0};  // pixdim[0] = qfac
  s.qform_code = 1;
  s.quatern[0] = 0.2f;
  s.quatern[1] = -0.1f;
  s.quatern[2] = 0.3f;
  s.qoffset[0] = 10;
  s.qoffset[1] = -20;
  s.qoffset[2] = 5;
  const double b = s.quatern[0], c = s.quatern[1], d = s.quatern[2];
  const double a = std::sqrt(1 - b * b - c * c - d * d);
  const double R[3][3] = {{a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)},
                          {2 * (b * c + a * d), a * a + c * c - b * b - d * d, 2 * (c * d - a * b)},
                          {2 * (b * d - a * c), 2 * (c * d + a * b), a * a + d * d - c * c - b * b}};
  auto world = [&](int i, int j, int k) {
    const double v[3] = {i * 0.5, j * 2.0, -k * 3.0};  // qfac = −1 flips k
    Vec3 w{s.qoffset[0], s.qoffset[1], s.qoffset[2]};
    for (int r = 0; r < 3; ++r)
      for (int q = 0; q < 3; ++q) w[static_cast<std::size_t>(r)] += R[r][q] * v[q];
    return w;
  };
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 7; ++j)
      for (int i = 0; i < 6; ++i) {
        const Vec3 w = world(i, j, k);
        s.floats.push_back(static_cast<float>(w[0] + 2 * w[1] + 3 * w[2]));
      }
  const Dataset data = io::read(write(dir / "rotated.nii", nifti_bytes(s)));
  const GridGeometry& g = data.grid();
  // The file's corner voxels sit where the standard puts them, whichever way VTK ordered
  // the slices.
  for (const auto& [i, j, k] : std::vector<std::array<int, 3>>{{0, 0, 0}, {5, 6, 7}, {5, 0, 7}}) {
    const Vec3 w = world(i, j, k);
    bool found = false;
    for (std::int64_t kk = 0; kk < 8 && !found; ++kk) {
      const Vec3 p = g.position(i, j, kk);
      found = std::abs(p[0] - w[0]) + std::abs(p[1] - w[1]) + std::abs(p[2] - w[2]) < 1e-4;
    }
    EXPECT_TRUE(found) << "voxel " << i << " " << j << " " << k;
  }
  const deriv::Derivatives dv = deriv::grid_derivatives(
      g, data.steps[0].values, {deriv::Gradient::central, deriv::SecondDerivative::none});
  for (std::int64_t k = 1; k < 7; ++k)
    for (std::int64_t j = 1; j < 6; ++j)
      for (std::int64_t i = 1; i < 5; ++i) {
        const std::size_t n = g.index(i, j, k);
        ASSERT_NEAR(dv.gx[n], 1.0, 1e-3) << i << " " << j << " " << k;
        ASSERT_NEAR(dv.gy[n], 2.0, 1e-3);
        ASSERT_NEAR(dv.gz[n], 3.0, 1e-3);
      }
}

TEST(Nifti, BrokenHeadersNameTheirField) {
  TempDir dir;
  struct Case {
    std::string name;
    NiftiSpec spec;
    std::string field;
  };
  std::vector<Case> cases;
  {
    Case c{"truncated", {}, "dim"};
    c.spec.data_bytes = 10;
    cases.push_back(c);
  }
  {
    Case c{"complex", {}, "complex64"};
    c.spec.datatype = 32;
    cases.push_back(c);
  }
  {
    Case c{"vector", {}, "vector"};
    c.spec.dim = {5, 2, 3, 4, 1, 3, 1, 1};
    cases.push_back(c);
  }
  {
    Case c{"huge", {}, "dim"};
    c.spec.dim = {3, 32767, 32767, 32767, 1, 1, 1, 1};
    c.spec.data_bytes = 16;
    cases.push_back(c);
  }
  {
    Case c{"zero", {}, "dim[2] = 0"};
    c.spec.dim = {3, 2, 0, 4, 1, 1, 1, 1};
    c.spec.data_bytes = 16;
    cases.push_back(c);
  }
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string f = write(dir / (c.name + ".nii"), nifti_bytes(c.spec));
    expect_error_naming([&] { io::read(f); }, f, c.field);
  }
  std::string bad = nifti_bytes({});
  bad[0] = 99;
  const std::string f = write(dir / "sizeof.nii", bad);
  expect_error_naming([&] { io::read(f); }, f, "sizeof_hdr");
}

TEST(OpenFoam, ACaseWithoutItsMeshFilesSaysWhichIsMissing) {
  TempDir dir;
  fs::create_directories(dir / "case" / "constant" / "polyMesh");
  write(dir / "case" / "constant" / "polyMesh" / "points", "FoamFile {}\n");
  const std::string marker = write(dir / "case" / "case.foam", "");
  expect_error_naming([&] { io::read(marker); }, marker, "constant/polyMesh/faces");
  const std::string folder = (dir / "case").string();
  expect_error_naming([&] { io::read(folder); }, folder, "constant/polyMesh/faces");
  fs::create_directories(dir / "plain");
  const std::string plain = (dir / "plain").string();
  expect_error_naming([&] { io::read(plain); }, plain, "OpenFOAM case folder");
}

TEST(EnSight, AFileWithoutAFormatSectionIsNotACase) {
  TempDir dir;
  const std::string f = write(dir / "x.case", "GEOMETRY\nmodel: nothing.geo\n");
  expect_error_naming([&] { io::read(f); }, f, "FORMAT");
}

TEST(Exodus, AFileThatIsNotNetCdfSaysSo) {
  TempDir dir;
  const std::string f = write(dir / "x.exo", "this is not netCDF\n");
  expect_error_naming([&] { io::read(f); }, f, "not an Exodus II file");
}

}  // namespace
}  // namespace volsig::test
