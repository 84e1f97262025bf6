// SPDX-License-Identifier: MIT
#pragma once
// The two geometries volsig works on (METHODS.md §1): regular grids and tetrahedral meshes.
// Both hold geometry only; scalars live in ScalarField, so a time series shares its
// geometry across steps (see dataset.hpp).
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace volsig {

using Vec3 = std::array<double, 3>;
using Index3 = std::array<std::int64_t, 3>;

// nx × ny × nz nodes, x fastest; node (i,j,k) sits at origin + direction·(i·sx, j·sy, k·sz).
struct GridGeometry {
  Index3 dims{0, 0, 0};
  Vec3 origin{0, 0, 0};
  Vec3 spacing{1, 1, 1};  // per axis, > 0; every derivative uses it (anisotropic CT)
  std::array<double, 9> direction{1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major, columns = axes

  std::size_t node_count() const {
    return static_cast<std::size_t>(dims[0]) * static_cast<std::size_t>(dims[1]) *
           static_cast<std::size_t>(dims[2]);
  }
  std::size_t index(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return static_cast<std::size_t>(i + dims[0] * (j + dims[1] * k));
  }
  Vec3 position(std::int64_t i, std::int64_t j, std::int64_t k) const;
  // Axis-aligned bounds [xmin,xmax, ymin,ymax, zmin,zmax] of the node positions.
  std::array<double, 6> bounds() const;
  bool axis_aligned() const;  // direction is the identity
  // The linear map from world offsets (a point minus origin) to index coordinates:
  // (direction · diag(spacing))⁻¹, row-major. Throws volsig::Error naming "direction" when
  // the direction matrix is singular.
  std::array<double, 9> world_to_index() const;
};

// n³ nodes spanning [lo, hi]³ (spacing (hi − lo)/(n − 1)): the synthetic fields' grids.
GridGeometry cube_grid(std::int64_t n, double lo = 0.0, double hi = 1.0);

using Tet = std::array<std::uint32_t, 4>;

// Points and tetrahedra (4 point indices each, either orientation).
struct TetMesh {
  std::vector<Vec3> points;
  std::vector<Tet> tets;

  std::array<double, 6> bounds() const;
};

// Signed volume of tet t: positive when (p1−p0, p2−p0, p3−p0) is right-handed. Meshes
// may hold either orientation (tetraMesh.vtk has both).
double signed_volume(const TetMesh& mesh, const Tet& t);

// Face adjacency: neighbour[4·t + f] is the tet across face f of tet t (the face opposite
// vertex f), or -1 on the boundary. Computed on demand: O(T log T).
struct FaceAdjacency {
  std::vector<std::int64_t> neighbour;
  std::size_t boundary_faces = 0;
  std::size_t nonmanifold_faces = 0;  // faces shared by more than two tets (left unpaired)
};
FaceAdjacency compute_face_adjacency(const TetMesh& mesh);

// Mean and max length over the unique edges of the mesh (METHODS.md §1).
struct EdgeStats {
  std::size_t edges = 0;
  double mean = 0.0;
  double max = 0.0;
};
EdgeStats compute_edge_stats(const TetMesh& mesh);

// A structured grid as a tetrahedral mesh, 5 tets per hexahedron in the alternating
// (checkerboard) pattern so that neighbouring hexes share their face diagonals.
// `points` gives each node's position (a curvilinear grid); empty = the regular grid's.
TetMesh grid_to_tets(const Index3& dims, const std::vector<Vec3>& points);
TetMesh grid_to_tets(const GridGeometry& grid);

}  // namespace volsig
