// SPDX-License-Identifier: MIT
// The grid ray caster (render.hpp, METHODS.md §8). Rays are transformed into index space
// once (node (i, j, k) at index coordinates (i, j, k)), so axis-aligned and rotated grids
// share one kernel, and the ray parameter t stays the world distance. Sampling scheme:
// with L = t_exit − t_enter and Δs the step, N = ⌊L/Δs⌋ full steps are sampled at their
// midpoints t_enter + (k + ½)Δs, and the remaining partial step of length r = L − NΔs at
// its own midpoint with α corrected for r (α' = 1 − (1 − α)^(r/Δs₀)). This is the
// midpoint rule of the emission–absorption integral: a homogeneous medium is exact for
// any step, and the image changes smoothly with the step instead of jumping when a sample
// enters or leaves the box.
//
// Jitter: with the same step everywhere, neighbouring rays sample in lock-step, and a
// smooth surface crossed between samples shows as wood-grain rings. Each pixel's full
// steps therefore start u·Δs after the entry, u ∈ [0, 1) from interleaved gradient noise
// of the pixel (Jimenez 2014), and [t_enter, t_enter + uΔs] is one more partial step
// (α corrected as above, so a homogeneous medium stays exact). u depends on the pixel
// only: the image is the same for any thread count and every run (docs/RENDERING.md).
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "grid_ray.hpp"
#include "macro_cells.hpp"
#include "sampling.hpp"
#include "volsig/error.hpp"
#include "volsig/huge_pages.hpp"

namespace volsig::render {

struct GridRenderer::Impl {
  GridGeometry grid;  // the whole grid (a piece's too)
  std::optional<GridPiece> piece;
  Index3 box_dims{0, 0, 0};  // a piece's box
  SampleChannels channels;
  std::array<double, 9> to_index{};  // (direction · diag(spacing))⁻¹, row-major
  detail::MacroGrid macro;
  std::vector<detail::V4> node;  // interleave(channels); empty without a gradient
};

namespace {

void check_grid(const GridGeometry& g) {
  for (int a = 0; a < 3; ++a)
    if (g.dims[a] < 2)
      throw Error("", "dims", "rendering a grid needs at least 2 nodes per axis, not " +
                                  std::to_string(g.dims[a]));
  for (int a = 0; a < 3; ++a)
    if (!(g.spacing[a] > 0)) throw Error("", "spacing", "must be > 0");
}

detail::AxisMap axis_map(const tf::SpaceAxis& a) {
  detail::AxisMap m;
  const double span = a.max - a.min;
  m.last = static_cast<float>(a.bins - 1);
  m.scale = span != 0 ? static_cast<float>(a.bins / span) : 0.0f;
  m.offset = span != 0 ? static_cast<float>(-a.min * a.bins / span - 0.5) : 0.0f;
  return m;
}

// Chooses the kernel once per render: table dimension × shading.
template <int kDims>
std::array<float, 4> trace_dims(const detail::GridRay& k, bool shade, bool value_lane, const Ray& r,
                                double u, detail::RayCounts& c) {
  if (!shade) return k.trace<kDims, false, false>(r, u, c);
  return value_lane ? k.trace<kDims, true, true>(r, u, c) : k.trace<kDims, true, false>(r, u, c);
}

// Interleaved gradient noise (Jimenez, "Next generation post processing in Call of Duty:
// Advanced Warfare", 2014): a per-pixel offset in [0, 1) whose neighbours differ by much,
// so the jitter reads as fine noise rather than bands.
double pixel_jitter(int px, int py) {
  const double f = 0.06711056 * px + 0.00583715 * py;
  const double g = 52.9829189 * (f - std::floor(f));
  return g - std::floor(g);
}

// (gx, gy, gz, value) per node: what the shaded kernel reads at each trilinear corner.
std::vector<detail::V4> interleave(const SampleChannels& c) {
  std::vector<detail::V4> out;
  if (c.gx.empty()) return out;
  resize_on_huge_pages(out, c.value.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.size(), 1 << 16), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) out[i] = detail::V4{c.gx[i], c.gy[i], c.gz[i], c.value[i]};
  });
  return out;
}

}  // namespace

GridRenderer::GridRenderer(const GridGeometry& grid, SampleChannels channels)
    : impl_(std::make_unique<Impl>()) {
  check_grid(grid);
  detail::check_channels(channels, grid.node_count(), "nodes");
  impl_->grid = grid;
  impl_->to_index = grid.world_to_index();
  impl_->macro = detail::build_macro_grid(grid.dims, channels);
  impl_->node = interleave(channels);
  impl_->channels = std::move(channels);
}

GridRenderer::GridRenderer(const GridPiece& piece, const GridGeometry& box, SampleChannels channels)
    : impl_(std::make_unique<Impl>()) {
  const GridGeometry& g = piece.whole;
  check_grid(g);
  for (int a = 0; a < 3; ++a) {
    const std::int64_t need_lo = std::max<std::int64_t>(0, piece.own_lo[a] - 1);
    const std::int64_t need_hi = std::min<std::int64_t>(g.dims[a] - 1, piece.own_hi[a] + 1);
    if (piece.own_lo[a] < 0 || piece.own_hi[a] < piece.own_lo[a] || piece.own_hi[a] > g.dims[a] - 1 ||
        piece.box_lo[a] > need_lo || piece.box_lo[a] + box.dims[a] - 1 < need_hi)
      throw Error("", "piece", "a piece's box must hold its own cells and one node around them");
  }
  detail::check_channels(channels, box.node_count(), "nodes");
  impl_->grid = g;
  impl_->piece = piece;
  impl_->box_dims = box.dims;
  impl_->macro = detail::build_macro_grid(piece, box.dims, channels);
  impl_->to_index = g.world_to_index();
  impl_->node = interleave(channels);
  impl_->channels = std::move(channels);
}

GridRenderer::~GridRenderer() = default;
GridRenderer::GridRenderer(GridRenderer&&) noexcept = default;

double GridRenderer::reference_length() const {
  const Vec3& s = impl_->grid.spacing;
  return std::min({s[0], s[1], s[2]});
}
std::array<double, 6> GridRenderer::bounds() const { return impl_->grid.bounds(); }
const SampleChannels& GridRenderer::channels() const { return impl_->channels; }

RgbaFloatImage GridRenderer::render(const tf::Table& table, const RenderOptions& options,
                           RenderStats* stats) const {
  const auto start = std::chrono::steady_clock::now();
  detail::check_options(options);
  detail::throw_if_cancelled(options, stats);
  const View view(options.camera, bounds());
  const detail::AxisChannels axes = detail::resolve_axes(table, impl_->channels);
  const SampleChannels& ch = impl_->channels;

  detail::GridRay k;
  k.dims = impl_->grid.dims;
  k.origin = impl_->grid.origin;
  k.to_index = impl_->to_index;
  if (impl_->piece) {
    k.piece = true;
    k.box_lo = impl_->piece->box_lo;
    k.box_dims = impl_->box_dims;
    for (int a = 0; a < 3; ++a) {
      k.own_lo[a] = static_cast<double>(impl_->piece->own_lo[a]);
      k.own_hi[a] = static_cast<double>(impl_->piece->own_hi[a]);
    }
  }
  k.finish();
#if VOLSIG_GRID_AVX2
  k.avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#endif
  // α' for the full step baked into the table once (grid_tables.hpp); the TF itself for
  // the partial step.
  const detail::BakedTable baked = detail::bake_table(table, options.step / options.reference_step);
  k.baked = baked.rgba.data();
  k.baked_stride = baked.stride;
  k.table = table.rgba.data();
  k.table_size = {table.size(0), table.size(1), table.size(2)};
  for (int a = 0; a < axes.dims; ++a) {
    k.axis[a] = axis_map(table.axes[static_cast<std::size_t>(a)]);
    k.axis_channel[a] = axes.channel[static_cast<std::size_t>(a)]->data();
  }
  // Without a gradient there is nothing to light: unshaded (render.hpp).
  const bool shade = options.lighting.enabled && !impl_->node.empty();
  const std::vector<float> specular = shade ? detail::specular_table(options.lighting) : std::vector<float>{};
  k.node = impl_->node.data();
  k.ambient = static_cast<float>(options.lighting.ambient);
  k.diffuse = static_cast<float>(options.lighting.diffuse);
  k.specular = specular.data();
  const bool value_lane = axes.channel[0] == &ch.value;
  k.step = options.step * reference_length();
  k.reference = options.reference_step * reference_length();
  k.termination = options.termination >= 1 ? std::numeric_limits<float>::infinity()
                                           : static_cast<float>(options.termination);
  std::vector<std::uint8_t> empty;
  if (options.empty_space_skipping) {
    empty = detail::classify_empty(impl_->macro, table);
    k.empty = empty.data();
    k.macro_dims = impl_->macro.dims;
    k.macro_first = impl_->macro.first;
  }

  tbb::enumerable_thread_specific<detail::RayCounts> counts;
  const auto report = [&] {
    if (stats == nullptr) return;
    *stats = RenderStats{};
    for (const auto& c : counts) {
      stats->rays += c.rays;
      stats->samples += c.samples;
      stats->skipped += c.skipped;
    }
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  RgbaFloatImage img;
  try {
    detail::for_each_tile(options, img, [&](int px, int py) {
      const Ray r = view.ray(px + 0.5, py + 0.5);
      const double u = options.jitter ? pixel_jitter(px, py) : 0.0;
      detail::RayCounts& c = counts.local();
      switch (axes.dims) {
        case 1: return trace_dims<1>(k, shade, value_lane, r, u, c);
        case 2: return trace_dims<2>(k, shade, value_lane, r, u, c);
        default: return trace_dims<3>(k, shade, value_lane, r, u, c);
      }
    });
  } catch (const Cancelled&) {
    report();  // the work done before the request (render.hpp)
    throw;
  }
  report();
  return img;
}

}  // namespace volsig::render
