// SPDX-License-Identifier: MIT
#pragma once
// What `volsig info` reports about a dataset, as a plain value (the CLI prints it as text
// or JSON; the server will send it as JSON).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "volsig/dataset.hpp"

namespace volsig {

struct DatasetSummary {
  DatasetKind kind = DatasetKind::structured;
  std::optional<Index3> dims;           // grids only
  std::optional<Vec3> spacing;          // grids only
  std::optional<Vec3> origin;           // grids only: the world position of node (0,0,0)
  std::optional<std::array<double, 9>> direction;  // grids only: row-major, columns = axes
  std::size_t points = 0;               // grid nodes or mesh points
  std::size_t cells = 0;                // grid cells or tetrahedra
  std::array<double, 6> bounds{};
  std::string array;                    // scalar name
  ScalarType original_type = ScalarType::f32;
  Association association = Association::point;
  ScalarStats range;                    // of the float values, over all time steps
  ScalarStats original_range;           // in the file's own values, over all time steps
  std::size_t time_steps = 1;
  std::vector<double> times;
  EdgeStats edges;                      // grids: from the spacing; meshes: unique edges
};

DatasetSummary summarize(const Dataset& data);
// As `volsig info --json` prints it: one JSON object (2-space indent), `file` as given;
// non-finite numbers are null.
std::string summary_json(const DatasetSummary& summary, const std::string& file);

}  // namespace volsig
