// SPDX-License-Identifier: MIT
#pragma once
// Internal: VTK data objects → volsig's model. Shared by every VTK reader; only forward
// declarations of VTK classes here, so the heavy headers stay in the .cpp files.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "volsig/dataset.hpp"
#include "volsig/io.hpp"

class vtkDataArray;
class vtkDataSet;
class vtkImageData;
class vtkPointSet;
class vtkUnstructuredGrid;
class vtkStructuredGrid;

namespace volsig::io::detail {

// Size of a file that exists and is not empty; else Error(file, "", "...") — checked
// before VTK sees the file, whose messages for these cases are vague.
std::uintmax_t require_nonempty_file(const std::string& file);

// volsig's type for a VTK type id (VTK_UNSIGNED_CHAR...), or nothing (bit, string...).
std::optional<ScalarType> scalar_type_from_vtk(int vtk_type, int type_size);
int vtk_type_from_scalar(ScalarType type);

// Converts a 1-component array (any numeric type) into a field named after it.
ScalarField field_from_array(vtkDataArray* array, const std::string& file);

// Picks the scalar of a data set: options.array by name, else the first 1-component
// point array, else the first 1-component cell array averaged to the points.
ScalarField select_scalars(vtkDataSet* data, const ReadOptions& options, const std::string& file);

// Names of the 1-component point and cell arrays, for "unknown array" messages.
std::string describe_arrays(vtkDataSet* data);

GridGeometry grid_from_image(vtkImageData* image);
std::vector<Vec3> points_of(vtkPointSet* data);
// Tetrahedra kept; hexahedra (5 tets), voxels (5), wedges (3) and pyramids (2) split;
// anything else is an Error(file, "cells", ...).
TetMesh mesh_from_unstructured(vtkUnstructuredGrid* grid, const std::string& file);
// A curvilinear grid as tets, 5 per hexahedron (grid_to_tets).
TetMesh mesh_from_structured(vtkStructuredGrid* grid, const std::string& file);

// The time of a data set when its field data says so ("TimeValue" or "TimeStep").
std::optional<double> time_of(vtkDataSet* data);

// Whole data sets: geometry plus the selected scalar as the one step.
Dataset dataset_from_image(vtkImageData* image, const ReadOptions& options,
                           const std::string& file);
Dataset dataset_from_unstructured(vtkUnstructuredGrid* grid, const ReadOptions& options,
                                  const std::string& file);
Dataset dataset_from_structured(vtkStructuredGrid* grid, const ReadOptions& options,
                                const std::string& file);

}  // namespace volsig::io::detail
