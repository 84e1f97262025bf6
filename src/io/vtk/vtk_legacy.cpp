// SPDX-License-Identifier: MIT
// VTK legacy .vtk: STRUCTURED_POINTS (grid), UNSTRUCTURED_GRID (→ tets) and
// STRUCTURED_GRID (curvilinear → tets), ASCII and BINARY. VTK's legacy parser trusts the
// sizes in the header and allocates them before looking at the data, and its readers
// crash on some damaged blocks, so the geometry is walked first (vtk_legacy_check.cpp):
// the sizes against ReadOptions::max_samples and what the file can hold, FIELD blocks,
// and an unstructured grid's cell list in full.
#include <vtkDataReader.h>
#include <vtkSmartPointer.h>
#include <vtkStructuredGrid.h>
#include <vtkStructuredGridReader.h>
#include <vtkStructuredPoints.h>
#include <vtkStructuredPointsReader.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridReader.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include "io/convert.hpp"
#include "io/formats.hpp"
#include "io/vtk/vtk_capture.hpp"
#include "io/vtk/vtk_convert.hpp"
#include "io/vtk/vtk_legacy_check.hpp"
#include "volsig/error.hpp"

namespace volsig::io::detail {

namespace {

// Reads the text header's four fixed lines. Returns the dataset kind.
LegacyKind check_header(const fs::path& path, bool& binary_out) {
  const std::string file = path.string();
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) throw Error(file, "", "cannot open: " + ec.message());
  if (size == 0) throw Error(file, "", "empty file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(file, "", "cannot open");
  std::string head(static_cast<std::size_t>(std::min<std::uintmax_t>(size, 1 << 16)), '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  std::istringstream lines(head);
  std::string line;
  std::getline(lines, line);
  if (line.rfind("# vtk DataFile Version", 0) != 0)
    throw Error(file, "header",
                "not a VTK legacy file (expected \"# vtk DataFile Version\" on line 1)");
  std::getline(lines, line);  // title
  auto next_word_line = [&](std::string& out) {
    while (std::getline(lines, out)) {
      if (out.find_first_not_of(" \t\r") != std::string::npos) return true;
    }
    return false;
  };
  std::string encoding;
  if (!next_word_line(line)) throw Error(file, "header", "truncated header");
  std::istringstream(line) >> encoding;
  std::transform(encoding.begin(), encoding.end(), encoding.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  if (encoding != "ASCII" && encoding != "BINARY")
    throw Error(file, "header", "expected ASCII or BINARY on line 3, got \"" + line + "\"");
  const bool binary = encoding == "BINARY";
  binary_out = binary;
  std::string key, type;
  if (!next_word_line(line)) throw Error(file, "DATASET", "truncated header");
  std::istringstream(line) >> key >> type;
  if (key != "DATASET")
    throw Error(file, "DATASET", "expected a DATASET line, got \"" + line + "\"");
  LegacyKind kind;
  if (type == "STRUCTURED_POINTS")
    kind = LegacyKind::structured_points;
  else if (type == "STRUCTURED_GRID")
    kind = LegacyKind::structured_grid;
  else if (type == "UNSTRUCTURED_GRID")
    kind = LegacyKind::unstructured_grid;
  else
    throw Error(file, "DATASET",
                "dataset type " + type +
                    " is not supported: expected STRUCTURED_POINTS, STRUCTURED_GRID or "
                    "UNSTRUCTURED_GRID");
  return kind;
}

template <typename Reader>
vtkSmartPointer<Reader> run_reader(const fs::path& path, VtkCapture& capture) {
  auto reader = vtkSmartPointer<Reader>::New();
  capture.watch(reader);
  reader->SetFileName(path.c_str());
  // Every SCALARS and FIELD array, so options.array can pick any of them.
  reader->ReadAllScalarsOn();
  reader->ReadAllFieldsOn();
  reader->Update();
  capture.check(reader, "VTK could not read the file");
  return reader;
}

}  // namespace

Dataset read_vtk_legacy(const fs::path& path, const ReadOptions& options) {
  const std::string file = path.string();
  bool binary = false;
  const LegacyKind kind = check_header(path, binary);
  check_legacy_dataset(path, file, binary, kind, options.max_samples);
  VtkCapture capture(file, "");
  switch (kind) {
    case LegacyKind::structured_points: {
      auto reader = run_reader<vtkStructuredPointsReader>(path, capture);
      vtkStructuredPoints* out = reader->GetOutput();
      if (out == nullptr || out->GetNumberOfPoints() == 0)
        capture.fail("no structured points in the file");
      return dataset_from_image(out, options, file);
    }
    case LegacyKind::structured_grid: {
      auto reader = run_reader<vtkStructuredGridReader>(path, capture);
      vtkStructuredGrid* out = reader->GetOutput();
      if (out == nullptr || out->GetNumberOfPoints() == 0)
        capture.fail("no grid points in the file");
      return dataset_from_structured(out, options, file);
    }
    case LegacyKind::unstructured_grid: {
      auto reader = run_reader<vtkUnstructuredGridReader>(path, capture);
      vtkUnstructuredGrid* out = reader->GetOutput();
      if (out == nullptr || out->GetNumberOfPoints() == 0)
        capture.fail("no points in the file");
      return dataset_from_unstructured(out, options, file);
    }
  }
  throw Error(file, "DATASET", "unsupported dataset type");
}

}  // namespace volsig::io::detail
