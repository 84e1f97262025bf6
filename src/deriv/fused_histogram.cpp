// SPDX-License-Identifier: MIT
// The value × |∇f| histogram of a grid with the gradient stencil and the accumulation
// fused (METHODS.md §5, §2): no gradient volume is stored. Per row, the row kernel and the
// |∇f| function that grid_derivatives uses (grid_stencils.hpp, so the same bits) feed a
// float form of hist::Histogram's bin rule (hist/binning.hpp), so the counts equal those
// of grid_derivatives + hist::histogram bin for bin. Passes: for an automatic |∇f| range,
// max |∇f| with the same kernel, which also records the constant stretches at each row's
// ends and the value range; then the histogram, into per-thread counts merged at the end
// (integer sums: exact for any thread count). See docs/DERIVATIVES.md.
#include "fused_histogram.hpp"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "fused_background.hpp"
#include "grid_stencils.hpp"
#include "hist/binning.hpp"
#include "hist/tail_sketch.hpp"
#include "volsig/error.hpp"

namespace volsig::deriv {

namespace {

using detail::Background;
using detail::EndsView;
using detail::GridView;
using detail::Range;
using detail::row_ends;
using detail::RowEnds;
using detail::Split;

// Per-thread row buffers.
struct Rows {
  detail::RowScratch scratch;
  std::vector<float> gx, gy, gz;
  std::vector<std::int32_t> bin_x, bin_y;  // first guesses of the bins (FastBin::guess)
  std::vector<RowEnds> halo;               // a slab's row ends, when computed on the fly
  explicit Rows(std::int64_t nx)
      : scratch(nx),
        gx(static_cast<std::size_t>(nx)),
        gy(gx.size()),
        gz(gx.size()),
        bin_x(gx.size()),
        bin_y(gx.size()) {}
};

constexpr std::int64_t kSlab = 8;  // slices per task when the row ends come along (halo: 2)

// For every row of the region: body(split, values_row, gradmag_row, mask_row, row_buffers)
// with |∇f| filled in on [split.lo, split.hi) only, the split clipped to the region's
// [first, last); mask_row is null without a mask. When the background is not filled yet,
// each slab computes its own row ends plus a one-slice halo and records its slices, so
// that the pass does the background's work as well.
template <class Body>
void for_each_row(const GridView& v, const detail::GradientStencil& st, Background& bg,
                  const std::uint8_t* mask, const detail::Region& region, Body&& body) {
  tbb::enumerable_thread_specific<Rows> rows([&] { return Rows(v.nx); });
  tbb::enumerable_thread_specific<Range> ranges;
  const bool on_the_fly = !bg.ready();
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, v.nz, kSlab), [&](const auto& slab) {
    Rows& r = rows.local();
    EndsView ends = bg.all();
    if (on_the_fly) {
      bg.record(slab.begin(), slab.end(), ranges.local());
      const std::int64_t kf = std::max<std::int64_t>(slab.begin() - 1, 0),
                         kl = std::min(slab.end() + 1, v.nz);
      r.halo.resize(static_cast<std::size_t>(v.ny * (kl - kf)));
      for (std::int64_t k = kf; k < kl; ++k)
        for (std::int64_t j = 0; j < v.ny; ++j)
          r.halo[static_cast<std::size_t>(j + v.ny * (k - kf))] =
              k >= slab.begin() && k < slab.end() ? bg.all().at(j, k) : row_ends(v.row(j, k), v.nx);
      ends = {r.halo.data(), kf, v.ny, v.nz};
    }
    for (std::int64_t k = slab.begin(); k != slab.end(); ++k)
      for (std::int64_t j = 0; j < v.ny; ++j) {
        if (!region.row(j, k)) continue;
        Split sp = split(v, ends, j, k);
        sp.first = region.lo[0];
        sp.last = region.hi[0];
        sp.lo = std::clamp(sp.lo, sp.first, sp.last);
        sp.hi = std::clamp(sp.hi, sp.lo, sp.last);
        detail::gradient_row_part(v, st, j, k, sp.lo, sp.hi, r.scratch, r.gx.data(), r.gy.data(),
                                  r.gz.data());
        const auto lo = static_cast<std::size_t>(sp.lo),
                   n = static_cast<std::size_t>(sp.hi - sp.lo);
        detail::magnitudes(n, r.gx.data() + lo, r.gy.data() + lo, r.gz.data() + lo,
                           r.gx.data() + lo);
        const std::size_t o = static_cast<std::size_t>(v.nx * (j + v.ny * k));
        body(sp, v.row(j, k), r.gx.data(), mask == nullptr ? nullptr : mask + o, r);
      }
  });
  if (on_the_fly) bg.finish(ranges);
}

// The region of the options (the whole grid when none), checked against the grid.
detail::Region region_of(const GridView& v, const std::optional<std::array<Index3, 2>>& box) {
  if (!box) return detail::Region::whole(v);
  detail::Region r;
  const std::int64_t n[3] = {v.nx, v.ny, v.nz};
  for (int a = 0; a < 3; ++a) {
    r.lo[a] = (*box)[0][a];
    r.hi[a] = (*box)[1][a];
    if (!(0 <= r.lo[a] && r.lo[a] < r.hi[a] && r.hi[a] <= n[a]))
      throw Error("", "region", "the region is not a box inside the grid");
  }
  return r;
}

// The extent of |∇f| over the finite, non-excluded samples, and, when `sketch` is given,
// their sketch for the robust rule: the background contributes 0 for each non-excluded
// node. Exact in any order (min/max and integer counts), so independent of the thread count.
Range gradmag_range(const GridView& v, const detail::GradientStencil& st, Background& bg,
                    const std::uint8_t* mask, const detail::Region& region, hist::detail::TailSketch* sketch) {
  tbb::enumerable_thread_specific<Range> part;
  tbb::enumerable_thread_specific<hist::detail::TailSketch> sketches;
  for_each_row(v, st, bg, mask, region,
               [&](const Split& sp, const float*, const float* gm, const std::uint8_t* m, Rows&) {
                 Range& p = part.local();
                 p.add(gm + sp.lo, m == nullptr ? nullptr : m + sp.lo, sp.hi - sp.lo);
                 const auto kept = [&](std::int64_t a, std::int64_t b) {
                   std::uint64_t n = 0;
                   for (std::int64_t i = a; i < b; ++i) n += m == nullptr || m[i] == 0;
                   return n;
                 };
                 const std::uint64_t background = kept(sp.first, sp.lo) + kept(sp.hi, sp.last);
                 if (background > 0) p.merge({0.0f, 0.0f});
                 if (sketch == nullptr) return;
                 hist::detail::TailSketch& s = sketches.local();
                 if (background > 0) s.add(0.0f, background);
                 for (std::int64_t i = sp.lo; i < sp.hi; ++i)
                   if ((m == nullptr || m[i] == 0) && std::isfinite(gm[i])) s.add(gm[i]);
               });
  Range all;
  for (const auto& p : part) all.merge(p);
  if (sketch != nullptr)
    for (const auto& s : sketches) sketch->merge(s);
  return all;
}

// hist::detail::Binning's rule on float input, without double arithmetic in the loop.
// Binning puts v in bin b iff edge(b) ≤ v < edge(b+1) (the last bin closed at max), edges
// in double. For a float v, "v ≥ edge(b)" is "v ≥ T[b]" with T[b] the smallest float not
// below edge(b); likewise for the range ends. A float guess of the bin is then settled
// against T, so the result is Binning's exactly, however far off the guess is.
class FastBin {
 public:
  explicit FastBin(const hist::Axis& a)
      : bins_(a.bins), norm_(static_cast<float>(a.bins / (a.max - a.min))) {
    const hist::detail::Binning b(a);
    lo_ = float_at_or_above(a.min);
    hi_ = float_at_or_below(a.max);
    base_ = lo_;
    top_ = static_cast<float>(bins_ - 1);
    t_.resize(static_cast<std::size_t>(bins_ + 1));
    for (int i = 0; i <= bins_; ++i) t_[static_cast<std::size_t>(i)] = float_at_or_above(b.edge(i));
    t_[static_cast<std::size_t>(bins_)] =
        std::numeric_limits<float>::infinity();  // last bin closed
  }

  // A first guess of v's bin in [0, bins): straight-line, so a loop of guesses vectorises.
  // Any value (NaN, ±inf) gives some index in range; settle() decides.
  int guess(float v) const {
    float x = (v - base_) * norm_;
    x = x <= top_ ? x : top_;
    return static_cast<int>(x >= 0.0f ? x : 0.0f);
  }
  // Bin of a finite v from a guess in [0, bins), or -1 outside [min, max].
  int settle(int b, float v) const {
    if (!(v >= lo_ && v <= hi_)) return -1;
    const float* t = t_.data();
    while (b > 0 && v < t[b]) --b;
    while (v >= t[b + 1]) ++b;
    return b;
  }
  int operator()(float v) const { return settle(guess(v), v); }

 private:
  static float float_at_or_above(double e) {
    float f = static_cast<float>(e);
    if (static_cast<double>(f) < e) f = std::nextafter(f, std::numeric_limits<float>::infinity());
    return f;
  }
  static float float_at_or_below(double e) {
    float f = static_cast<float>(e);
    if (static_cast<double>(f) > e) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
    return f;
  }

  int bins_;
  float norm_, lo_ = 0, hi_ = 0, base_ = 0, top_ = 0;
  std::vector<float> t_;  // t_[b]: smallest float in bin ≥ b; t_[bins] = +inf
};

// Per-thread counts: uint32 (half the cache footprint of uint64), folded into uint64
// before they could overflow.
struct Counts {
  std::vector<std::uint32_t> small;
  std::vector<std::uint64_t> big;
  std::vector<std::uint64_t> edges;  // overflow row, then underflow row (bins_x each)
  std::uint64_t pending = 0, out_of_range = 0, nonfinite = 0, excluded = 0;

  void fold() {
    if (big.empty()) big.assign(small.size(), 0);
    for (std::size_t b = 0; b < small.size(); ++b) big[b] += small[b];
    std::fill(small.begin(), small.end(), 0u);
    pending = 0;
  }
};

}  // namespace

hist::Histogram grid_value_gradient_histogram(const GridGeometry& grid,
                                              std::span<const float> values,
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
  const detail::Region region = region_of(v, options.region);

  // Axes: automatic ranges from the passes above, through make_axis so that a degenerate
  // range is widened exactly as the non-fused path does; |∇f| from [0, max].
  using Kind = hist::RangeSpec::Kind;
  const bool auto_value = options.value_range.kind == Kind::automatic;
  Background bg(v, mask, auto_value, region);
  hist::Histogram h;
  h.axes.resize(2);
  const Kind grad_kind = options.gradmag_range.kind;
  if (grad_kind == Kind::automatic || grad_kind == Kind::exact) {
    std::optional<hist::detail::TailSketch> sketch;
    if (grad_kind == Kind::automatic) sketch.emplace();
    const Range g = gradmag_range(v, st, bg, mask, region, sketch ? &*sketch : nullptr);  // fills the
                                                                                // background
    h.axes[1] = hist::detail::extent_axis(Quantity::gradmag, options.bins_gradmag, grad_kind, g.lo,
                                          g.hi, sketch ? &*sketch : nullptr, true);
  } else {
    if (auto_value) bg.fill();  // the value axis is needed before the histogram pass
    h.axes[1] = hist::make_axis(Quantity::gradmag, options.bins_gradmag, options.gradmag_range, {});
  }
  h.axes[0] = auto_value ? bg.values().axis(Quantity::value, options.bins_value)
                         : hist::make_axis(Quantity::value, options.bins_value,
                                           options.value_range, values, options.excluded);
  const FastBin bin_value(h.axes[0]), bin_grad(h.axes[1]);
  const std::size_t bins_x = static_cast<std::size_t>(h.axes[0].bins);
  const std::size_t nbins = bins_x * static_cast<std::size_t>(h.axes[1].bins);
  const int zero_bin = bin_grad(0.0f);  // the background's |∇f|
  const double grad_max = h.axes[1].max;
  const auto row = static_cast<std::uint64_t>(v.nx);

  tbb::enumerable_thread_specific<Counts> counts(
      [&] { return Counts{.small = std::vector<std::uint32_t>(nbins)}; });
  for_each_row(
      v, st, bg, mask, region,
      [&](const Split& sp, const float* f, const float* gm, const std::uint8_t* m, Rows& r) {
        Counts& c = counts.local();
        if (c.pending + row > std::numeric_limits<std::uint32_t>::max()) c.fold();
        c.pending += row;
        std::uint32_t* cnt = c.small.data();
        // Out-of-range codes: kOut, or an overflow (underflow) row entry for a value in bin
        // bx with |∇f| above (below) the axis: kOver - bx (kOver - bins_x - bx).
        constexpr std::ptrdiff_t kOut = -1, kOver = -2;
        const auto edge_code = [&](int bx, float g) {
          if (bx < 0) return kOut;
          return kOver - static_cast<std::ptrdiff_t>(bx) -
                 (g > grad_max ? 0 : static_cast<std::ptrdiff_t>(bins_x));
        };
        const auto out = [&](std::ptrdiff_t code, std::uint64_t n) {
          c.out_of_range += n;
          if (code == kOut) return;
          if (c.edges.empty()) c.edges.assign(2 * bins_x, 0);
          c.edges[static_cast<std::size_t>(kOver - code)] += n;
        };
        // A background stretch: every kept node lands in (bin(c), bin(0)).
        const auto background = [&](std::int64_t a, std::int64_t b, float value) {
          std::uint64_t kept = static_cast<std::uint64_t>(b - a);
          if (m != nullptr)
            for (std::int64_t i = a; i < b; ++i) kept -= m[i] != 0;
          c.excluded += static_cast<std::uint64_t>(b - a) - kept;
          const int bx = bin_value(value);
          if (bx < 0 || zero_bin < 0)
            out(zero_bin < 0 ? edge_code(bx, 0.0f) : kOut, kept);
          else
            cnt[static_cast<std::size_t>(bx) + bins_x * static_cast<std::size_t>(zero_bin)] +=
                static_cast<std::uint32_t>(kept);
        };
        background(sp.first, sp.lo, sp.left);
        background(sp.hi, sp.last, sp.right);
        // Runs of equal (value, |∇f|) pairs share their bin; counted in a register, added once.
        float run_f = std::numeric_limits<float>::quiet_NaN(), run_g = run_f;
        std::ptrdiff_t run_bin = kOut;
        std::uint32_t run = 0;
        const auto flush = [&] {
          if (run_bin >= 0)
            cnt[run_bin] += run;
          else
            out(run_bin, run);
          run = 0;
        };
        std::int32_t* gx = r.bin_x.data();
        std::int32_t* gy = r.bin_y.data();
        for (std::int64_t i = sp.lo; i < sp.hi; ++i)
          gx[i] = bin_value.guess(f[i]), gy[i] = bin_grad.guess(gm[i]);
        // The classification order of hist::histogram: mask, then non-finite, then range.
        for (std::int64_t i = sp.lo; i < sp.hi; ++i) {
          if (m != nullptr && m[i] != 0) {
            ++c.excluded;
            continue;
          }
          const float fi = f[i], gi = gm[i];
          if (fi == run_f && gi == run_g) {  // false for NaN: never a run of non-finite
            ++run;
            continue;
          }
          flush();
          if (!std::isfinite(fi) || !std::isfinite(gi)) {
            ++c.nonfinite;
            run_f = run_g = std::numeric_limits<float>::quiet_NaN();
            continue;
          }
          const int bx = bin_value.settle(gx[i], fi), by = bin_grad.settle(gy[i], gi);
          run_f = fi, run_g = gi, run = 1;
          run_bin = bx < 0 || by < 0
                        ? (by < 0 ? edge_code(bx, gi) : kOut)
                        : static_cast<std::ptrdiff_t>(static_cast<std::size_t>(bx) +
                                                      bins_x * static_cast<std::size_t>(by));
        }
        flush();
      });
  h.counts.assign(nbins, 0);
  std::vector<std::uint64_t> edges;
  for (const Counts& c : counts) {  // integer sums: exact in any order
    for (std::size_t b = 0; b < nbins; ++b) h.counts[b] += c.small[b];
    if (!c.big.empty())
      for (std::size_t b = 0; b < nbins; ++b) h.counts[b] += c.big[b];
    h.out_of_range += c.out_of_range;
    h.nonfinite += c.nonfinite;
    h.excluded += c.excluded;
    if (c.edges.empty()) continue;
    if (edges.empty()) edges.assign(2 * bins_x, 0);
    for (std::size_t b = 0; b < 2 * bins_x; ++b) edges[b] += c.edges[b];
  }
  // As hist::histogram: a row only where it holds something.
  const auto keep_row = [&](std::size_t from, std::vector<std::uint64_t>& to) {
    const auto a = edges.begin() + static_cast<std::ptrdiff_t>(from),
               b = a + static_cast<std::ptrdiff_t>(bins_x);
    if (std::any_of(a, b, [](std::uint64_t n) { return n != 0; })) to.assign(a, b);
  };
  if (!edges.empty()) {
    keep_row(0, h.overflow);
    keep_row(bins_x, h.underflow);
  }
  std::uint64_t counted = 1;
  for (int a = 0; a < 3; ++a) counted *= static_cast<std::uint64_t>(region.hi[a] - region.lo[a]);
  h.samples = counted - h.out_of_range - h.nonfinite - h.excluded;
  return h;
}

FusedExtents grid_value_gradient_extents(const GridGeometry& grid, std::span<const float> values,
                                         Gradient gradient, const std::optional<std::array<Index3, 2>>& box,
                                         bool want_sketch) {
  detail::check_grid(grid, values.size());
  const detail::GradientStencil st = detail::make_gradient_stencil(gradient, grid.spacing);
  const GridView v{values.data(), grid.dims[0], grid.dims[1], grid.dims[2]};
  const detail::Region region = region_of(v, box);
  Background bg(v, nullptr, true, region);
  FusedExtents e;
  if (want_sketch) e.sketch.emplace();
  const Range g = gradmag_range(v, st, bg, nullptr, region, e.sketch ? &*e.sketch : nullptr);  // fills bg
  if (g.lo <= g.hi) e.gradmag_lo = g.lo, e.gradmag_hi = g.hi;
  if (bg.values().lo <= bg.values().hi) e.value_lo = bg.values().lo, e.value_hi = bg.values().hi;
  return e;
}

}  // namespace volsig::deriv
