// SPDX-License-Identifier: MIT
// VTK data objects → volsig's Dataset. Scalars go through convert_to_field so every
// reader records the on-disk type and range the same way.
#include "io/vtk/vtk_convert.hpp"

#include <vtkCellData.h>
#include <vtkCellTypes.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkStructuredGrid.h>
#include <vtkType.h>
#include <vtkUnstructuredGrid.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <vector>

#include "io/convert.hpp"
#include "volsig/error.hpp"

namespace volsig::io::detail {

std::uintmax_t require_nonempty_file(const std::string& file) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(status)) throw Error(file, "", "no such file");
  if (std::filesystem::is_directory(status)) throw Error(file, "", "is a directory, not a file");
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) throw Error(file, "", "cannot read: " + ec.message());
  if (size == 0) throw Error(file, "", "empty file");
  return size;
}

std::optional<ScalarType> scalar_type_from_vtk(int vtk_type, int type_size) {
  switch (vtk_type) {
    case VTK_UNSIGNED_CHAR: return ScalarType::u8;
    case VTK_CHAR:  // plain char is signed on the platforms VTK's readers produce it on
    case VTK_SIGNED_CHAR: return ScalarType::i8;
    case VTK_UNSIGNED_SHORT: return ScalarType::u16;
    case VTK_SHORT: return ScalarType::i16;
    case VTK_UNSIGNED_INT: return ScalarType::u32;
    case VTK_INT: return ScalarType::i32;
    case VTK_UNSIGNED_LONG:
    case VTK_UNSIGNED_LONG_LONG: return type_size == 4 ? ScalarType::u32 : ScalarType::u64;
    case VTK_LONG:
    case VTK_LONG_LONG:
    case VTK_ID_TYPE: return type_size == 4 ? ScalarType::i32 : ScalarType::i64;
    case VTK_FLOAT: return ScalarType::f32;
    case VTK_DOUBLE: return ScalarType::f64;
    default: return std::nullopt;
  }
}

int vtk_type_from_scalar(ScalarType type) {
  switch (type) {
    case ScalarType::u8: return VTK_UNSIGNED_CHAR;
    case ScalarType::i8: return VTK_SIGNED_CHAR;
    case ScalarType::u16: return VTK_UNSIGNED_SHORT;
    case ScalarType::i16: return VTK_SHORT;
    case ScalarType::u32: return VTK_UNSIGNED_INT;
    case ScalarType::i32: return VTK_INT;
    case ScalarType::u64: return VTK_UNSIGNED_LONG_LONG;
    case ScalarType::i64: return VTK_LONG_LONG;
    case ScalarType::f32: return VTK_FLOAT;
    case ScalarType::f64: return VTK_DOUBLE;
  }
  return VTK_FLOAT;
}

ScalarField field_from_array(vtkDataArray* array, const std::string& file) {
  const std::string name = array->GetName() != nullptr ? array->GetName() : "scalars";
  if (array->GetNumberOfComponents() != 1)
    throw Error(file, name,
                "has " + std::to_string(array->GetNumberOfComponents()) +
                    " components; only 1-component arrays are scalars");
  const auto type = scalar_type_from_vtk(array->GetDataType(), array->GetDataTypeSize());
  if (!type)
    throw Error(file, name,
                std::string("unsupported array type ") + array->GetDataTypeAsString());
  ScalarField field;
  field.name = name;
  const auto n = static_cast<std::size_t>(array->GetNumberOfTuples());
  // The readers build contiguous (array-of-structs) arrays, so this is no copy.
  convert_to_field(array->GetVoidPointer(0), *type, n, false, field);
  return field;
}

std::string describe_arrays(vtkDataSet* data) {
  std::string out;
  auto list = [&out](vtkFieldData* fd, const char* where) {
    for (int i = 0; i < fd->GetNumberOfArrays(); ++i) {
      vtkDataArray* a = fd->GetArray(i);
      if (a == nullptr || a->GetName() == nullptr) continue;
      out += out.empty() ? "" : ", ";
      out += std::string(a->GetName()) + " (" + where;
      if (a->GetNumberOfComponents() != 1)
        out += ", " + std::to_string(a->GetNumberOfComponents()) + " components: not a scalar";
      out += ")";
    }
  };
  list(data->GetPointData(), "point");
  list(data->GetCellData(), "cell");
  return out.empty() ? "none" : out;
}

namespace {

vtkDataArray* first_scalar(vtkFieldData* fd) {
  for (int i = 0; i < fd->GetNumberOfArrays(); ++i) {
    vtkDataArray* a = fd->GetArray(i);
    if (a != nullptr && a->GetNumberOfComponents() == 1 &&
        scalar_type_from_vtk(a->GetDataType(), a->GetDataTypeSize()))
      return a;
  }
  return nullptr;
}

// Point value = mean of the values of the cells using the point (unweighted, as VTK's
// vtkCellDataToPointData does). A point no cell uses gets NaN: it has no value, and the
// statistics count it as non-finite instead of inventing one.
ScalarField average_cells_to_points(vtkDataSet* data, vtkDataArray* array,
                                    const std::string& file) {
  ScalarField cells = field_from_array(array, file);
  const auto np = static_cast<std::size_t>(data->GetNumberOfPoints());
  const vtkIdType nc = data->GetNumberOfCells();
  if (static_cast<vtkIdType>(cells.values.size()) != nc)
    throw Error(file, cells.name,
                "expected " + std::to_string(nc) + " cell values, got " +
                    std::to_string(cells.values.size()));
  std::vector<double> sum(np, 0.0);
  std::vector<std::uint32_t> count(np, 0);
  vtkSmartPointer<vtkIdList> ids = vtkSmartPointer<vtkIdList>::New();
  for (vtkIdType c = 0; c < nc; ++c) {
    data->GetCellPoints(c, ids);
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k) {
      const vtkIdType p = ids->GetId(k);
      if (p < 0 || static_cast<std::size_t>(p) >= np) continue;  // mesh check reports it
      sum[static_cast<std::size_t>(p)] += cells.values[static_cast<std::size_t>(c)];
      ++count[static_cast<std::size_t>(p)];
    }
  }
  ScalarField field;
  field.name = cells.name;
  field.original_type = cells.original_type;
  field.association = Association::cell_averaged;
  std::vector<float>& out = field.values.own();
  out.resize(np);
  for (std::size_t p = 0; p < np; ++p)
    out[p] = count[p] ? static_cast<float>(sum[p] / count[p]) : std::numeric_limits<float>::quiet_NaN();
  field.original = cells.original;  // the file's own (cell) values
  field.stats = compute_stats(field.values);
  return field;
}

}  // namespace

ScalarField select_scalars(vtkDataSet* data, const ReadOptions& options, const std::string& file) {
  vtkPointData* pd = data->GetPointData();
  vtkCellData* cd = data->GetCellData();
  if (!options.array.empty()) {
    if (vtkDataArray* a = pd->GetArray(options.array.c_str())) return field_from_array(a, file);
    if (vtkDataArray* a = cd->GetArray(options.array.c_str()))
      return average_cells_to_points(data, a, file);
    throw Error(file, options.array, "no such array; available: " + describe_arrays(data));
  }
  if (vtkDataArray* a = first_scalar(pd)) return field_from_array(a, file);
  if (vtkDataArray* a = first_scalar(cd)) return average_cells_to_points(data, a, file);
  throw Error(file, "scalars",
              "no 1-component point or cell array; available: " + describe_arrays(data));
}

GridGeometry grid_from_image(vtkImageData* image) {
  GridGeometry g;
  int dims[3];
  image->GetDimensions(dims);
  double spacing[3];
  image->GetSpacing(spacing);
  // A piece whose extent does not start at 0 has its first node at origin + ext0·spacing
  // (along the direction axes); volsig's grids always start at index 0.
  int ext[6];
  image->GetExtent(ext);
  double first[3];
  image->TransformIndexToPhysicalPoint(ext[0], ext[2], ext[4], first);
  const double* m = image->GetDirectionMatrix()->GetData();
  for (int a = 0; a < 3; ++a) {
    g.dims[a] = dims[a];
    g.origin[a] = first[a];
    g.spacing[a] = spacing[a];
  }
  for (int i = 0; i < 9; ++i) g.direction[static_cast<std::size_t>(i)] = m[i];
  return g;
}

std::vector<Vec3> points_of(vtkPointSet* data) {
  std::vector<Vec3> out;
  vtkPoints* pts = data->GetPoints();
  if (pts == nullptr) return out;
  out.resize(static_cast<std::size_t>(pts->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < pts->GetNumberOfPoints(); ++i)
    pts->GetPoint(i, out[static_cast<std::size_t>(i)].data());
  return out;
}

namespace {

// Cells are cut as Dompierre et al. (1999) do for mixed meshes: every quadrilateral face
// by its diagonal through the face's smallest global point index, and the cell into the
// cone from its own smallest point over the faces that do not hold it. Two cells sharing
// a face see the same smallest index on it, so they cut it the same way and the tets
// conform across the face, whatever order the file lists the cells in; the faces that
// hold the apex are cut through it, which is also their smallest point. The cost is one
// tet more per hexahedron (6 instead of a structured grid's alternating 5).
struct CellFaces {
  int points;
  int faces;
  int face[6][4];  // local corners around each face; face[f][3] = -1 for a triangle
};
// VTK's corner numbering (vtkCellType.h): the hexahedron's bottom 0-3 and top 4-7 run
// the same way round, the wedge's triangles are 0,1,2 and 3,4,5, the pyramid's apex is 4.
constexpr CellFaces kHexahedron{8, 6, {{0, 1, 2, 3}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                       {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}};
constexpr CellFaces kVoxel{8, 6, {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                  {1, 3, 7, 5}, {3, 2, 6, 7}, {2, 0, 4, 6}}};
constexpr CellFaces kWedge{6, 5, {{0, 1, 2, -1}, {3, 4, 5, -1}, {0, 1, 4, 3},
                                  {1, 2, 5, 4}, {2, 0, 3, 5}}};
constexpr CellFaces kPyramid{5, 5, {{0, 1, 2, 3}, {0, 1, 4, -1}, {1, 2, 4, -1},
                                    {2, 3, 4, -1}, {3, 0, 4, -1}}};

const CellFaces* faces_of(int type) {
  switch (type) {
    case VTK_HEXAHEDRON: return &kHexahedron;
    case VTK_VOXEL: return &kVoxel;
    case VTK_WEDGE: return &kWedge;
    case VTK_PYRAMID: return &kPyramid;
    default: return nullptr;
  }
}

int expected_points(int type) {
  if (type == VTK_TETRA) return 4;
  const CellFaces* c = faces_of(type);
  return c != nullptr ? c->points : -1;
}

void split_cell(const CellFaces& cell, const std::uint32_t* p, std::vector<Tet>& out) {
  int apex = 0;
  for (int k = 1; k < cell.points; ++k)
    if (p[k] < p[apex]) apex = k;
  for (int f = 0; f < cell.faces; ++f) {
    const int* q = cell.face[f];
    const int n = q[3] < 0 ? 3 : 4;
    bool holds_apex = false;
    for (int k = 0; k < n; ++k) holds_apex = holds_apex || q[k] == apex;
    if (holds_apex) continue;
    if (n == 3) {
      out.push_back({p[apex], p[q[0]], p[q[1]], p[q[2]]});
      continue;
    }
    int m = 0;
    for (int k = 1; k < 4; ++k)
      if (p[q[k]] < p[q[m]]) m = k;
    const std::uint32_t a = p[q[m]], b = p[q[(m + 1) % 4]], c = p[q[(m + 2) % 4]],
                        d = p[q[(m + 3) % 4]];
    out.push_back({p[apex], a, b, c});
    out.push_back({p[apex], a, c, d});
  }
}

}  // namespace

TetMesh mesh_from_unstructured(vtkUnstructuredGrid* grid, const std::string& file) {
  TetMesh mesh;
  mesh.points = points_of(grid);
  const std::size_t np = mesh.points.size();
  if (np > 0xffffffffu) throw Error(file, "points", "more than 2^32 points");
  const vtkIdType nc = grid->GetNumberOfCells();
  mesh.tets.reserve(static_cast<std::size_t>(nc));
  vtkSmartPointer<vtkIdList> ids = vtkSmartPointer<vtkIdList>::New();
  for (vtkIdType c = 0; c < nc; ++c) {
    const int type = grid->GetCellType(c);
    const int want = expected_points(type);
    if (want < 0) {
      const char* name = vtkCellTypes::GetClassNameFromTypeId(type);
      throw Error(file, "cells",
                  std::string("unsupported cell type ") +
                      (name != nullptr ? name : "unknown") + " (id " + std::to_string(type) +
                      "): expected tetrahedra, hexahedra, wedges or pyramids");
    }
    grid->GetCellPoints(c, ids);
    if (ids->GetNumberOfIds() != want)
      throw Error(file, "cells",
                  "cell " + std::to_string(c) + " of type " + std::to_string(type) + " has " +
                      std::to_string(ids->GetNumberOfIds()) + " points, expected " +
                      std::to_string(want));
    std::uint32_t p[8];
    for (int k = 0; k < want; ++k) {
      const vtkIdType id = ids->GetId(k);
      if (id < 0 || static_cast<std::size_t>(id) >= np)
        throw Error(file, "cells",
                    "cell " + std::to_string(c) + " indexes point " + std::to_string(id) +
                        ", but there are only " + std::to_string(np) + " points");
      p[k] = static_cast<std::uint32_t>(id);
    }
    if (type == VTK_TETRA)
      mesh.tets.push_back({p[0], p[1], p[2], p[3]});
    else
      split_cell(*faces_of(type), p, mesh.tets);
  }
  return mesh;
}

TetMesh mesh_from_structured(vtkStructuredGrid* grid, const std::string& file) {
  int d[3];
  grid->GetDimensions(d);
  const Index3 dims{d[0], d[1], d[2]};
  std::vector<Vec3> points = points_of(grid);
  if (static_cast<std::int64_t>(points.size()) != std::int64_t{d[0]} * d[1] * d[2])
    throw Error(file, "points",
                "expected " + std::to_string(std::int64_t{d[0]} * d[1] * d[2]) +
                    " points for dimensions " + std::to_string(d[0]) + " " +
                    std::to_string(d[1]) + " " + std::to_string(d[2]) + ", got " +
                    std::to_string(points.size()));
  if (points.size() > 0xffffffffu) throw Error(file, "points", "more than 2^32 points");
  return grid_to_tets(dims, points);
}

std::optional<double> time_of(vtkDataSet* data) {
  vtkFieldData* fd = data->GetFieldData();
  if (fd == nullptr) return std::nullopt;
  for (const char* name : {"TimeValue", "TIME", "TimeStep"}) {
    vtkDataArray* a = fd->GetArray(name);
    if (a != nullptr && a->GetNumberOfTuples() >= 1 && a->GetNumberOfComponents() == 1) {
      const double t = a->GetComponent(0, 0);
      if (std::isfinite(t)) return t;
    }
  }
  return std::nullopt;
}

namespace {
Dataset finish(Dataset d, vtkDataSet* data, const ReadOptions& options, const std::string& file) {
  d.source = file;
  ScalarField f = select_scalars(data, options, file);
  if (auto t = time_of(data)) f.time = *t;
  d.steps.push_back(std::move(f));
  try {
    d.validate();
  } catch (const Error& e) {
    throw e.with_file(file);
  }
  return d;
}
}  // namespace

Dataset dataset_from_image(vtkImageData* image, const ReadOptions& options,
                           const std::string& file) {
  Dataset d;
  GridGeometry g = grid_from_image(image);
  checked_product(g.dims[0], g.dims[1], g.dims[2], options.max_samples, file, "dims");
  d.geometry = g;
  return finish(std::move(d), image, options, file);
}

Dataset dataset_from_unstructured(vtkUnstructuredGrid* grid, const ReadOptions& options,
                                  const std::string& file) {
  Dataset d;
  check_sample_count(static_cast<std::uint64_t>(grid->GetNumberOfPoints()), options.max_samples,
                     file, "points");
  d.geometry = mesh_from_unstructured(grid, file);
  return finish(std::move(d), grid, options, file);
}

Dataset dataset_from_structured(vtkStructuredGrid* grid, const ReadOptions& options,
                                const std::string& file) {
  Dataset d;
  check_sample_count(static_cast<std::uint64_t>(grid->GetNumberOfPoints()), options.max_samples,
                     file, "points");
  d.geometry = mesh_from_structured(grid, file);
  return finish(std::move(d), grid, options, file);
}

}  // namespace volsig::io::detail
