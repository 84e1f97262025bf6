// SPDX-License-Identifier: MIT
#pragma once
// Internal: a structural check of a legacy .vtk UNSTRUCTURED_GRID before VTK reads it.
// vtkUnstructuredGridReader trusts the cell list: a damaged point count in a BINARY
// CELLS block makes vtkCellArray::AppendLegacyFormat read past its buffer and crash the
// process (docs/FORMATS.md, "Legacy VTK cell lists"). The check walks the file the way
// VTK's reader will (FIELD arrays, POINTS, METADATA, CELLS in the old and the 5.1
// layout, CELL_TYPES) and throws Error(file, "CELLS"/"CELL_TYPES"/..., ...) at the first
// thing VTK would misread. No VTK headers: it is plain parsing.
#include <cstdint>
#include <filesystem>
#include <string>

namespace volsig::io::detail {

// Bytes per value of a legacy array type in BINARY files; 0 for the variable-size ones
// (bits, strings, variants) and unknown names. vtkIdType is written as 32-bit ints.
std::uint64_t legacy_binary_size(std::string type);

struct LegacyCellSummary {
  bool checked = false;  // false: the walk stopped at a section it does not know
  std::uint64_t points = 0, cells = 0;
};

// `binary`: the file's third line says BINARY. Throws on a cell list that does not add
// up, a point index out of range, an unknown cell type or a block the file is too short
// for; returns what it saw.
LegacyCellSummary check_legacy_cells(const std::filesystem::path& path, const std::string& file,
                                     bool binary);

}  // namespace volsig::io::detail
