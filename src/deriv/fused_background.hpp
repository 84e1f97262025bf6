// SPDX-License-Identifier: MIT
#pragma once
// Internal to volsig_deriv: what the fused histogram (fused_histogram.cpp) knows before it
// runs the stencil on a row. Constant background (air, padding, the sphere's inside and
// outside) costs no stencil: a node whose 3×3×3 neighbourhood holds one finite value c has
// ∇f = 0 exactly under every estimator (all differences are 0), so it is counted at (c, 0)
// directly. Per row we keep the value at each end and how far it extends; and the value
// range, which the value axis needs.
#include <tbb/enumerable_thread_specific.h>

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "grid_stencils.hpp"
#include "volsig/histogram.hpp"

namespace volsig::deriv::detail {

// [lo, hi] of the finite, non-excluded entries seen.
struct Range {
  float lo = std::numeric_limits<float>::infinity(), hi = -std::numeric_limits<float>::infinity();

  void add(const float* x, const std::uint8_t* m, std::int64_t n);  // m may be null
  void merge(const Range& o);
  // make_axis's automatic rule applied to this range (no finite value: a range around 0).
  hist::Axis axis(Quantity quantity, int bins) const;
};

struct RowEnds {
  float left, right;  // f[0], f[nx−1]
  std::int32_t a, b;  // first index with f ≠ left (nx if none), last with f ≠ right (−1)
};
RowEnds row_ends(const float* f, std::int64_t nx);

// Row ends of the slices [k_first, ...): all of them, or a slab with its halo.
struct EndsView {
  const RowEnds* ends;
  std::int64_t k_first, ny, nz;

  const RowEnds& at(std::int64_t j, std::int64_t k) const {
    return ends[static_cast<std::size_t>(j + ny * (k - k_first))];
  }
};

// The nodes [0, lo) of a row have the constant neighbourhood `left`, the nodes [hi, nx)
// the constant `right`; the stencil runs on [lo, hi).
struct Split {
  std::int64_t lo, hi;
  float left, right;
  std::int64_t first = 0, last = 0;  // the nodes that count: [first, last), lo and hi within
};
Split split(const GridView& v, const EndsView& e, std::int64_t j, std::int64_t k);

// The nodes that count: a box [lo, hi) of the grid (all of it by default). The stencils
// still read the nodes around it; only the box's own are ranged and counted.
struct Region {
  std::int64_t lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  static Region whole(const GridView& v) { return {{0, 0, 0}, {v.nx, v.ny, v.nz}}; }
  bool row(std::int64_t j, std::int64_t k) const { return j >= lo[1] && j < hi[1] && k >= lo[2] && k < hi[2]; }
};

// The row ends of the whole grid and the values' range (over the region): filled by a pass
// of its own (fill) or slab by slab by the first pass over the rows (record + finish).
class Background {
 public:
  Background(const GridView& v, const std::uint8_t* mask, bool want_range, const Region& region);

  bool ready() const { return ready_; }
  const Range& values() const { return values_; }
  EndsView all() const { return {ends_.data(), 0, v_.ny, v_.nz}; }

  // Ends (and value range) of the slices [k0, k1); slices must be disjoint across tasks.
  void record(std::int64_t k0, std::int64_t k1, Range& range);
  void finish(const tbb::enumerable_thread_specific<Range>& parts);
  void fill();

 private:
  GridView v_;
  const std::uint8_t* mask_;
  Region region_;
  bool want_range_, ready_ = false;
  std::vector<RowEnds> ends_;
  Range values_;
};

}  // namespace volsig::deriv::detail
