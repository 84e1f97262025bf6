// SPDX-License-Identifier: MIT
// Five tetrahedra per hexahedron. Corners are numbered by their local offsets
// (bit 0 = +i, bit 1 = +j, bit 2 = +k). Cells whose i+j+k is even use the central tet
// on the odd corners {1,2,4,7}; odd cells use the mirror split on {0,3,5,6}. Neighbouring
// cells then cut their shared face along the same diagonal, so the mesh is conforming.
#include <string>

#include "volsig/error.hpp"

#include "volsig/geometry.hpp"

namespace volsig {

namespace {
constexpr int kEven[5][4] = {{1, 2, 4, 7}, {0, 1, 2, 4}, {3, 1, 2, 7}, {5, 1, 4, 7}, {6, 2, 4, 7}};
constexpr int kOdd[5][4] = {{0, 3, 5, 6}, {1, 0, 3, 5}, {2, 0, 3, 6}, {4, 0, 5, 6}, {7, 3, 5, 6}};
}  // namespace

TetMesh grid_to_tets(const Index3& dims, const std::vector<Vec3>& points) {
  const std::size_t n = static_cast<std::size_t>(dims[0] * dims[1] * dims[2]);
  if (points.size() != n)
    throw Error("", "points", "expected " + std::to_string(n) + " grid points, got " +
                                  std::to_string(points.size()));
  if (n > 0xffffffffu)
    throw Error("", "dims", "a tetrahedral mesh holds at most 2^32 points, the grid has " +
                                std::to_string(n));
  TetMesh mesh;
  mesh.points = points;
  const std::int64_t cx = std::max<std::int64_t>(dims[0] - 1, 0),
                     cy = std::max<std::int64_t>(dims[1] - 1, 0),
                     cz = std::max<std::int64_t>(dims[2] - 1, 0);
  mesh.tets.reserve(static_cast<std::size_t>(5 * cx * cy * cz));
  for (std::int64_t k = 0; k < cz; ++k)
    for (std::int64_t j = 0; j < cy; ++j)
      for (std::int64_t i = 0; i < cx; ++i) {
        std::uint32_t corner[8];
        for (int c = 0; c < 8; ++c)
          corner[c] = static_cast<std::uint32_t>(
              (i + (c & 1)) + dims[0] * ((j + ((c >> 1) & 1)) + dims[1] * (k + ((c >> 2) & 1))));
        const auto& split = ((i + j + k) % 2 == 0) ? kEven : kOdd;
        for (const auto& t : split)
          mesh.tets.push_back({corner[t[0]], corner[t[1]], corner[t[2]], corner[t[3]]});
      }
  return mesh;
}

TetMesh grid_to_tets(const GridGeometry& grid) {
  std::vector<Vec3> points;
  points.reserve(grid.node_count());
  for (std::int64_t k = 0; k < grid.dims[2]; ++k)
    for (std::int64_t j = 0; j < grid.dims[1]; ++j)
      for (std::int64_t i = 0; i < grid.dims[0]; ++i) points.push_back(grid.position(i, j, k));
  return grid_to_tets(grid.dims, points);
}

}  // namespace volsig
