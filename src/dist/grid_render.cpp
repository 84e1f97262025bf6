// SPDX-License-Identifier: MIT
// The distributed grid render (dist.hpp, docs/DISTRIBUTED.md): every rank makes the render
// channels of its blocks from their boxes (the ghost layers of the channels' stencils plus
// the nodes trilinear sampling reads past a block's own cells), ray-casts each block as a
// piece of the whole image (render::GridPiece: the whole render's rays and sample
// positions, only the samples on the block's own span of each ray), and the blocks' images
// are composited sort-last by DIY's swap reduction.
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "dist/agreed.hpp"
#include "dist/box_reader.hpp"
#include "dist/diy_layer.hpp"
#include "dist/peak_memory.hpp"
#include "volsig/derivatives.hpp"
#include "volsig/dist.hpp"
#include "volsig/error.hpp"

namespace volsig::dist {

namespace {

// Past the stencils' reach: a block owns the cells up to the next block's first node, so
// sampling reads one node beyond its core on the upper side, and a sample's position may
// round across a face into the cell beyond (render.hpp's GridPiece).
constexpr int kSamplingLayers = 2;

// The channels of one block's box, as render::make_channels makes them for the whole grid.
render::SampleChannels box_channels(const detail::BoxReader& reader, const detail::BoxReader& raw,
                                    const layer::Block& b, const GridRequest& r, std::size_t steps,
                                    const std::string& raw_name, GridGeometry& box_geometry, Index3& box_lo) {
  detail::BoxReader::Box box = reader.read(b, r.step);
  box_geometry = box.geometry;
  box_lo = box.lo;
  render::SampleChannels ch;
  if (r.needs.gradient || r.needs.d2) {
    deriv::Derivatives dv = deriv::grid_derivatives(
        box.geometry, box.values,
        {.gradient = r.estimator.gradient.value_or(deriv::GridDerivativeOptions{}.gradient),
         .second = r.needs.d2 ? r.estimator.second : deriv::SecondDerivative::none});
    if (r.needs.gradient) {
      ch.gradmag = std::move(dv.gradmag);
      ch.gx = std::move(dv.gx);
      ch.gy = std::move(dv.gy);
      ch.gz = std::move(dv.gz);
    }
    if (r.needs.d2) ch.d2 = std::move(dv.d2);
  }
  ch.value = std::move(box.values);
  if (r.needs.cov) {
    // Of the unsmoothed steps, as render::make_channels.
    std::vector<ScalarField> series(steps);
    for (std::size_t s = 0; s < steps; ++s) series[s].values = raw.read(b, s).values;
    ch.cov = render::cov_channel(series, raw_name);
  }
  return ch;
}

}  // namespace

RgbaFloatImage render(const GridSource& source, const tf::Table& table, const render::RenderOptions& options,
                      const GridRequest& r, const Options& o, Report* report) {
  const auto t_start = std::chrono::steady_clock::now();
  Report rep;
  rep.ranks = layer::size();
  std::vector<layer::Block> blocks;
  const GridGeometry& g = source.geometry;
  detail::agreed([&] {
    Dataset shape;
    shape.geometry = g;
    shape.steps.resize(source.steps);
    shape.source = source.name;
    r.estimator.validate(shape);
    if (r.step >= source.steps)
      throw Error(source.name, "render/time_step", "expected a step below " + std::to_string(source.steps));
    if (r.needs.d2 && r.estimator.second == deriv::SecondDerivative::none)
      throw Error(source.name, "estimator/second", "the TF is over d2: choose an f'' estimator, not none");
    if (r.needs.cov && source.steps < 2)
      throw Error(source.name, "render/table", "the TF is over cov, which needs a time series (more than one step)");
    if (options.subsample != 1)
      throw Error("", "render/subsample", "a distributed render traces every pixel (subsample 1)");
    rep.blocks = detail::checked_blocks(o, g.node_count(), rep.ranks);
    rep.ghost_layers = o.ghost_layers >= 0
                           ? o.ghost_layers
                           : detail::stencil_ghost_layers(r.estimator.smooth_levels, r.needs.gradient || r.needs.d2,
                                                          r.needs.d2) +
                                 kSamplingLayers;
    blocks = layer::all_blocks(g.dims, rep.blocks);
  });

  // Each of this rank's blocks as a piece of the whole image.
  std::uint64_t nodes_read = 0;
  const detail::BoxReader reader(source, rep.ghost_layers, r.estimator.smooth_levels, nodes_read);
  const detail::BoxReader raw(source, rep.ghost_layers, 0, nodes_read);
  std::vector<layer::BlockImage> images;
  detail::agreed([&] {
    for (const int u : layer::local_units(rep.blocks)) {
      const layer::Block& b = blocks[static_cast<std::size_t>(u)];
      render::GridPiece piece;
      piece.whole = g;
      GridGeometry box;
      render::SampleChannels ch = box_channels(reader, raw, b, r, source.steps, source.name, box, piece.box_lo);
      for (int a = 0; a < 3; ++a) {
        piece.own_lo[a] = b.lo[a];
        piece.own_hi[a] = std::min(b.hi[a], g.dims[a] - 1);
      }
      const render::GridRenderer caster(piece, box, std::move(ch));
      const RgbaFloatImage img = caster.render(table, options);
      layer::BlockImage out;
      out.gid = u;
      out.rgba.resize(4 * img.pixel_count());
      for (std::size_t p = 0; p < img.pixel_count(); ++p)
        for (std::size_t j = 0; j < 4; ++j) out.rgba[4 * p + j] = img.pixels[p][j];
      images.push_back(std::move(out));
    }
  });

  // Each pixel's ray origin in index space: the compositing's visibility order.
  const render::View view(options.camera, g.bounds());
  const std::array<double, 9> to_index = g.world_to_index();
  const int width = options.camera.width, height = options.camera.height;
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  std::vector<double> origins(3 * pixels);
  for (int py = 0; py < height; ++py)
    for (int px = 0; px < width; ++px) {
      const render::Ray ray = view.ray(px + 0.5, py + 0.5);
      double* at = origins.data() + 3 * (static_cast<std::size_t>(py) * static_cast<std::size_t>(width) +
                                         static_cast<std::size_t>(px));
      for (int a = 0; a < 3; ++a) {
        at[a] = 0;
        for (int c = 0; c < 3; ++c) at[a] += to_index[static_cast<std::size_t>(3 * a + c)] * (ray.origin[c] - g.origin[c]);
      }
    }
  layer::Traffic traffic;
  const std::vector<float> rgba =
      layer::composite_over(g.dims, rep.blocks, std::move(images), pixels, origins.data(), o.merge_k, traffic);

  std::vector<std::uint64_t> sums{nodes_read, traffic.bytes_sent};
  layer::all_sum(sums);
  rep.nodes_read = sums[0];
  rep.reduction_bytes = sums[1];
  rep.reduction_rounds = traffic.rounds;
  rep.passes = 1;
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  rep.peak_rank_bytes = detail::largest_peak_memory();
  if (report) *report = rep;

  RgbaFloatImage img;
  if (layer::rank() != 0) return img;
  img.width = width;
  img.height = height;
  img.pixels.resize(pixels);
  for (std::size_t p = 0; p < pixels; ++p)
    for (std::size_t j = 0; j < 4; ++j) img.pixels[p][j] = rgba[4 * p + j];
  return img;
}

}  // namespace volsig::dist
