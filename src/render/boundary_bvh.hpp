// SPDX-License-Identifier: MIT
#pragma once
// The boundary faces of a tetrahedral mesh (faces without a neighbour, including
// non-manifold ones) and a bounding-volume hierarchy over them: where rays enter the mesh
// and, after leaving a non-convex or disconnected mesh, where they enter it again
// (METHODS.md §8). Flat node array, median split on the longest axis of the face centroids,
// at most kLeafFaces faces per leaf. Face hits use the same edge sides as the tet walk
// (ray_sides.hpp), so the walk starts from exactly the values the BVH found.
#include <cstdint>
#include <vector>

#include "ray_sides.hpp"

namespace volsig::render::detail {

// Vertices ordered so that (b − a) × (c − a) points into the tet: a ray enters through the
// face iff its three edge sides are ≥ 0 (and not all 0).
struct BoundaryFace {
  std::uint32_t v[3];
  std::uint32_t tet;
  bool outer = true;  // a face of the mesh's boundary, not only of a skip region's (mesh_skip.hpp)
};

struct BoundaryHit {
  std::uint32_t face = 0;
  double t = 0;
  RayVertex v[3];
  double side[3]{};  // side(v0,v1), side(v1,v2), side(v2,v0)
};

class BoundaryBvh {
 public:
  static constexpr int kLeafFaces = 4;

  BoundaryBvh() = default;
  BoundaryBvh(const std::vector<Vec3>& points, std::vector<BoundaryFace> faces);

  // Whether the ray meets the box of all boundary faces at some t ≥ 0.
  bool hits_bounds(const RayFrame& ray) const;
  // The nearest face the ray enters at t ≥ t_min (t > t_min when `strict`), other than
  // face `skip` (the face the ray last entered through: a ray crosses a plane once).
  bool first_entry(const RayFrame& ray, const std::vector<Vec3>& points, double t_min,
                   bool strict, std::int64_t skip, BoundaryHit& hit) const;

  const BoundaryFace& face(std::uint32_t i) const { return faces_[i]; }
  std::size_t size() const { return faces_.size(); }

 private:
  struct Node {
    float lo[3], hi[3];
    std::uint32_t index;  // leaf: first face; interior: the right child (left = this + 1)
    std::uint32_t count;  // faces in a leaf; 0 for an interior node
  };
  std::uint32_t build(std::vector<std::uint32_t>& order, const std::vector<Vec3>& centroid,
                      const std::vector<Vec3>& points, std::uint32_t begin, std::uint32_t end);

  std::vector<Node> nodes_;
  std::vector<BoundaryFace> faces_;  // in leaf order
  float pad_ = 0;                    // boxes are grown by this much (world units)
};

}  // namespace volsig::render::detail
