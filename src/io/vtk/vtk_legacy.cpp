// SPDX-License-Identifier: MIT
// VTK legacy .vtk: STRUCTURED_POINTS (grid), UNSTRUCTURED_GRID (→ tets) and
// STRUCTURED_GRID (curvilinear → tets), ASCII and BINARY. VTK's legacy parser trusts the
// sizes in the header and allocates them before looking at the data, so the header is
// checked here first: the sizes against ReadOptions::max_samples and, for binary files,
// against what the file can hold at all. An unstructured grid's cell list is walked in
// full before VTK sees it (vtk_legacy_check.cpp): a damaged one crashes VTK's reader.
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

enum class LegacyKind { structured_points, structured_grid, unstructured_grid };

// Reads the text header: the four fixed lines and the geometry keywords that follow them
// before any binary block. Returns the dataset kind.
LegacyKind check_header(const fs::path& path, const ReadOptions& options, bool& binary_out) {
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
  // Geometry keywords up to the first block of data. (Files with a leading FIELD block,
  // like post.vtk, stop the scan there; VTK then checks the rest.)
  while (next_word_line(line)) {
    std::istringstream ls(line);
    ls >> key;
    if (key == "DIMENSIONS") {
      std::int64_t nx = 0, ny = 0, nz = 0;
      if (!(ls >> nx >> ny >> nz)) throw Error(file, "DIMENSIONS", "expected three integers");
      const auto n = checked_product(nx, ny, nz, options.max_samples, file, "DIMENSIONS");
      // Every value takes at least one byte in binary and two characters in ASCII.
      if (n > size) throw Error(file, "DIMENSIONS",
                                std::to_string(n) + " samples cannot fit in a file of " +
                                    std::to_string(size) + " bytes");
    } else if (key == "POINTS") {
      std::int64_t n = -1;
      std::string ptype;
      if (!(ls >> n >> ptype) || n < 0)
        throw Error(file, "POINTS", "expected a count and a type, got \"" + line + "\"");
      check_sample_count(static_cast<std::uint64_t>(n), options.max_samples, file, "POINTS");
      const std::uint64_t bytes = binary ? static_cast<std::uint64_t>(n) * 3 *
                                               std::max<std::uint64_t>(legacy_binary_size(ptype), 1)
                                         : static_cast<std::uint64_t>(n) * 6;
      if (bytes > size)
        throw Error(file, "POINTS",
                    std::to_string(n) + " points cannot fit in a file of " +
                        std::to_string(size) + " bytes");
      break;  // binary point data follows
    } else if (key == "SPACING" || key == "ASPECT_RATIO" || key == "ORIGIN") {
      continue;
    } else {
      break;
    }
  }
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
  const LegacyKind kind = check_header(path, options, binary);
  if (kind == LegacyKind::unstructured_grid) check_legacy_cells(path, file, binary);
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
