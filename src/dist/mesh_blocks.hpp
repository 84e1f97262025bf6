// SPDX-License-Identifier: MIT
#pragma once
// The blocks of a distributed mesh and their ghosts (docs/DISTRIBUTED.md): DIY's k-d tree
// cuts every rank's share of the points into blocks; each block gathers the ghost points
// its own points' k nearest neighbours may be, and, where a k-NN fit is ill-conditioned
// and the mesh has tets, the ghost cells and points its 1-ring and 2-ring fits read.
#include <cstdint>
#include <optional>
#include <vector>

#include "dist/diy_layer.hpp"
#include "volsig/derivatives.hpp"
#include "volsig/dist.hpp"

namespace volsig::dist::detail {

// One block: its own points and their ghosts, by index in the whole mesh.
struct MeshBlock {
  int gid = 0;
  std::vector<std::uint64_t> index;  // ascending: own and ghost points
  std::vector<Vec3> points;
  std::vector<float> values;
  std::vector<std::uint32_t> own;  // the own points' places in `index`, ascending
  std::vector<Tet> tets;           // ghost cells around the ill-conditioned own points (local indices)
  std::optional<deriv::Neighbours> knn;  // the points' k nearest neighbours, when already found
};

struct MeshGathering {
  std::uint64_t ghost_points = 0, ghost_tets = 0;  // this rank's blocks
  std::uint64_t ill_conditioned = 0;               // own points over every rank
  int kd_rounds = 0;
  layer::Traffic traffic;  // bytes this rank sent: the k-d tree's not counted
};

// What the blocks gather: everything their fits read; or, for the tests' controls, the
// ghost points only, or nothing.
enum class Ghosts { none, points, points_and_cells };

// This rank's blocks (`blocks` in all, a power of two ≥ the ranks) from its share: after
// it, every own point's k nearest neighbours (knn_neighbours' rule) are among its block's
// points, and where its linear `gradient` fit over them is ill-conditioned, so are the
// tets of its 1-ring and 2-ring (deriv::ring_neighbours) and their points. A collective.
std::vector<MeshBlock> mesh_blocks(const MeshSource& source, MeshShare share, int blocks, std::size_t k,
                                   deriv::Gradient gradient, Ghosts ghosts, MeshGathering& gathering);

}  // namespace volsig::dist::detail
