// SPDX-License-Identifier: MIT
// Baked RGBA tables (METHODS.md §7 "lookup tables"). Entry i of an axis (min, max, n)
// sits at the centre min + (i + ½)(max − min)/n, like histogram bin i, so a table baked
// at a space's bins lines up with its histogram counts (reductions). Lookup is
// multilinear between centres and clamped beyond the first and last centre.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "volsig/error.hpp"
#include "volsig/tf/bake.hpp"

namespace volsig::tf {

namespace {

constexpr int kMaxEntriesPerAxis = 4096;
constexpr std::uint64_t kMaxEntries = std::uint64_t{1} << 28;  // 4 GiB of float RGBA

// Continuous entry index of x on an axis, clamped to [0, n − 1]; i0 and the weight of i0+1.
struct AxisWeight {
  int i0 = 0, i1 = 0;
  float t = 0;
};
AxisWeight axis_weight(const SpaceAxis& a, double x) {
  const int n = a.bins;
  const double span = a.max - a.min;
  double f = span != 0 ? (x - a.min) / span * n - 0.5 : 0.0;
  if (!(f > 0)) f = 0;  // also NaN
  if (f > n - 1) f = n - 1;
  AxisWeight w;
  w.i0 = static_cast<int>(std::floor(f));
  w.i1 = std::min(w.i0 + 1, n - 1);
  w.t = static_cast<float>(f - w.i0);
  return w;
}

Rgba mix(const Rgba& a, const Rgba& b, float t) {
  return Rgba{a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t,
              a.a + (b.a - a.a) * t};
}

}  // namespace

const Rgba& Table::at(int i, int j, int k) const {
  if (i < 0 || j < 0 || k < 0 || i >= size(0) || j >= size(1) || k >= size(2))
    throw std::out_of_range("tf::Table::at: index outside the table");
  return rgba[static_cast<std::size_t>(i) +
              static_cast<std::size_t>(size(0)) *
                  (static_cast<std::size_t>(j) + static_cast<std::size_t>(size(1)) * k)];
}

Rgba& Table::at(int i, int j, int k) {
  return const_cast<Rgba&>(static_cast<const Table&>(*this).at(i, j, k));
}

Rgba Table::lookup(double x, double y, double z) const {
  const double p[3] = {x, y, z};
  AxisWeight w[3];
  const int dims = static_cast<int>(axes.size());
  for (int a = 0; a < dims; ++a) w[a] = axis_weight(axes[a], p[a]);
  // Unused axes keep the default (index 0, weight 0).
  const auto entry = [&](int ci, int cj, int ck) -> const Rgba& {
    return rgba[static_cast<std::size_t>(ci) +
                static_cast<std::size_t>(size(0)) *
                    (static_cast<std::size_t>(cj) + static_cast<std::size_t>(size(1)) * ck)];
  };
  const auto along_x = [&](int cj, int ck) {
    return mix(entry(w[0].i0, cj, ck), entry(w[0].i1, cj, ck), w[0].t);
  };
  const auto along_xy = [&](int ck) {
    return dims < 2 ? along_x(0, ck) : mix(along_x(w[1].i0, ck), along_x(w[1].i1, ck), w[1].t);
  };
  return dims < 3 ? along_xy(0) : mix(along_xy(w[2].i0), along_xy(w[2].i1), w[2].t);
}

Table make_table(std::vector<SpaceAxis> axes) {
  if (axes.empty() || axes.size() > 3)
    throw Error("", "size", "a table has 1 to 3 axes, not " + std::to_string(axes.size()));
  std::uint64_t total = 1;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const int n = axes[a].bins;
    if (n < 1 || n > kMaxEntriesPerAxis)
      throw Error("", "size",
                  "axis " + std::to_string(a) + " has " + std::to_string(n) +
                      " entries; it must have 1 to " + std::to_string(kMaxEntriesPerAxis));
    total *= static_cast<std::uint64_t>(n);
  }
  // Checked before allocating: 4096³ entries would be 1 TiB.
  if (total > kMaxEntries)
    throw Error("", "size",
                "the table would have " + std::to_string(total) + " entries; at most 2^28 (" +
                    std::to_string(kMaxEntries) + ")");
  Table t;
  t.axes = std::move(axes);
  t.rgba.assign(static_cast<std::size_t>(total), Rgba{});
  return t;
}

}  // namespace volsig::tf
