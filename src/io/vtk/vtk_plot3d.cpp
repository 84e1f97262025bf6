// SPDX-License-Identifier: MIT
// PLOT3D through vtkMultiBlockPLOT3DReader: an XYZ grid file plus a Q solution file,
// whole-file, single grid, 3-D, binary without Fortran record markers (the NASA files in
// shared/data). The curvilinear grid becomes tets, 5 per hexahedron.
//
// The layout is checked here from the sizes before VTK reads anything: VTK trusts the
// dimensions in the header, and its auto-detection guesses on files it cannot parse.
// Both byte orders and both float precisions are tried; the XYZ file is
// 12 + 3·n·w bytes, or 12 + (3w + 4)·n with IBLANK; the Q file is at least
// 12 + 4w + 5·n·w (bluntfinq.bin carries 484 bytes of trailing padding).
#include <vtkDataArray.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkMultiBlockPLOT3DReader.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkStructuredGrid.h>

#include <array>
#include <cmath>
#include <fstream>
#include <optional>

#include "io/convert.hpp"
#include "io/formats.hpp"
#include "io/vtk/vtk_capture.hpp"
#include "io/vtk/vtk_convert.hpp"
#include "volsig/error.hpp"

namespace volsig::io::detail {

namespace {

struct Layout {
  bool big_endian = true;
  bool double_precision = false;
  bool iblank = false;
  std::array<std::int64_t, 3> dims{0, 0, 0};
};

std::array<std::int64_t, 3> header_dims(const std::string& file, bool big_endian) {
  std::ifstream in(file, std::ios::binary);
  unsigned char b[12];
  if (!in.read(reinterpret_cast<char*>(b), 12)) throw Error(file, "header", "shorter than 12 bytes");
  std::array<std::int64_t, 3> d{};
  for (int i = 0; i < 3; ++i) {
    const unsigned char* p = b + 4 * i;
    const std::uint32_t u =
        big_endian ? (std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 |
                      std::uint32_t{p[2]} << 8 | p[3])
                   : (std::uint32_t{p[3]} << 24 | std::uint32_t{p[2]} << 16 |
                      std::uint32_t{p[1]} << 8 | p[0]);
    d[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(u);
  }
  return d;
}

std::optional<Layout> match_layout(const std::string& xyz, std::uintmax_t xyz_size,
                                   const std::string& q, std::uintmax_t q_size,
                                   const ReadOptions& options) {
  for (bool be : {true, false}) {
    const auto d = header_dims(xyz, be);
    if (d[0] < 1 || d[1] < 1 || d[2] < 1 || d[0] > (1 << 24) || d[1] > (1 << 24) ||
        d[2] > (1 << 24))
      continue;
    const std::uint64_t n = static_cast<std::uint64_t>(d[0] * d[1]) * static_cast<std::uint64_t>(d[2]);
    if (header_dims(q, be) != d) continue;
    for (std::uint64_t w : {4u, 8u}) {
      const std::uint64_t plain = 12 + 3 * n * w, blanked = 12 + (3 * w + 4) * n;
      if (xyz_size != plain && xyz_size != blanked) continue;
      if (q_size < 12 + 4 * w + 5 * n * w) continue;
      checked_product(d[0], d[1], d[2], options.max_samples, xyz, "dims");
      return Layout{be, w == 8, xyz_size == blanked, d};
    }
  }
  return std::nullopt;
}

const char* const kArrays =
    "Density, Energy, MomentumX, MomentumY, MomentumZ, MomentumMagnitude, VelocityMagnitude, "
    "Pressure";

ScalarField from_floats(const std::string& name, const std::vector<float>& v) {
  ScalarField f;
  f.name = name;
  convert_to_field(v.data(), ScalarType::f32, v.size(), false, f);
  return f;
}

}  // namespace

Dataset read_plot3d(const fs::path& path, const ReadOptions& options) {
  const std::string file = path.string();
  if (options.q_file.empty()) throw Error(file, "q", "--q FILE is required for PLOT3D grids");
  const std::string qfile = options.q_file.string();
  const auto xyz_size = require_nonempty_file(file);
  const auto q_size = require_nonempty_file(qfile);
  const auto layout = match_layout(file, xyz_size, qfile, q_size, options);
  if (!layout)
    throw Error(file, "layout",
                "not a whole-file, single-grid, 3-D binary PLOT3D grid matching " + qfile +
                    " (expected 12 + 12n or 12 + 16n bytes for n = ni·nj·nk from the header, "
                    "and a Q file of the same dimensions with at least 28 + 20n bytes)");

  std::string name = options.array.empty() ? "Density" : options.array;
  if (name == "StagnationEnergy") name = "Energy";
  int function = -1;  // extra VTK function to compute
  if (name == "VelocityMagnitude") function = 153;
  else if (name == "Pressure") function = 110;
  else if (name != "Density" && name != "Energy" && name != "MomentumX" && name != "MomentumY" &&
           name != "MomentumZ" && name != "MomentumMagnitude")
    throw Error(file, name, std::string("no such PLOT3D quantity; available: ") + kArrays);

  VtkCapture capture(file, "");
  auto reader = vtkSmartPointer<vtkMultiBlockPLOT3DReader>::New();
  capture.watch(reader);
  reader->SetXYZFileName(file.c_str());
  reader->SetQFileName(qfile.c_str());
  reader->AutoDetectFormatOff();
  reader->BinaryFileOn();
  reader->MultiGridOff();
  reader->HasByteCountOff();
  reader->TwoDimensionalGeometryOff();
  reader->SetIBlanking(layout->iblank);
  reader->SetDoublePrecision(layout->double_precision);
  if (layout->big_endian)
    reader->SetByteOrderToBigEndian();
  else
    reader->SetByteOrderToLittleEndian();
  reader->ForceReadOn();  // the sizes were checked above; trailing padding is harmless
  if (function > 0) reader->AddFunction(function);
  reader->Update();
  capture.check(reader, "VTK could not read the PLOT3D files");
  vtkMultiBlockDataSet* mb = reader->GetOutput();
  vtkStructuredGrid* grid =
      mb != nullptr && mb->GetNumberOfBlocks() > 0
          ? vtkStructuredGrid::SafeDownCast(mb->GetBlock(0))
          : nullptr;
  if (grid == nullptr || grid->GetNumberOfPoints() == 0) capture.fail("no grid in the file");
  int d[3];
  grid->GetDimensions(d);
  if (d[0] != layout->dims[0] || d[1] != layout->dims[1] || d[2] != layout->dims[2])
    throw Error(file, "dims", "VTK read other dimensions than the header states");

  Dataset data;
  data.source = file;
  data.geometry = mesh_from_structured(grid, file);
  vtkPointData* pd = grid->GetPointData();
  const auto n = static_cast<std::size_t>(grid->GetNumberOfPoints());
  ScalarField field;
  if (name == "Density" || name == "Energy" || function > 0) {
    const char* vtk_name = name == "Energy" ? "StagnationEnergy" : name.c_str();
    vtkDataArray* a = pd->GetArray(vtk_name);
    if (a == nullptr) capture.fail(std::string("VTK produced no ") + vtk_name + " array");
    field = field_from_array(a, qfile);
    field.name = name;
  } else {
    vtkDataArray* m = pd->GetArray("Momentum");
    if (m == nullptr || m->GetNumberOfComponents() != 3 ||
        static_cast<std::size_t>(m->GetNumberOfTuples()) != n)
      capture.fail("VTK produced no Momentum array");
    std::vector<float> v(n);
    const int comp = name == "MomentumX" ? 0 : name == "MomentumY" ? 1 : name == "MomentumZ" ? 2 : -1;
    for (std::size_t i = 0; i < n; ++i) {
      double t[3];
      m->GetTuple(static_cast<vtkIdType>(i), t);
      v[i] = static_cast<float>(comp >= 0 ? t[comp]
                                          : std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]));
    }
    field = from_floats(name, v);
  }
  data.steps.push_back(std::move(field));
  try {
    data.validate();
  } catch (const Error& e) {
    throw e.with_file(file);
  }
  return data;
}

}  // namespace volsig::io::detail
