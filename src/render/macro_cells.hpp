// SPDX-License-Identifier: MIT
#pragma once
// Empty-space skipping for the grid ray caster (METHODS.md §8): the grid's cells
// grouped in blocks of 8³ ("macro-cells") with the min/max of every channel that can feed
// a TF axis; before a render, a macro-cell is empty when the baked table's opacity is 0
// over the whole box of its channel ranges, so rays may jump over it without changing
// the image (trilinear values inside a cell lie between its nodes' min and max).
#include <array>
#include <cstdint>
#include <vector>

#include "volsig/geometry.hpp"
#include "volsig/render.hpp"

namespace volsig::render::detail {

// 8 cells per side: fine enough to hug a boundary shell, coarse enough that classifying
// all macro-cells costs far less than a render (32³ of them for a 256³ grid).
inline constexpr int kMacroShift = 3;
inline constexpr int kMacroCells = 1 << kMacroShift;

struct MacroGrid {
  std::array<std::int64_t, 3> dims{0, 0, 0};  // macro-cells per axis
  std::array<std::int64_t, 3> first{0, 0, 0};  // a piece's: its first macro-cell in the whole grid's
  // Per tf::Quantity (value, gradmag, d2, cov): min and max over the nodes of each
  // macro-cell (its 9³ nodes, shared faces included), macro-cell x fastest; empty when
  // the channel is. A NaN node makes the min −∞ (the table clamps NaN to its first entry).
  std::array<std::vector<float>, 4> lo, hi;
  std::size_t count() const {
    return static_cast<std::size_t>(dims[0] * dims[1] * dims[2]);
  }
};
// Node grid dims (each ≥ 2).
MacroGrid build_macro_grid(const Index3& dims, const SampleChannels& channels);
// A piece's (render.hpp's GridPiece): the whole grid's macro-cells that hold its own cells
// [own_lo, own_hi], each ranged over its nodes within the piece's box (the nodes the
// piece's samples in it read).
MacroGrid build_macro_grid(const GridPiece& piece, const Index3& box_dims, const SampleChannels& channels);

// 1 where the macro-cell is empty for `table`: α = 0 at every table entry that the
// multilinear lookup can touch for channel values in the cell's ranges (one more entry on
// each side than strictly needed, so float rounding of the entry coordinate cannot miss
// one). The table's axes must all have channels (resolve_axes).
std::vector<std::uint8_t> classify_empty(const MacroGrid& grid, const tf::Table& table);

}  // namespace volsig::render::detail
