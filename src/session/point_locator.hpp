// SPDX-License-Identifier: MIT
#pragma once
// The nearest mesh point to a position (pick, linking.cpp): one nanoflann k-d tree over
// the mesh's points, built on first use.
#include <nanoflann.hpp>

#include <cstdint>
#include <utility>
#include <vector>

#include "volsig/geometry.hpp"

namespace volsig {

namespace session {

class PointLocator {
 public:
  explicit PointLocator(const std::vector<Vec3>& points)
      : cloud_{points}, tree_(3, cloud_, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    tree_.buildIndex();
  }
  // The nearest point and its squared distance.
  std::pair<std::uint32_t, double> nearest(const Vec3& p) const {
    std::uint32_t index = 0;
    double d2 = 0;
    nanoflann::KNNResultSet<double, std::uint32_t> result(1);
    result.init(&index, &d2);
    tree_.findNeighbors(result, p.data(), nanoflann::SearchParams());
    return {index, d2};
  }

 private:
  struct Cloud {
    const std::vector<Vec3>& points;
    std::size_t kdtree_get_point_count() const { return points.size(); }
    double kdtree_get_pt(std::size_t i, std::size_t dim) const { return points[i][dim]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
      return false;
    }
  };
  Cloud cloud_;
  nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud, 3, std::uint32_t> tree_;
};

}  // namespace session

}  // namespace volsig
