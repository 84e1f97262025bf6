// SPDX-License-Identifier: MIT
// OpenFOAM cases through vtkOpenFOAMReader, set as ParaView opens them (docs/FORMATS.md,
// "OpenFOAM"): the internal mesh only, polyhedra decomposed by the reader, and cell data
// interpolated to the points by the reader's own cell-to-point filter (the point arrays
// ParaView shows). Every written time, 0 included, becomes a step.
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkOpenFOAMReader.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include <vector>

#include "io/formats.hpp"
#include "io/vtk/vtk_capture.hpp"
#include "io/vtk/vtk_convert.hpp"
#include "io/vtk/vtk_mesh_series.hpp"
#include "volsig/error.hpp"

namespace volsig::io::detail {

bool is_openfoam_case(const fs::path& folder) {
  std::error_code ec;
  return fs::is_directory(folder / "constant" / "polyMesh", ec) ||
         fs::is_regular_file(folder / "system" / "controlDict", ec);
}

namespace {

// The reader prints little more than "cannot open" for a case that lacks its mesh, so
// the files it needs are looked for first.
void check_case(const fs::path& folder, const std::string& file) {
  const fs::path mesh = folder / "constant" / "polyMesh";
  std::error_code ec;
  if (!fs::is_directory(mesh, ec))
    throw Error(file, "constant/polyMesh",
                "no such folder in " + folder.string() + ": not an OpenFOAM case (or a "
                "decomposed one: run reconstructPar first)");
  for (const char* part : {"points", "faces", "owner", "neighbour"}) {
    if (fs::is_regular_file(mesh / part, ec) ||
        fs::is_regular_file(mesh / (std::string(part) + ".gz"), ec))
      continue;
    throw Error(file, std::string("constant/polyMesh/") + part, "missing");
  }
}

}  // namespace

Dataset read_openfoam(const fs::path& path, const ReadOptions& options) {
  const std::string file = path.string();
  std::error_code ec;
  const bool folder = fs::is_directory(path, ec);
  const fs::path root = folder ? path : (path.has_parent_path() ? path.parent_path() : ".");
  check_case(root, file);
  // The reader finds the case from the folder of the file it is given; the .foam marker
  // itself need not exist.
  const std::string marker = folder ? (path / (path.filename().string() + ".foam")).string() : file;

  VtkCapture capture(file, "");
  auto reader = vtkSmartPointer<vtkOpenFOAMReader>::New();
  capture.watch(reader);
  reader->SetFileName(marker.c_str());
  reader->CreateCellToPointOn();
  reader->DecomposePolyhedraOn();
  reader->SkipZeroTimeOff();
  reader->ReadZonesOff();
  reader->UpdateInformation();
  capture.check(reader, "VTK could not read the OpenFOAM case");
  std::vector<double> times;
  if (vtkDoubleArray* t = reader->GetTimeValues())
    for (vtkIdType i = 0; i < t->GetNumberOfTuples(); ++i) times.push_back(t->GetValue(i));
  if (times.empty()) times.push_back(0.0);  // a mesh without written fields

  MeshSeries series(file, options);
  for (const double t : times) {
    reader->UpdateTimeStep(t);
    capture.check(reader, "VTK could not read time " + std::to_string(t));
    std::string skipped;
    vtkSmartPointer<vtkUnstructuredGrid> mesh = volume_parts(reader->GetOutput(), skipped);
    if (mesh == nullptr || mesh->GetNumberOfCells() == 0)
      throw Error(file, "internalMesh", "no cells in the case's internal mesh");
    series.add(mesh, t);
  }
  return series.finish();
}

}  // namespace volsig::io::detail
