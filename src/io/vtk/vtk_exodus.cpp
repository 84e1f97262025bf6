// SPDX-License-Identifier: MIT
// Exodus II (.e, .exo, .ex2) through vtkExodusIIReader: every element block joined into
// one mesh at its shared nodes, nodal variables as point scalars and element variables
// averaged to the points (docs/FORMATS.md, "Exodus II"). Every time step is a step.
#include <vtkExodusIIReader.h>
#include <vtkInformation.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkSmartPointer.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkUnstructuredGrid.h>

#include <fstream>
#include <vector>

#include "io/formats.hpp"
#include "io/isolated.hpp"
#include "io/stderr_capture.hpp"
#include "io/vtk/vtk_capture.hpp"
#include "io/vtk/vtk_convert.hpp"
#include "io/vtk/netcdf_header_check.hpp"
#include "io/vtk/vtk_mesh_series.hpp"
#include "volsig/error.hpp"

namespace volsig::io::detail {

namespace {

// Exodus II is netCDF (classic "CDF\1", 64-bit offset "CDF\2", CDF-5 "CDF\5") or netCDF-4
// (HDF5); the reader's messages for anything else are netCDF's error codes.
void check_magic(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  char m[8] = {};
  in.read(m, 8);
  const std::string s(m, static_cast<std::size_t>(in.gcount()));
  if (s.rfind("CDF", 0) == 0) {
    // netCDF trusts its header's counts: they are checked against the file first.
    check_netcdf_classic_header(file);
    return;
  }
  if (s.rfind("\x89HDF\r\n\x1a\n", 0) == 0) return;  // netCDF-4: the child's memory cap bounds it
  throw Error(file, "", "not an Exodus II file (expected netCDF or HDF5 data)");
}

}  // namespace

namespace {

// Reads every time step into `series`, or only reads them (the dry run) when null.
void read_steps(const std::string& file, MeshSeries* series) {
  VtkCapture capture(file, "");
  auto reader = vtkSmartPointer<vtkExodusIIReader>::New();
  capture.watch(reader);
  reader->SetFileName(file.c_str());
  {
    // The Exodus library prints why it cannot open a file on stderr itself, whatever
    // ex_opts says; VTK's reader reports the same failure, which becomes the Error.
    StderrCapture library_output;
    reader->UpdateInformation();
    if (capture.failed() || reader->GetErrorCode() != 0) library_output.take();
  }
  capture.check(reader, "VTK could not read the Exodus II file");
  reader->SetAllArrayStatus(vtkExodusIIReader::NODAL, 1);
  reader->SetAllArrayStatus(vtkExodusIIReader::ELEM_BLOCK, 1);
  reader->GenerateObjectIdCellArrayOff();
  reader->GenerateGlobalElementIdArrayOff();
  reader->GenerateGlobalNodeIdArrayOff();
  const int steps = reader->GetNumberOfTimeSteps();
  std::vector<double> times;
  vtkInformation* info = reader->GetOutputInformation(0);
  if (info != nullptr && info->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS())) {
    const int n = info->Length(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
    const double* t = info->Get(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
    times.assign(t, t + n);
  }

  for (int s = 0; s < std::max(steps, 1); ++s) {
    reader->SetTimeStep(s);
    {
      StderrCapture library_output;
      reader->Update();
      if (capture.failed() || reader->GetErrorCode() != 0) library_output.take();
    }
    capture.check(reader, "VTK could not read the Exodus II file");
    std::string skipped;
    vtkSmartPointer<vtkUnstructuredGrid> mesh = volume_parts(reader->GetOutput(), skipped);
    if (mesh == nullptr)
      throw Error(file, "blocks", "no element block holds volume elements");
    if (series != nullptr)
      series->add(mesh, static_cast<std::size_t>(s) < times.size() ? times[static_cast<std::size_t>(s)] : 0.0);
  }
}

}  // namespace

Dataset read_exodus(const fs::path& path, const ReadOptions& options) {
  const std::string file = path.string();
  require_nonempty_file(file);
  check_magic(file);
  // The Exodus library crashes on some damaged files: read once in a child first.
  dry_run_isolated(file, "", fs::file_size(path), options.max_memory, [&](const Progress&) { read_steps(file, nullptr); });
  MeshSeries series(file, options);
  read_steps(file, &series);
  return series.finish();
}

}  // namespace volsig::io::detail
