// SPDX-License-Identifier: MIT
#pragma once
// Neighbourhoods of mesh samples (METHODS.md §2): the k nearest neighbours from a k-d tree
// (nanoflann), or the mesh's 1-ring / 2-ring. Built once and shared by every step that
// needs neighbours (gradient, f'', smoothing), as compressed rows.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "volsig/geometry.hpp"

namespace volsig::deriv {

enum class NeighbourhoodKind { knn, ring1, ring2 };

// The one table of neighbourhood names ("knn", "ring1", "ring2"), in enum order; the CLI's
// choices, the registry (volsig/registry.hpp) and the docs list from it.
struct NeighbourhoodInfo {
  NeighbourhoodKind id;
  std::string_view name;
  std::string_view summary;
};
std::span<const NeighbourhoodInfo> neighbourhood_registry();
std::optional<NeighbourhoodKind> parse_neighbourhood(std::string_view name);
std::string_view neighbourhood_name(NeighbourhoodKind kind);

// Row i lists the neighbours of sample i (the sample itself excluded), nearest first for
// k-NN; `distance` holds the Euclidean distance to each.
struct Neighbours {
  NeighbourhoodKind kind = NeighbourhoodKind::knn;
  std::vector<std::size_t> offsets;  // size n + 1
  std::vector<std::uint32_t> index;
  std::vector<float> distance;
  std::size_t merged = 0;  // k-NN: points sharing their exact position with a lower index

  std::size_t size() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  std::span<const std::uint32_t> of(std::size_t i) const {
    return {index.data() + offsets[i], offsets[i + 1] - offsets[i]};
  }
  std::span<const float> distances_of(std::size_t i) const {
    return {distance.data() + offsets[i], offsets[i + 1] - offsets[i]};
  }
};

// k nearest neighbours of every point (k-d tree built once; queries multi-threaded).
// Coincident points are merged: each position is found once, as its lowest-indexed point,
// and never in the rows of the points at it. When k ≥ the number of positions, every other
// position is a neighbour. Ties broken by index, so the result is deterministic.
Neighbours knn_neighbours(const std::vector<Vec3>& points, std::size_t k);
// The points sharing a tet edge with each point (ring1), or those plus their own ring1
// (ring2).
Neighbours ring_neighbours(const TetMesh& mesh, int rings);

}  // namespace volsig::deriv
