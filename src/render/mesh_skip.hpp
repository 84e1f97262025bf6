// SPDX-License-Identifier: MIT
#pragma once
// Empty-space skipping for the tetrahedral caster (METHODS.md §8; the mesh analogue of the
// grid's macro-cells). Inside a tet the channels are convex combinations of its vertices',
// so every sample there looks up table entries within the box spanned by the vertices'
// table coordinates; when no entry of that box has α > 0 the tet adds nothing and the walk
// need not enter it. Per render, the tets are classified against the table and the faces
// between the non-empty region and the rest (empty tets or outside) become the boundary
// that rays enter through: the same BVH and re-entry machinery as a non-convex mesh, so
// the image is the one without skipping (up to rounding of the entry point).
#include <cstdint>
#include <vector>

#include "boundary_bvh.hpp"
#include "sampling.hpp"
#include "tet_walk.hpp"

namespace volsig::render::detail {

// The unpaired face f of tet t (opposite vertex f), ordered so its normal points into t.
BoundaryFace inward_face(const std::vector<Vec3>& points, const TetRecord& t, std::uint32_t tet, int f);

struct SkipRegion {
  std::vector<std::uint8_t> kind;  // per tet: TetKind, | kEmpty where the tet adds nothing
  BoundaryBvh bvh;                 // over the region's boundary faces (unused when `all`)
  bool all = false;                // every tet may add something: walk the mesh's own BVH
};

// Classifies the tets under `table` (channels per vertex `packed`, `stride` floats, the
// table's axes first) and builds the region's BVH, in parallel (the caller's arena).
// Skipping is left off (`all`) when it would not pay: nearly every tet non-empty, or a
// region so fragmented that boundary queries would outnumber the tet steps saved.
SkipRegion skip_region(const std::vector<Vec3>& points, const std::vector<TetRecord>& tets,
                       const std::vector<std::uint8_t>& kind, const TableLookup& lookup,
                       const tf::Table& table, int dims, const float* packed, int stride);

}  // namespace volsig::render::detail
