// SPDX-License-Identifier: MIT
#pragma once
// Internal: a structural check of a legacy .vtk dataset's geometry before VTK reads it.
// VTK's legacy readers trust what they read: a damaged point count in a BINARY CELLS
// block makes vtkCellArray::AppendLegacyFormat read past its buffer, and a FIELD block
// that does not read makes the structured readers call Delete() on a null pointer; both
// crash the process (docs/FORMATS.md, "Legacy VTK cell lists" and "Legacy VTK geometry").
// The check walks the file the way VTK's reader for the kind will (FIELD arrays,
// DIMENSIONS, EXTENT, SPACING, ORIGIN, BLANKING, POINTS, METADATA, CELLS in the old and
// the 5.1 layout, CELL_TYPES) up to the attributes, checks every size against the file
// and the sample limit, and throws Error(file, "CELLS"/"FIELD"/..., ...) at the first
// thing VTK would misread. No VTK headers: it is plain parsing.
#include <cstdint>
#include <filesystem>
#include <string>

namespace volsig::io::detail {

// Bytes per value of a legacy array type in BINARY files; 0 for the variable-size ones
// (bits, strings, variants) and unknown names. vtkIdType is written as 32-bit ints.
std::uint64_t legacy_binary_size(std::string type);

enum class LegacyKind { structured_points, structured_grid, unstructured_grid };

struct LegacySummary {
  bool checked = false;  // false: the walk stopped at a section it does not know
  std::uint64_t points = 0, cells = 0;
};

// `binary`: the file's third line says BINARY. Throws on a keyword the kind's reader does
// not know, sizes past `max_samples` or the file, a cell list that does not add up, a
// point index out of range, an unknown cell type or a block the file is too short for;
// returns what it saw.
LegacySummary check_legacy_dataset(const std::filesystem::path& path, const std::string& file, bool binary,
                                   LegacyKind kind, std::uint64_t max_samples);

}  // namespace volsig::io::detail
