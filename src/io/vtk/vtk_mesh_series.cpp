// SPDX-License-Identifier: MIT
// One mesh, many times: see vtk_mesh_series.hpp.
#include "io/vtk/vtk_mesh_series.hpp"

#include <vtkAppendFilter.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCellTypes.h>
#include <vtkGenericCell.h>
#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataArray.h>
#include <vtkDataObject.h>
#include <vtkDataSet.h>
#include <vtkInformation.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include "io/convert.hpp"
#include "io/vtk/vtk_convert.hpp"
#include "volsig/error.hpp"

namespace volsig::io::detail {

MeshSeries::MeshSeries(std::string file, ReadOptions options)
    : file_(std::move(file)), options_(std::move(options)) {}

void MeshSeries::add(vtkUnstructuredGrid* grid, double time) {
  if (!have_mesh_) {
    check_sample_count(static_cast<std::uint64_t>(grid->GetNumberOfPoints()),
                       options_.max_samples, file_, "points");
    data_.geometry = mesh_from_unstructured(grid, file_);
    points_ = grid->GetNumberOfPoints();
    cells_ = grid->GetNumberOfCells();
    arrays_ = describe_arrays(grid);
    have_mesh_ = true;
  } else if (grid->GetNumberOfPoints() != points_ || grid->GetNumberOfCells() != cells_) {
    throw Error(file_, "mesh",
                "at time " + format_number(time) + " the mesh has " +
                    std::to_string(grid->GetNumberOfPoints()) + " points and " +
                    std::to_string(grid->GetNumberOfCells()) + " cells, the first time " +
                    std::to_string(points_) + " and " + std::to_string(cells_) +
                    ": volsig reads series on one fixed mesh");
  }
  if (!options_.array.empty() && grid->GetPointData()->GetArray(options_.array.c_str()) == nullptr &&
      grid->GetCellData()->GetArray(options_.array.c_str()) == nullptr)
    return;
  if (options_.max_samples / static_cast<std::uint64_t>(std::max<long long>(points_, 1)) <=
      data_.steps.size())
    throw Error(file_, "times",
                "the series holds more values than the limit of " +
                    std::to_string(options_.max_samples));
  ScalarField f = select_scalars(grid, options_, file_);
  if (options_.array.empty()) options_.array = f.name;  // every later time: the same array
  f.time = time;
  data_.steps.push_back(std::move(f));
}

Dataset MeshSeries::finish() {
  if (!have_mesh_) throw Error(file_, "mesh", "no volume mesh at any time");
  if (data_.steps.empty())
    throw Error(file_, options_.array, "no such array at any time; available: " + arrays_);
  data_.source = file_;
  data_.validate();
  return std::move(data_);
}

namespace {
// Whether any of the part's cell types is three-dimensional (asked of VTK's own cell for
// each distinct type: cell type ids are not ordered by dimension).
bool has_volume_cells(vtkDataSet* d) {
  auto types = vtkSmartPointer<vtkCellTypes>::New();
  d->GetCellTypes(types);
  auto cell = vtkSmartPointer<vtkGenericCell>::New();
  for (vtkIdType i = 0; i < types->GetNumberOfTypes(); ++i) {
    cell->SetCellType(types->GetCellType(i));
    if (cell->GetCellDimension() == 3) return true;
  }
  return false;
}
}  // namespace

vtkSmartPointer<vtkUnstructuredGrid> volume_parts(vtkDataObject* data, std::string& skipped) {
  std::vector<vtkDataSet*> parts;
  auto consider = [&](vtkDataObject* obj, const std::string& name) {
    auto* d = vtkDataSet::SafeDownCast(obj);
    if (d == nullptr || d->GetNumberOfCells() == 0) return;
    if (has_volume_cells(d))
      parts.push_back(d);
    else
      skipped += (skipped.empty() ? "" : ", ") + name;
  };
  if (auto* composite = vtkCompositeDataSet::SafeDownCast(data)) {
    vtkSmartPointer<vtkCompositeDataIterator> it;
    it.TakeReference(composite->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem()) {
      const char* name = it->GetCurrentMetaData()->Get(vtkCompositeDataSet::NAME());
      consider(it->GetCurrentDataObject(), name != nullptr ? name : "part");
    }
  } else {
    consider(data, "data");
  }
  if (parts.empty()) return nullptr;
  if (parts.size() == 1) {
    if (auto* ug = vtkUnstructuredGrid::SafeDownCast(parts.front())) return ug;
  }
  auto append = vtkSmartPointer<vtkAppendFilter>::New();
  append->MergePointsOn();  // parts that meet share their interface points
  for (vtkDataSet* d : parts) append->AddInputData(d);
  append->Update();
  return append->GetOutput();
}

}  // namespace volsig::io::detail
