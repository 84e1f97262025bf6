// SPDX-License-Identifier: MIT
// The value × |∇f| histogram of a grid in one fused pass (METHODS.md §5, §2): per row the
// shared gradient row kernel (grid_stencils.hpp) feeds the bin rule of hist::Histogram
// (hist/binning.hpp) directly, so no gradient volume is stored and the counts equal those
// of grid_derivatives + hist::histogram bin for bin. An automatic |∇f| range needs
// max |∇f| first: a pass that runs the same kernel and keeps only the maximum.
#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "grid_stencils.hpp"
#include "hist/binning.hpp"
#include "volsig/error.hpp"
#include "volsig/fused_histogram.hpp"

namespace volsig::deriv {

namespace {

using detail::GridView;

// Per-thread row buffers.
struct Rows {
  detail::RowScratch scratch;
  std::vector<float> gx, gy, gz;
  explicit Rows(std::int64_t nx)
      : scratch(nx), gx(static_cast<std::size_t>(nx)), gy(gx.size()), gz(gx.size()) {}
};

// Calls body(values_row, gradmag_row, mask_row) for every row (j, k), rows of one slice on
// one thread; mask_row is null without a mask.
template <class Body>
void for_each_gradmag_row(const GridView& v, const detail::GradientStencil& st,
                          const std::uint8_t* mask, Body&& body) {
  tbb::enumerable_thread_specific<Rows> rows([&] { return Rows(v.nx); });
  detail::for_each_slice(v.nz, [&](std::int64_t k) {
    Rows& r = rows.local();
    for (std::int64_t j = 0; j < v.ny; ++j) {
      detail::gradient_row(v, st, j, k, r.scratch, r.gx.data(), r.gy.data(), r.gz.data());
      for (std::size_t i = 0; i < r.gx.size(); ++i) r.gx[i] = detail::magnitude(r.gx[i], r.gy[i], r.gz[i]);
      const std::size_t o = static_cast<std::size_t>(v.nx * (j + v.ny * k));
      body(v.row(j, k), r.gx.data(), mask == nullptr ? nullptr : mask + o);
    }
  });
}

// max |∇f| over the finite, non-excluded samples (−inf when there are none). Max is
// exact in any order, so the result does not depend on the thread count.
float max_gradmag(const GridView& v, const detail::GradientStencil& st, const std::uint8_t* mask) {
  tbb::enumerable_thread_specific<float> best(-std::numeric_limits<float>::infinity());
  for_each_gradmag_row(v, st, mask, [&](const float*, const float* gm, const std::uint8_t* m) {
    float b = best.local();
    for (std::int64_t i = 0; i < v.nx; ++i)
      if ((m == nullptr || m[i] == 0) && std::isfinite(gm[i])) b = std::max(b, gm[i]);
    best.local() = b;
  });
  return best.combine([](float a, float b) { return std::max(a, b); });
}

// Per-thread counts: uint32 (half the cache footprint of uint64), folded into uint64
// before they could overflow.
struct Counts {
  std::vector<std::uint32_t> small;
  std::vector<std::uint64_t> big;
  std::uint64_t pending = 0, out_of_range = 0, nonfinite = 0, excluded = 0;

  void fold() {
    if (big.empty()) big.assign(small.size(), 0);
    for (std::size_t b = 0; b < small.size(); ++b) big[b] += small[b];
    std::fill(small.begin(), small.end(), 0u);
    pending = 0;
  }
};

}  // namespace

hist::Histogram grid_value_gradient_histogram(const GridGeometry& grid, std::span<const float> values,
                                              const FusedHistogramOptions& options) {
  detail::check_grid(grid, values.size());
  if (!options.excluded.empty() && options.excluded.size() != values.size())
    throw Error("", "excluded", "exclusion mask length differs from the node count");
  if (options.gradmag_range.kind == hist::RangeSpec::Kind::percentile)
    throw Error("", "gradmag_range",
                "percentile ranges need the whole |grad f| array: use the non-fused path "
                "(grid_derivatives + hist::histogram)");
  const detail::GradientStencil st = detail::make_gradient_stencil(options.gradient, grid.spacing);
  const GridView v{values.data(), grid.dims[0], grid.dims[1], grid.dims[2]};
  const std::uint8_t* mask = options.excluded.empty() ? nullptr : options.excluded.data();

  hist::Histogram h;
  h.axes.push_back(hist::make_axis("value", options.bins_value, options.value_range, values, options.excluded));
  if (options.gradmag_range.kind == hist::RangeSpec::Kind::automatic) {
    // [0, max |∇f|], through make_axis so that a degenerate range is widened the same way.
    const float top = max_gradmag(v, st, mask);
    const float ends[2] = {0.0f, std::isfinite(top) ? top : 0.0f};
    h.axes.push_back(hist::make_axis("gradmag", options.bins_gradmag, {}, ends));
  } else {
    h.axes.push_back(hist::make_axis("gradmag", options.bins_gradmag, options.gradmag_range, {}));
  }
  const hist::detail::Binning bin_value(h.axes[0]), bin_grad(h.axes[1]);
  const std::size_t bins_x = static_cast<std::size_t>(h.axes[0].bins);
  const std::size_t nbins = bins_x * static_cast<std::size_t>(h.axes[1].bins);
  const auto row = static_cast<std::uint64_t>(v.nx);

  tbb::enumerable_thread_specific<Counts> counts([&] { return Counts{.small = std::vector<std::uint32_t>(nbins)}; });
  for_each_gradmag_row(v, st, mask, [&](const float* f, const float* gm, const std::uint8_t* m) {
    Counts& c = counts.local();
    if (c.pending + row > std::numeric_limits<std::uint32_t>::max()) c.fold();
    c.pending += row;
    std::uint32_t* cnt = c.small.data();
    // The classification order of hist::histogram: mask, then non-finite, then range.
    for (std::int64_t i = 0; i < v.nx; ++i) {
      if (m != nullptr && m[i] != 0) {
        ++c.excluded;
        continue;
      }
      if (!std::isfinite(f[i]) || !std::isfinite(gm[i])) {
        ++c.nonfinite;
        continue;
      }
      const int bx = bin_value(f[i]), by = bin_grad(gm[i]);
      if (bx < 0 || by < 0) {
        ++c.out_of_range;
        continue;
      }
      ++cnt[static_cast<std::size_t>(bx) + bins_x * static_cast<std::size_t>(by)];
    }
  });
  h.counts.assign(nbins, 0);
  for (Counts& c : counts) {
    c.fold();
    for (std::size_t b = 0; b < nbins; ++b) h.counts[b] += c.big[b];
    h.out_of_range += c.out_of_range;
    h.nonfinite += c.nonfinite;
    h.excluded += c.excluded;
  }
  h.samples = values.size() - h.out_of_range - h.nonfinite - h.excluded;
  return h;
}

}  // namespace volsig::deriv
