// SPDX-License-Identifier: MIT
#pragma once
// Dataset: one geometry (a grid or a tetrahedral mesh) and one or more time steps of
// scalars over its samples. Static data is a dataset with one step.
#include <string>
#include <variant>
#include <vector>

#include "volsig/geometry.hpp"
#include "volsig/scalars.hpp"

namespace volsig {

enum class DatasetKind { structured, unstructured };

struct Dataset {
  std::variant<GridGeometry, TetMesh> geometry;
  std::vector<ScalarField> steps;  // at least one; each has one value per sample
  std::string source;              // path or description it came from

  DatasetKind kind() const {
    return std::holds_alternative<GridGeometry>(geometry) ? DatasetKind::structured
                                                          : DatasetKind::unstructured;
  }
  bool structured() const { return kind() == DatasetKind::structured; }
  const GridGeometry& grid() const { return std::get<GridGeometry>(geometry); }
  const TetMesh& mesh() const { return std::get<TetMesh>(geometry); }
  GridGeometry& grid() { return std::get<GridGeometry>(geometry); }
  TetMesh& mesh() { return std::get<TetMesh>(geometry); }
  std::size_t sample_count() const;
  std::array<double, 6> bounds() const;

  // Throws volsig::Error when a step's size does not match the geometry, a tet indexes a
  // missing point, spacing is not positive, or there are no steps.
  void validate() const;
};

const char* kind_name(DatasetKind k);  // "structured" / "unstructured"

}  // namespace volsig
