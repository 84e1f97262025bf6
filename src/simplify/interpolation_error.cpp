// SPDX-License-Identifier: MIT
// f's linear interpolant on a tet mesh at given points: a uniform grid of buckets over the
// mesh's box, each listing the tets whose boxes overlap it; a point is looked up in its
// bucket's tets. One in none of them is outside the mesh: counted, not measured (as
// vtkProbeFilter marks it invalid).
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>

#include "simplify/tet_geometry.hpp"
#include "volsig/error.hpp"
#include "volsig/simplify.hpp"

namespace volsig::simplify {

namespace {

class TetLocator {
 public:
  explicit TetLocator(const TetMesh& mesh) : mesh_(mesh) {
    const auto b = mesh.bounds();
    for (int k = 0; k < 3; ++k) lo_[k] = b[2 * k], extent_[k] = std::max(b[2 * k + 1] - b[2 * k], 1e-300);
    // About two tets a bucket on average.
    const double cells = std::max(1.0, static_cast<double>(mesh.tets.size()) / 2.0);
    const double side = std::cbrt(extent_[0] * extent_[1] * extent_[2] / cells);
    for (int k = 0; k < 3; ++k) n_[k] = std::clamp(static_cast<int>(extent_[k] / std::max(side, 1e-300)), 1, 512);
    offsets_.assign(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2] + 1, 0);
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<std::size_t> fill(offsets_.begin(), offsets_.end() - 1);
      if (pass == 1) index_.resize(offsets_.back());
      for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
        int lo[3], hi[3];
        box_cells(mesh.tets[t], lo, hi);
        for (int z = lo[2]; z <= hi[2]; ++z)
          for (int y = lo[1]; y <= hi[1]; ++y)
            for (int x = lo[0]; x <= hi[0]; ++x) {
              const std::size_t c = cell(x, y, z);
              if (pass == 0)
                ++offsets_[c + 1];
              else
                index_[fill[c]++] = static_cast<std::uint32_t>(t);
            }
      }
      if (pass == 0)
        for (std::size_t c = 1; c < offsets_.size(); ++c) offsets_[c] += offsets_[c - 1];
    }
  }

  // f̃ at x; `inside` false where no tet holds x (then the nearest tet's clamped blend).
  double value(const Vec3& x, std::span<const float> f, bool& inside) const {
    int c[3];
    for (int k = 0; k < 3; ++k) c[k] = coordinate(x[k], k);
    double best = -std::numeric_limits<double>::infinity(), v = 0;
    for (int r = 0; r <= 2; ++r) {
      for (int z = std::max(c[2] - r, 0); z <= std::min(c[2] + r, n_[2] - 1); ++z)
        for (int y = std::max(c[1] - r, 0); y <= std::min(c[1] + r, n_[1] - 1); ++y)
          for (int xx = std::max(c[0] - r, 0); xx <= std::min(c[0] + r, n_[0] - 1); ++xx) {
            if (std::max({std::abs(z - c[2]), std::abs(y - c[1]), std::abs(xx - c[0])}) != r) continue;
            const std::size_t cc = cell(xx, y, z);
            for (std::size_t i = offsets_[cc]; i < offsets_[cc + 1]; ++i) {
              const Tet& t = mesh_.tets[index_[i]];
              const auto w = detail::barycentric(x, mesh_.points[t[0]], mesh_.points[t[1]], mesh_.points[t[2]],
                                                 mesh_.points[t[3]]);
              const double m = std::min({w[0], w[1], w[2], w[3]});
              if (m > best) {
                best = m;
                v = detail::interpolate(w, f[t[0]], f[t[1]], f[t[2]], f[t[3]]);
              }
            }
          }
      if (best >= -1e-9) break;                                      // found a tet holding x
      if (r >= 1 && best > -std::numeric_limits<double>::infinity()) break;  // the nearest around
    }
    inside = best >= -1e-9;
    return v;
  }

 private:
  int coordinate(double x, int k) const {
    const double u = (x - lo_[k]) / extent_[k] * n_[k];
    return std::isfinite(u) ? static_cast<int>(std::clamp(u, 0.0, n_[k] - 1.0)) : 0;
  }
  std::size_t cell(int x, int y, int z) const {
    return static_cast<std::size_t>(x) + static_cast<std::size_t>(n_[0]) * (static_cast<std::size_t>(y) + static_cast<std::size_t>(n_[1]) * static_cast<std::size_t>(z));
  }
  void box_cells(const Tet& t, int lo[3], int hi[3]) const {
    for (int k = 0; k < 3; ++k) {
      double a = mesh_.points[t[0]][k], b = a;
      for (int j = 1; j < 4; ++j) a = std::min(a, mesh_.points[t[j]][k]), b = std::max(b, mesh_.points[t[j]][k]);
      lo[k] = coordinate(a, k), hi[k] = coordinate(b, k);
    }
  }
  const TetMesh& mesh_;
  double lo_[3], extent_[3];
  int n_[3];
  std::vector<std::size_t> offsets_;
  std::vector<std::uint32_t> index_;
};

}  // namespace

InterpolationError interpolation_error(const TetMesh& mesh, std::span<const float> values,
                                       std::span<const Vec3> points, std::span<const float> exact) {
  if (values.size() != mesh.points.size()) throw Error("", "values", "one value per mesh point expected");
  if (points.size() != exact.size()) throw Error("", "points", "one exact value per point expected");
  if (mesh.tets.empty()) throw Error("", "mesh", "has no tets to interpolate in");
  const TetLocator locator(mesh);
  struct Sum {
    double max = 0, sum = 0, sq = 0;
    std::size_t outside = 0;
  };
  const Sum s = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, points.size(), 512), Sum{},
      [&](const auto& r, Sum acc) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          bool inside = false;
          const double e = std::abs(locator.value(points[i], values, inside) - static_cast<double>(exact[i]));
          if (!inside) {
            ++acc.outside;
            continue;
          }
          acc.max = std::max(acc.max, e), acc.sum += e, acc.sq += e * e;
        }
        return acc;
      },
      [](Sum x, const Sum& y) {
        x.max = std::max(x.max, y.max), x.sum += y.sum, x.sq += y.sq, x.outside += y.outside;
        return x;
      });
  InterpolationError out;
  out.points = points.size();
  out.outside = s.outside;
  const std::size_t inside = points.size() - s.outside;
  if (inside > 0) {
    out.max = s.max;
    out.mean = s.sum / static_cast<double>(inside);
    out.rms = std::sqrt(s.sq / static_cast<double>(inside));
  }
  return out;
}

}  // namespace volsig::simplify
