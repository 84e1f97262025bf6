// SPDX-License-Identifier: MIT
// Delaunay tetrahedralisation of a point set (METHODS.md §9: "tetrahedralise a point set
// when a mesh is needed"). CGAL's headers stay in this file.
//
// Exact predicates make the result robust for degenerate input (the regular lattice is
// all cospherical octets: CGAL's symbolic perturbation picks one valid triangulation).
// The range insertion spatially sorts the points first (fast, and deterministic for a
// given input). Duplicate points: CGAL keeps one vertex per location, so the other copies
// stay in the output's point list but no tet references them.
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_data_structure_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "volsig/error.hpp"
#include "volsig/synth.hpp"

namespace volsig::synth {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_3<std::uint32_t, Kernel>;
using CellBase = CGAL::Delaunay_triangulation_cell_base_3<Kernel>;
using Tds = CGAL::Triangulation_data_structure_3<VertexBase, CellBase>;
using Triangulation = CGAL::Delaunay_triangulation_3<Kernel, Tds>;
}  // namespace

TetMesh delaunay(const std::vector<Vec3>& points) {
  if (points.size() > std::numeric_limits<std::uint32_t>::max())
    throw Error("delaunay: more points than 32-bit tet indices can address");
  std::vector<std::pair<Triangulation::Point, std::uint32_t>> input;
  input.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])))
      throw Error("delaunay: point " + std::to_string(i) + " has a non-finite coordinate");
    input.emplace_back(Triangulation::Point(p[0], p[1], p[2]), static_cast<std::uint32_t>(i));
  }

  Triangulation dt(input.begin(), input.end());
  if (dt.dimension() < 3) throw Error("delaunay: need at least 4 points not all coplanar");

  TetMesh mesh;
  mesh.points = points;
  mesh.tets.reserve(dt.number_of_finite_cells());
  // CGAL's finite cells are positively oriented: orientation(v0, v1, v2, v3) == POSITIVE.
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c)
    mesh.tets.push_back(
        {c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(), c->vertex(3)->info()});
  return mesh;
}

}  // namespace volsig::synth
