// SPDX-License-Identifier: MIT
// EnSight Gold and EnSight 6 cases (.case) through vtkGenericEnSightReader. A case holds
// parts: the volume parts are joined into one mesh and the surface parts (boundary
// patches) left out; cell variables are averaged to the points as VTK's
// vtkCellDataToPointData does (docs/FORMATS.md, "EnSight"). Every time of the case's
// first time set becomes a step.
#include <vtkDataArrayCollection.h>
#include <vtkDataArray.h>
#include <vtkGenericEnSightReader.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include <fstream>
#include <vector>

#include "io/formats.hpp"
#include "io/isolated.hpp"
#include "io/vtk/vtk_capture.hpp"
#include "io/vtk/vtk_convert.hpp"
#include "io/vtk/vtk_mesh_series.hpp"
#include "volsig/error.hpp"

namespace volsig::io::detail {

namespace {

// A file that is not a case file gets a vague message from the reader: the FORMAT
// section is looked for first.
void check_case_file(const std::string& file) {
  std::ifstream in(file);
  std::string line;
  for (int i = 0; i < 64 && std::getline(in, line); ++i)
    if (line.rfind("FORMAT", 0) == 0) return;
  throw Error(file, "FORMAT", "no FORMAT section: not an EnSight case file");
}

}  // namespace

namespace {

// Reads every time of the case into `series`, or only reads it (the dry run) when null.
void read_case(const std::string& file, MeshSeries* series) {
  VtkCapture capture(file, "");
  auto reader = vtkSmartPointer<vtkGenericEnSightReader>::New();
  capture.watch(reader);
  reader->SetCaseFileName(file.c_str());
  reader->ReadAllVariablesOn();
  reader->UpdateInformation();
  capture.check(reader, "VTK could not read the EnSight case");
  std::vector<double> times;
  if (vtkDataArrayCollection* sets = reader->GetTimeSets();
      sets != nullptr && sets->GetNumberOfItems() > 0) {
    vtkDataArray* t = sets->GetItem(0);
    for (vtkIdType i = 0; t != nullptr && i < t->GetNumberOfTuples(); ++i)
      times.push_back(t->GetComponent(i, 0));
  }
  const bool timed = !times.empty();
  if (!timed) times.push_back(0.0);
  for (const double t : times) {
    if (timed) reader->SetTimeValue(t);
    reader->Update();
    capture.check(reader, "VTK could not read the EnSight case");
    std::string skipped;
    vtkSmartPointer<vtkUnstructuredGrid> mesh = volume_parts(reader->GetOutput(), skipped);
    if (mesh == nullptr)
      throw Error(file, "parts",
                  "no part holds volume cells" + (skipped.empty() ? "" : " (surface parts: " + skipped + ")"));
    if (series != nullptr) series->add(mesh, t);
  }
}

}  // namespace

Dataset read_ensight(const fs::path& path, const ReadOptions& options) {
  const std::string file = path.string();
  require_nonempty_file(file);
  check_case_file(file);
  // vtkGenericEnSightReader crashes on some damaged case files: read once in a child first.
  // The case file names its geometry and variable files, beside it: the folder's size
  // bounds what the read goes through.
  std::uint64_t bytes = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(path.has_parent_path() ? path.parent_path() : fs::path("."), ec))
    if (e.is_regular_file(ec)) bytes += e.file_size(ec);
  dry_run_isolated(file, "", bytes, options.max_memory, [&](const Progress&) { read_case(file, nullptr); });
  MeshSeries series(file, options);
  read_case(file, &series);
  return series.finish();
}

}  // namespace volsig::io::detail
