// SPDX-License-Identifier: MIT
#pragma once
// Internal: the time-varying mesh readers (OpenFOAM, EnSight, Exodus II) hand over one
// VTK data set per time; MeshSeries keeps the first one's mesh as the dataset's geometry
// and one scalar step per time. Only forward declarations of VTK classes here.
#include <string>

#include <vtkSmartPointer.h>

#include "volsig/dataset.hpp"
#include "volsig/io.hpp"

class vtkDataObject;
class vtkUnstructuredGrid;

namespace volsig::io::detail {

class MeshSeries {
 public:
  MeshSeries(std::string file, ReadOptions options);

  // Adds the step at `time`. A mesh whose point or cell count differs from the first
  // one's is an Error (volsig holds one geometry per series). A time that lacks the
  // chosen array (a field OpenFOAM wrote at some times only) is skipped.
  void add(vtkUnstructuredGrid* grid, double time);
  // Throws when no step held the array.
  Dataset finish();

 private:
  std::string file_;
  ReadOptions options_;
  Dataset data_;
  bool have_mesh_ = false;
  long long points_ = 0, cells_ = 0;
  std::string arrays_;  // what the first time held, for the "no such array" message
};

// The volume parts of a composite data set (multi-block, any depth) as one unstructured
// grid: parts without 3D cells (boundary patches, surfaces) are left out, and parts that
// meet are joined at their shared points (same position). Null when there is none;
// `skipped` names the parts left out.
vtkSmartPointer<vtkUnstructuredGrid> volume_parts(vtkDataObject* data, std::string& skipped);

}  // namespace volsig::io::detail
