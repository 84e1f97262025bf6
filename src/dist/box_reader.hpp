// SPDX-License-Identifier: MIT
#pragma once
// The blocks of a distributed run and the boxes they are read in: a block's nodes with the
// ghost layers its stencils need (clipped at the grid), read from the source and smoothed
// as asked, shared by the distributed histograms and derive.
#include <cstdint>
#include <vector>

#include "dist/diy_layer.hpp"
#include "volsig/dist.hpp"

namespace volsig::dist::detail {

std::uint64_t volume(const layer::Block& b);

// The ghost layers around a block (METHODS.md §2–§3): the smoothing cut-off per level, plus
// 1 for the gradient, or 2 for f'' (the second-difference stencils are centred one node in
// at the grid's faces; the gradient applied twice reads the neighbours' gradients).
int stencil_ghost_layers(int smooth_levels, bool gradient, bool second_derivative);

// The number of blocks Options asks for (0: one per rank); throws volsig::Error naming
// "blocks" unless every block holds a node at least, and "merge_k" for an arity below 2.
int checked_blocks(const Options& options, std::uint64_t nodes, int ranks);

class BoxReader {
 public:
  BoxReader(const GridSource& source, int ghost, int smooth_levels, std::uint64_t& nodes_read)
      : source_(source), ghost_(ghost), levels_(smooth_levels), nodes_read_(nodes_read) {}

  struct Box {
    GridGeometry geometry;  // the box with its ghosts, as a grid of its own
    Index3 lo;              // its first node in the whole grid
    std::vector<float> values;
  };
  // The block's box at `step`: read, counted in nodes_read, smoothed.
  Box read(const layer::Block& b, std::size_t step) const;
  // The nodes of the block's box, without reading it.
  std::uint64_t box_nodes(const layer::Block& b) const;
  // The block's own nodes of an array over its box.
  static std::vector<float> core(const Box& box, const layer::Block& b, const std::vector<float>& all);

 private:
  void bounds(const layer::Block& b, Index3& lo, Index3& hi) const;
  const GridSource& source_;
  int ghost_, levels_;
  std::uint64_t& nodes_read_;
};

}  // namespace volsig::dist::detail
