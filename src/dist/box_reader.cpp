// SPDX-License-Identifier: MIT
// Blocks and their boxes (box_reader.hpp).
#include "dist/box_reader.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "volsig/error.hpp"
#include "volsig/huge_pages.hpp"
#include "volsig/smoothing.hpp"

namespace volsig::dist::detail {

std::uint64_t volume(const layer::Block& b) {
  return static_cast<std::uint64_t>((b.hi[0] - b.lo[0]) * (b.hi[1] - b.lo[1]) * (b.hi[2] - b.lo[2]));
}

int stencil_ghost_layers(int smooth_levels, bool gradient, bool second_derivative) {
  const int smoothing = static_cast<int>(std::floor(deriv::GridSmoothing{}.cutoff)) * std::max(0, smooth_levels);
  return smoothing + (second_derivative ? 2 : gradient ? 1 : 0);
}

int checked_blocks(const Options& options, std::uint64_t nodes, int ranks) {
  const int blocks = options.blocks > 0 ? options.blocks : ranks;
  if (options.blocks < 0 || static_cast<std::uint64_t>(blocks) > nodes)
    throw Error("", "blocks", "expected 1 to " + std::to_string(nodes) + " blocks (one node at least each)");
  if (options.merge_k < 2) throw Error("", "merge_k", "expected a reduction arity of 2 or more");
  return blocks;
}

void BoxReader::bounds(const layer::Block& b, Index3& lo, Index3& hi) const {
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max<std::int64_t>(0, b.lo[a] - ghost_);
    hi[a] = std::min<std::int64_t>(source_.geometry.dims[a], b.hi[a] + ghost_);
  }
}

std::uint64_t BoxReader::box_nodes(const layer::Block& b) const {
  Index3 lo{}, hi{};
  bounds(b, lo, hi);
  return static_cast<std::uint64_t>((hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]));
}

BoxReader::Box BoxReader::read(const layer::Block& b, std::size_t step) const {
  const GridGeometry& g = source_.geometry;
  Box box;
  Index3 hi{};
  bounds(b, box.lo, hi);
  box.geometry = g;
  for (int a = 0; a < 3; ++a) box.geometry.dims[a] = hi[a] - box.lo[a];
  box.geometry.origin = g.position(box.lo[0], box.lo[1], box.lo[2]);
  resize_on_huge_pages(box.values, box.geometry.node_count());  // first writes fault 512× less
  source_.read(step, box.lo, hi, box.values);
  nodes_read_ += box.values.size();
  if (levels_ > 0) box.values = deriv::smooth_grid(box.geometry, box.values, {.levels = levels_});
  return box;
}

std::vector<float> BoxReader::core(const Box& box, const layer::Block& b, const std::vector<float>& all) {
  const std::int64_t cx = b.hi[0] - b.lo[0];
  std::vector<float> out;
  resize_on_huge_pages(out, volume(b));
  float* p = out.data();
  for (std::int64_t k = b.lo[2]; k < b.hi[2]; ++k)
    for (std::int64_t j = b.lo[1]; j < b.hi[1]; ++j, p += cx) {
      const float* from = all.data() + box.geometry.index(b.lo[0] - box.lo[0], j - box.lo[1], k - box.lo[2]);
      std::copy(from, from + cx, p);
    }
  return out;
}

}  // namespace volsig::dist::detail
