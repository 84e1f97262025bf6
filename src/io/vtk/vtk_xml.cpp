// SPDX-License-Identifier: MIT
// VTK XML .vti / .vtu / .vts, in any encoding VTK writes (ascii, inline base64, appended
// raw or base64, zlib/lz4/lzma): VTK's XML readers handle all of them.
//
// .vti keeps to the memory rule "a grid loads in at most 1.1× its float size plus the
// file's size": the chosen array is read in z-slabs (UpdateExtent) and each slab is
// converted into the pre-allocated float array, so the native array is never whole in
// memory beside the float one.
#include <cstring>
#include <fstream>
#include <vtkDataArray.h>
#include <vtkDataArraySelection.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkStructuredGrid.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLStructuredGridReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>

#include "io/convert.hpp"
#include "io/formats.hpp"
#include "io/vtk/vtk_capture.hpp"
#include "io/vtk/vtk_convert.hpp"
#include "io/vtk/vtk_xml_check.hpp"
#include "volsig/error.hpp"
#include "volsig/huge_pages.hpp"
#include "volsig/read_cancel.hpp"

namespace volsig::io::detail {

namespace {

// The whole extent from the file's header (UpdateInformation reads no data).
std::array<int, 6> whole_extent(vtkAlgorithm* reader, const std::string& file,
                                const ReadOptions& options) {
  std::array<int, 6> ext{0, -1, 0, -1, 0, -1};
  vtkInformation* info = reader->GetOutputInformation(0);
  if (info == nullptr || !info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
    throw Error(file, "WholeExtent", "missing");
  info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), ext.data());
  checked_product(std::int64_t{ext[1]} - ext[0] + 1, std::int64_t{ext[3]} - ext[2] + 1,
                  std::int64_t{ext[5]} - ext[4] + 1, options.max_samples, file, "WholeExtent");
  return ext;
}

vtkDataArray* chosen_point_array(vtkImageData* image, const std::string& name) {
  vtkPointData* pd = image->GetPointData();
  if (!name.empty()) return pd->GetArray(name.c_str());
  for (int i = 0; i < pd->GetNumberOfArrays(); ++i) {
    vtkDataArray* a = pd->GetArray(i);
    if (a != nullptr && a->GetNumberOfComponents() == 1 &&
        scalar_type_from_vtk(a->GetDataType(), a->GetDataTypeSize()))
      return a;
  }
  return nullptr;
}

// VTK allocates from each binary array's header unchecked (vtk_xml_check.hpp). No
// array of a dataset of N samples needs more than 192 bytes per sample: a tetrahedral
// mesh's connectivity, about 6 tets of 4 ids of 8 bytes per point, is the largest.
void check_data_headers(const fs::path& path, const std::string& file, const ReadOptions& options) {
  const std::uint64_t per_sample = 192;
  const std::uint64_t max_bytes = options.max_samples > UINT64_MAX / per_sample ? UINT64_MAX : options.max_samples * per_sample;
  check_xml_data_headers(path, file, max_bytes);
}

}  // namespace

Dataset read_vti(const fs::path& path, const ReadOptions& options) {
  const std::string file = path.string();
  require_nonempty_file(file);
  check_data_headers(path, file, options);
  VtkCapture capture(file, "");
  auto reader = vtkSmartPointer<vtkXMLImageDataReader>::New();
  capture.watch(reader);
  reader->SetFileName(file.c_str());
  reader->UpdateInformation();
  capture.check(reader, "not a readable VTK ImageData file");
  const std::array<int, 6> whole = whole_extent(reader, file, options);
  const std::int64_t nx = whole[1] - whole[0] + 1, ny = whole[3] - whole[2] + 1,
                     nz = whole[5] - whole[4] + 1;

  // Slabs of 8–32 slices: few enough pipeline runs, small next to the float array.
  const int slab = static_cast<int>(std::clamp<std::int64_t>(nz / 32, 8, 32));
  auto read_slab = [&](int z0, int z1) -> vtkImageData* {
    std::array<int, 6> ext{whole[0], whole[1], whole[2], whole[3], z0, z1};
    // vtkXMLStructuredDataReader hides vtkAlgorithm::UpdateExtent with a member array.
    static_cast<vtkAlgorithm*>(reader)->UpdateExtent(ext.data());
    capture.check(reader, "VTK could not read the data");
    vtkImageData* out = reader->GetOutput();
    if (out == nullptr) capture.fail("no image data in the file");
    return out;
  };

  const int first_end = std::min(whole[4] + slab - 1, whole[5]);
  vtkImageData* out = read_slab(whole[4], first_end);
  vtkDataArray* array = chosen_point_array(out, options.array);
  if (array == nullptr || array->GetNumberOfComponents() != 1 ||
      !scalar_type_from_vtk(array->GetDataType(), array->GetDataTypeSize())) {
    // Cell data (averaged to points needs the whole grid), a vector array, or an unknown
    // name: read everything and let the general path choose or explain.
    static_cast<vtkAlgorithm*>(reader)->UpdateExtent(whole.data());
    capture.check(reader, "VTK could not read the data");
    return dataset_from_image(reader->GetOutput(), options, file);
  }
  const std::string name = array->GetName() != nullptr ? array->GetName() : "scalars";
  const int vtk_type = array->GetDataType();
  const ScalarType type = *scalar_type_from_vtk(vtk_type, array->GetDataTypeSize());
  // From now on only the chosen array is decoded.
  reader->GetPointDataArraySelection()->DisableAllArrays();
  reader->GetPointDataArraySelection()->EnableArray(name.c_str());
  reader->GetCellDataArraySelection()->DisableAllArrays();

  Dataset d;
  d.source = file;
  GridGeometry g = grid_from_image(out);
  g.dims = {nx, ny, nz};
  d.geometry = g;
  ScalarField field;
  field.name = name;
  field.original_type = type;
  resize_on_huge_pages(field.values.own(), static_cast<std::size_t>(nx * ny * nz));
  if (auto t = time_of(out)) field.time = *t;
  ScalarStats acc;
  const std::size_t slice = static_cast<std::size_t>(nx * ny);
  const std::size_t bytes = scalar_type_size(type);
  for (int z0 = whole[4]; z0 <= whole[5]; z0 += slab) {
    check_read_cancelled();
    const int z1 = std::min(z0 + slab - 1, whole[5]);
    if (z0 != whole[4]) out = read_slab(z0, z1);
    vtkDataArray* a = out->GetPointData()->GetArray(name.c_str());
    int oe[6];
    out->GetExtent(oe);
    if (a == nullptr || a->GetDataType() != vtk_type || a->GetNumberOfComponents() != 1 ||
        oe[0] != whole[0] || oe[1] != whole[1] || oe[2] != whole[2] || oe[3] != whole[3] ||
        oe[4] > z0 || oe[5] < z1 ||
        a->GetNumberOfTuples() != static_cast<vtkIdType>(slice) * (oe[5] - oe[4] + 1))
      capture.fail("array " + name + " could not be read for slices " + std::to_string(z0) +
                   "–" + std::to_string(z1));
    const auto* src = static_cast<const unsigned char*>(a->GetVoidPointer(0)) +
                      static_cast<std::size_t>(z0 - oe[4]) * slice * bytes;
    convert_chunk(src, type, static_cast<std::size_t>(z1 - z0 + 1) * slice, false,
                  field.values.own().data() + static_cast<std::size_t>(z0 - whole[4]) * slice, acc);
  }
  finish_field(field, acc);
  d.steps.push_back(std::move(field));
  try {
    d.validate();
  } catch (const Error& e) {
    throw e.with_file(file);
  }
  return d;
}

// VTK 9.1 allocates the NumberOfPoints a <Piece> claims before reading anything, and
// GetNumberOfPoints() is 0 after UpdateInformation: check the claims in the header text.
void check_piece_sizes(const std::string& file, const ReadOptions& options) {
  std::ifstream in(file, std::ios::binary);
  std::string head(1 << 16, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  for (const char* key : {"NumberOfPoints=\"", "NumberOfCells=\""}) {
    std::uint64_t total = 0;
    for (std::size_t at = head.find(key); at != std::string::npos; at = head.find(key, at + 1)) {
      const char* p = head.c_str() + at + std::strlen(key);
      char* end = nullptr;
      const unsigned long long n = std::strtoull(p, &end, 10);
      if (end == p || *end != '"' || *p == '-')
        throw Error(file, key[8] == 'P' ? "NumberOfPoints" : "NumberOfCells", "expected a count");
      total += n;
      if (total > options.max_samples)
        check_sample_count(total, options.max_samples, file,
                           key[8] == 'P' ? "NumberOfPoints" : "NumberOfCells");
    }
  }
}

Dataset read_vtu(const fs::path& path, const ReadOptions& options) {
  const std::string file = path.string();
  require_nonempty_file(file);
  check_data_headers(path, file, options);
  check_piece_sizes(file, options);
  VtkCapture capture(file, "");
  auto reader = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
  capture.watch(reader);
  reader->SetFileName(file.c_str());
  reader->UpdateInformation();
  capture.check(reader, "not a readable VTK UnstructuredGrid file");
  reader->Update();
  capture.check(reader, "VTK could not read the data");
  vtkUnstructuredGrid* out = reader->GetOutput();
  if (out == nullptr || out->GetNumberOfPoints() == 0) capture.fail("no points in the file");
  return dataset_from_unstructured(out, options, file);
}

Dataset read_vts(const fs::path& path, const ReadOptions& options) {
  const std::string file = path.string();
  require_nonempty_file(file);
  check_data_headers(path, file, options);
  VtkCapture capture(file, "");
  auto reader = vtkSmartPointer<vtkXMLStructuredGridReader>::New();
  capture.watch(reader);
  reader->SetFileName(file.c_str());
  reader->UpdateInformation();
  capture.check(reader, "not a readable VTK StructuredGrid file");
  whole_extent(reader, file, options);
  reader->Update();
  capture.check(reader, "VTK could not read the data");
  vtkStructuredGrid* out = reader->GetOutput();
  if (out == nullptr || out->GetNumberOfPoints() == 0) capture.fail("no points in the file");
  return dataset_from_structured(out, options, file);
}

}  // namespace volsig::io::detail
