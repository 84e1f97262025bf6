// SPDX-License-Identifier: MIT
// .vti and .vtu writers: the chosen time step as the main point scalar (by its name) plus
// WriteOptions::extra_arrays and vector_arrays (the first 3-component one as the active
// vectors), appended raw binary, zlib-compressed when asked. Written through AtomicFile,
// so a failed or interrupted write never leaves a partial target.
#include <vtkCellArray.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLImageDataWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include "io/formats.hpp"
#include "io/vtk/vtk_capture.hpp"
#include "volsig/atomic_file.hpp"
#include "volsig/error.hpp"

namespace volsig::io::detail {

namespace {

const ScalarField& chosen_step(const Dataset& data, const WriteOptions& options,
                               const std::string& file) {
  if (data.steps.empty()) throw Error(file, "scalars", "the dataset has no scalars to write");
  if (options.step >= data.steps.size())
    throw Error(file, "step",
                "step " + std::to_string(options.step) + " does not exist (the dataset has " +
                    std::to_string(data.steps.size()) + ")");
  return data.steps[options.step];
}

vtkSmartPointer<vtkFloatArray> float_array(const ScalarField& f, std::size_t samples,
                                           const std::string& file, const char* fallback) {
  if (f.values.size() != samples)
    throw Error(file, f.name.empty() ? fallback : f.name,
                "expected " + std::to_string(samples) + " values, got " +
                    std::to_string(f.values.size()));
  auto a = vtkSmartPointer<vtkFloatArray>::New();
  a->SetName(f.name.empty() ? fallback : f.name.c_str());
  a->SetNumberOfComponents(1);
  // Borrow the values (save = 1: VTK never frees or writes them), no copy.
  a->SetArray(const_cast<float*>(f.values.data()), static_cast<vtkIdType>(samples), 1);
  return a;
}

// Interleaved components, borrowed like float_array's values.
vtkSmartPointer<vtkFloatArray> vector_array(const VectorField& v, std::size_t samples,
                                            const std::string& file) {
  if (v.components < 1)
    throw Error(file, v.name, "expected at least 1 component, got " + std::to_string(v.components));
  const std::size_t values = samples * static_cast<std::size_t>(v.components);
  if (v.values.size() != values)
    throw Error(file, v.name,
                "expected " + std::to_string(values) + " values (" + std::to_string(v.components) +
                    " per sample), got " + std::to_string(v.values.size()));
  auto a = vtkSmartPointer<vtkFloatArray>::New();
  a->SetName(v.name.c_str());
  a->SetNumberOfComponents(v.components);  // before SetArray: it counts tuples from it
  a->SetArray(const_cast<float*>(v.values.data()), static_cast<vtkIdType>(values), 1);
  return a;
}

// Extra arrays are looked up by name in ParaView and numpy: a missing or repeated name
// would hide one of them.
void check_name(vtkPointData* pd, const std::string& name, const std::string& file,
                const char* what) {
  if (name.empty() || pd->GetArray(name.c_str()) != nullptr)
    throw Error(file, name.empty() ? what : name,
                "extra and vector arrays need distinct, non-empty names");
}

void add_arrays(vtkPointData* pd, const Dataset& data, const WriteOptions& options,
                const std::string& file) {
  const std::size_t n = data.sample_count();
  auto main = float_array(chosen_step(data, options, file), n, file, "scalars");
  pd->SetScalars(main);
  for (const ScalarField& extra : options.extra_arrays) {
    check_name(pd, extra.name, file, "extra array");
    pd->AddArray(float_array(extra, n, file, "extra"));
  }
  bool active = false;
  for (const VectorField& v : options.vector_arrays) {
    check_name(pd, v.name, file, "vector array");
    auto a = vector_array(v, n, file);
    // VTK's active vectors must have 3 components.
    if (!active && v.components == 3) {
      pd->SetVectors(a);
      active = true;
    } else {
      pd->AddArray(a);
    }
  }
}

template <typename Writer>
void write_with(Writer* writer, const fs::path& path, bool compress) {
  const std::string file = path.string();
  AtomicFile out(path);
  VtkCapture capture(file, "");
  capture.watch(writer);
  writer->SetFileName(out.temporary().c_str());
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();  // raw bytes after "_", no base64 inflation
  writer->SetHeaderTypeToUInt64();
  if (compress)
    writer->SetCompressorTypeToZLib();
  else
    writer->SetCompressorTypeToNone();
  const int ok = writer->Write();
  if (ok == 0 || capture.failed() || writer->GetErrorCode() != 0)
    capture.fail("VTK could not write the file");
  out.commit();
}

}  // namespace

void write_vti(const Dataset& data, const fs::path& path, const WriteOptions& options) {
  const std::string file = path.string();
  if (!data.structured()) throw Error(file, "", "cannot write an unstructured dataset as .vti");
  const GridGeometry& g = data.grid();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(static_cast<int>(g.dims[0]), static_cast<int>(g.dims[1]),
                       static_cast<int>(g.dims[2]));
  image->SetOrigin(g.origin.data());
  image->SetSpacing(g.spacing.data());
  image->SetDirectionMatrix(g.direction.data());
  add_arrays(image->GetPointData(), data, options, file);
  auto writer = vtkSmartPointer<vtkXMLImageDataWriter>::New();
  writer->SetInputData(image);
  write_with(writer.Get(), path, options.compress);
}

void write_vtu(const Dataset& data, const fs::path& path, const WriteOptions& options) {
  const std::string file = path.string();
  TetMesh converted;
  if (data.structured()) converted = grid_to_tets(data.grid());
  const TetMesh& mesh = data.structured() ? converted : data.mesh();

  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(mesh.points.size()));
  for (std::size_t i = 0; i < mesh.points.size(); ++i)
    points->SetPoint(static_cast<vtkIdType>(i), mesh.points[i].data());

  auto offsets = vtkSmartPointer<vtkIdTypeArray>::New();
  auto connectivity = vtkSmartPointer<vtkIdTypeArray>::New();
  offsets->SetNumberOfValues(static_cast<vtkIdType>(mesh.tets.size() + 1));
  connectivity->SetNumberOfValues(static_cast<vtkIdType>(4 * mesh.tets.size()));
  for (std::size_t t = 0; t <= mesh.tets.size(); ++t)
    offsets->SetValue(static_cast<vtkIdType>(t), static_cast<vtkIdType>(4 * t));
  for (std::size_t t = 0; t < mesh.tets.size(); ++t)
    for (std::size_t k = 0; k < 4; ++k)
      connectivity->SetValue(static_cast<vtkIdType>(4 * t + k), mesh.tets[t][k]);
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->SetData(offsets, connectivity);

  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(points);
  grid->SetCells(VTK_TETRA, cells);
  add_arrays(grid->GetPointData(), data, options, file);
  auto writer = vtkSmartPointer<vtkXMLUnstructuredGridWriter>::New();
  writer->SetInputData(grid);
  write_with(writer.Get(), path, options.compress);
}

}  // namespace volsig::io::detail
