// SPDX-License-Identifier: MIT
// The tetrahedral ray caster (render.hpp, METHODS.md §8). Construction keeps the tets with
// their face neighbours (compute_face_adjacency) and builds the BVH over the boundary
// faces; a render packs the channels it needs per vertex (the table's axes, then the
// gradient when shading) so the walk reads one short run of floats per vertex, and picks
// the kernel for the table's dimension × shading once (tet_walk.hpp), and skips the tets
// the table makes empty (mesh_skip.hpp).
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <atomic>

#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "boundary_bvh.hpp"
#include "mesh_skip.hpp"
#include "sampling.hpp"
#include "tet_walk.hpp"
#include "volsig/error.hpp"

namespace volsig::render {

struct MeshRenderer::Impl {
  std::vector<Vec3> points;
  std::vector<detail::TetRecord> tets;  // in Morton order (see the constructor)
  std::vector<std::uint8_t> kind;  // detail::TetKind per tet
  detail::BoundaryBvh bvh;
  SampleChannels channels;
  double mean_edge = 1;
  std::array<double, 6> bounds{};
};

namespace {

// A tet counts as flat (for RenderStats::degenerate) below this |volume| / mean edge³; the
// walk itself treats every tet alike.
constexpr double kFlatVolume = 1e-9;

void check_input(const TetMesh& mesh, const SampleChannels& c) {
  if (mesh.tets.empty()) throw Error("", "tets", "rendering a mesh needs at least one tetrahedron");
  if (mesh.tets.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw Error("", "tets", "the mesh renderer handles at most 2^31 − 1 tetrahedra");
  const std::size_t n = mesh.points.size();
  for (std::size_t t = 0; t < mesh.tets.size(); ++t)
    for (std::uint32_t v : mesh.tets[t])
      if (v >= n)
        throw Error("", "tets", "tetrahedron " + std::to_string(t) + " refers to point " +
                                    std::to_string(v) + " of " + std::to_string(n));
  for (const Vec3& p : mesh.points)
    if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])))
      throw Error("", "points", "the mesh has a non-finite point");
  detail::check_channels(c, n, "points");
}

// Per vertex: the table axes' channels, then gx, gy, gz when shading.
std::vector<float> pack_channels(const detail::AxisChannels& axes, const SampleChannels& ch,
                                 bool shade, std::size_t points) {
  const std::size_t k = static_cast<std::size_t>(axes.dims) + (shade ? 3 : 0);
  std::vector<float> out(k * points);
  for (std::size_t p = 0; p < points; ++p) {
    float* dst = &out[k * p];
    const std::size_t i = p;
    for (int a = 0; a < axes.dims; ++a) *dst++ = (*axes.channel[static_cast<std::size_t>(a)])[i];
    if (shade) {
      *dst++ = ch.gx[i];
      *dst++ = ch.gy[i];
      *dst++ = ch.gz[i];
    }
  }
  return out;
}

// Traces every pixel the tile loop will ask for, tile by tile in parallel (the caller's
// arena), into `rgba`; `done` marks them. Done here rather than inside for_each_tile's
// per-pixel callback so the skip region (mesh_skip.hpp) is built once per render first
// and each tile's rays go through one walker. Which pixels are traced follows
// for_each_tile (every subsample-th column and row, and the last); any other pixel it
// asks for is traced on the spot, so the image never depends on this guess. A cancel
// request is seen before each tile; false when tiles were skipped.
template <int kDims, bool kShade>
bool trace_all(const detail::MeshKernel& k, const View& view, const RenderOptions& o,
               std::vector<std::array<float, 4>>& rgba, std::vector<std::uint8_t>& done,
               tbb::enumerable_thread_specific<detail::WalkCounts>& counts) {
  const int w = o.camera.width, h = o.camera.height, n = o.subsample, tile = o.tile;
  const auto traced = [n](int i, int size) { return i % n == 0 || i == size - 1; };
  const int tiles_x = (w + tile - 1) / tile, tiles_y = (h + tile - 1) / tile;
  const auto ray_of = [&view](int x, int y) { return view.ray(x + 0.5, y + 0.5); };
  std::atomic<bool> skipped{false};
  tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y), [&](const tbb::blocked_range<int>& r) {
      std::vector<std::array<int, 2>> pixels;
      std::vector<std::array<float, 4>> out;
      detail::WalkCounts& c = counts.local();
      for (int t = r.begin(); t != r.end(); ++t) {
        if (detail::cancel_requested(o)) {
          skipped.store(true, std::memory_order_relaxed);
          return;
        }
        const int x0 = (t % tiles_x) * tile, y0 = (t / tiles_x) * tile;
        pixels.clear();
        for (int y = y0; y < std::min(y0 + tile, h); ++y)
          for (int x = x0; x < std::min(x0 + tile, w); ++x)
            if (traced(x, w) && traced(y, h)) pixels.push_back({x, y});
        out.resize(pixels.size());
        detail::trace_pixels<kDims, kShade>(k, ray_of, pixels.data(), static_cast<int>(pixels.size()),
                                            out.data(), c);
        for (std::size_t i = 0; i < pixels.size(); ++i) {
          const std::size_t at = static_cast<std::size_t>(pixels[i][1]) * static_cast<std::size_t>(w) +
                                 static_cast<std::size_t>(pixels[i][0]);
          rgba[at] = out[i];
          done[at] = 1;
        }
      }
    });
  return !skipped.load();
}

template <int kDims>
bool trace_dims(const detail::MeshKernel& k, bool shade, const View& view, const RenderOptions& o,
                std::vector<std::array<float, 4>>& rgba, std::vector<std::uint8_t>& done,
                tbb::enumerable_thread_specific<detail::WalkCounts>& counts) {
  return shade ? trace_all<kDims, true>(k, view, o, rgba, done, counts)
               : trace_all<kDims, false>(k, view, o, rgba, done, counts);
}

template <int kDims, bool kShade>
std::array<float, 4> trace_one(const detail::MeshKernel& k, const View& view, int x, int y,
                               detail::WalkCounts& counts) {
  const std::array<int, 2> pixel{x, y};
  std::array<float, 4> out{};
  detail::trace_pixels<kDims, kShade>(
      k, [&view](int px, int py) { return view.ray(px + 0.5, py + 0.5); }, &pixel, 1, &out, counts);
  return out;
}

// Spreads the low 10 bits of x to every third bit.
std::uint32_t spread3(std::uint32_t x) {
  x &= 0x3ff;
  x = (x | (x << 16)) & 0x030000ff;
  x = (x | (x << 8)) & 0x0300f00f;
  x = (x | (x << 4)) & 0x030c30c3;
  x = (x | (x << 2)) & 0x09249249;
  return x;
}

// Items sorted by the Morton code of their positions (centre(i, a): coordinate a of item
// i) on a 1024³ lattice over the bounds; ties by index: the same order on every run.
template <class Centre>
std::vector<std::uint32_t> morton_order(const TetMesh& mesh, std::size_t n, Centre centre) {
  const std::array<double, 6> b = mesh.bounds();
  double scale[3];
  for (int a = 0; a < 3; ++a) {
    const double span = b[2 * a + 1] - b[2 * a];
    scale[a] = span > 0 ? 1023.0 / span : 0.0;
  }
  std::vector<std::uint64_t> key(n);
  for (std::size_t t = 0; t < n; ++t) {
    std::uint32_t code = 0;
    for (int a = 0; a < 3; ++a) {
      const double q = std::clamp((centre(t, a) - b[2 * a]) * scale[a], 0.0, 1023.0);
      code |= spread3(static_cast<std::uint32_t>(q)) << a;
    }
    key[t] = static_cast<std::uint64_t>(code) << 32 | t;
  }
  std::sort(key.begin(), key.end());
  std::vector<std::uint32_t> order(key.size());
  for (std::size_t t = 0; t < key.size(); ++t) order[t] = static_cast<std::uint32_t>(key[t]);
  return order;
}

}  // namespace

MeshRenderer::MeshRenderer(const TetMesh& mesh, SampleChannels channels)
    : impl_(std::make_unique<Impl>()) {
  check_input(mesh, channels);
  Impl& m = *impl_;
  m.points = mesh.points;
  m.bounds = mesh.bounds();
  m.mean_edge = compute_edge_stats(mesh).mean;
  if (!(m.mean_edge > 0)) throw Error("", "points", "the mesh's edges all have length 0");

  const FaceAdjacency adj = compute_face_adjacency(mesh);
  const std::size_t nt = mesh.tets.size();
  m.tets.resize(nt);
  m.kind.resize(nt);
  std::vector<detail::BoundaryFace> faces;
  faces.reserve(adj.boundary_faces + adj.nonmanifold_faces);
  const double flat_volume = kFlatVolume * m.mean_edge * m.mean_edge * m.mean_edge;
  // The records are kept in Morton order of the tets' centroids: neighbours along any
  // ray direction then sit close in memory, where the input order (often a grid's, x
  // fastest) puts a step along z a page or more away, and the walk waits on each load.
  const std::vector<std::uint32_t> order = morton_order(mesh, nt, [&](std::size_t t, int a) {
    double c = 0;
    for (std::uint32_t v : mesh.tets[t]) c += mesh.points[v][static_cast<std::size_t>(a)];
    return c / 4;
  });
  std::vector<std::uint32_t> rank(nt);
  for (std::size_t t = 0; t < nt; ++t) rank[order[t]] = static_cast<std::uint32_t>(t);
  for (std::size_t t = 0; t < nt; ++t) {
    const std::size_t old = order[t];
    detail::TetRecord& r = m.tets[t];
    for (int f = 0; f < 4; ++f) r.v[f] = mesh.tets[old][static_cast<std::size_t>(f)];
    for (int f = 0; f < 4; ++f) {
      const std::int64_t nb = adj.neighbour[4 * old + static_cast<std::size_t>(f)];
      r.nb[f] = nb < 0 ? -1 : static_cast<std::int32_t>(rank[static_cast<std::size_t>(nb)]);
      // Unpaired faces (boundary or non-manifold) are where rays enter and leave.
      if (r.nb[f] < 0) faces.push_back(detail::inward_face(m.points, r, static_cast<std::uint32_t>(t), f));
    }
    const Tet& v = mesh.tets[old];
    const bool repeated = v[0] == v[1] || v[0] == v[2] || v[0] == v[3] || v[1] == v[2] || v[1] == v[3] || v[2] == v[3];
    m.kind[t] = repeated ? detail::kRepeated
                : std::abs(signed_volume(mesh, v)) <= flat_volume ? detail::kFlat
                                                                   : detail::kRegular;
  }
  m.bvh = detail::BoundaryBvh(m.points, std::move(faces));
  m.channels = std::move(channels);
}

MeshRenderer::~MeshRenderer() = default;
MeshRenderer::MeshRenderer(MeshRenderer&&) noexcept = default;

double MeshRenderer::reference_length() const { return impl_->mean_edge; }
std::array<double, 6> MeshRenderer::bounds() const { return impl_->bounds; }
const SampleChannels& MeshRenderer::channels() const { return impl_->channels; }

RgbaFloatImage MeshRenderer::render(const tf::Table& table, const RenderOptions& options,
                           RenderStats* stats) const {
  const auto start = std::chrono::steady_clock::now();
  detail::check_options(options);
  detail::throw_if_cancelled(options, stats);
  const View view(options.camera, bounds());
  const detail::AxisChannels axes = detail::resolve_axes(table, impl_->channels);
  const SampleChannels& ch = impl_->channels;
  // Without a gradient there is nothing to light: unshaded (as the grid caster).
  const bool shade = options.lighting.enabled && !ch.gx.empty();
  const std::vector<float> packed = pack_channels(axes, ch, shade, impl_->points.size());

  detail::MeshKernel k{.lookup = detail::TableLookup(table)};
  k.tets = impl_->tets.data();
  k.points = &impl_->points;
  k.kind = impl_->kind.data();
  k.bvh = k.mesh_bvh = &impl_->bvh;
  k.channels = packed.data();
  k.lighting = options.lighting;
  k.step = options.step * reference_length();
  k.reference = options.reference_step * reference_length();
  k.termination = options.termination >= 1 ? std::numeric_limits<float>::infinity()
                                           : static_cast<float>(options.termination);
  // A ray crosses each tet at most once per entry; 4× the tet count bounds any walk,
  // including one that loops on inconsistent input.
  k.max_steps = 4 * impl_->tets.size() + 64;

  tbb::enumerable_thread_specific<detail::WalkCounts> counts;
  const std::size_t pixels = static_cast<std::size_t>(options.camera.width) * static_cast<std::size_t>(options.camera.height);
  std::vector<std::array<float, 4>> rgba(pixels);
  std::vector<std::uint8_t> done(pixels, 0);
  detail::SkipRegion region;
  bool complete = false;
  const auto run = [&] {
    if (options.empty_space_skipping) {
      region = detail::skip_region(impl_->points, impl_->tets, impl_->kind, k.lookup, table, axes.dims,
                                   packed.data(), axes.dims + (shade ? 3 : 0));
      if (!region.all) {
        k.kind = region.kind.data();
        k.bvh = &region.bvh;
      }
    }
    if (detail::cancel_requested(options)) return;  // before the first tile
    switch (axes.dims) {
      case 1: complete = trace_dims<1>(k, shade, view, options, rgba, done, counts); break;
      case 2: complete = trace_dims<2>(k, shade, view, options, rgba, done, counts); break;
      default: complete = trace_dims<3>(k, shade, view, options, rgba, done, counts); break;
    }
  };
  if (options.threads > 0) {
    tbb::task_arena arena(options.threads);
    arena.execute(run);
  } else {
    run();
  }
  const auto report = [&] {
    if (stats == nullptr) return;
    *stats = RenderStats{};
    for (const auto& c : counts) {
      stats->rays += c.rays;
      stats->samples += c.samples;
      stats->reentries += c.reentries;
      stats->degenerate += c.degenerate;
    }
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  if (!complete) {
    report();  // the work done before the request (render.hpp)
    throw Cancelled();
  }
  RgbaFloatImage img;
  try {
    detail::for_each_tile(options, img, [&](int px, int py) {
      const std::size_t at = static_cast<std::size_t>(py) * static_cast<std::size_t>(options.camera.width) +
                             static_cast<std::size_t>(px);
      if (done[at]) return rgba[at];
      detail::WalkCounts& c = counts.local();
      switch (axes.dims) {
        case 1: return shade ? trace_one<1, true>(k, view, px, py, c) : trace_one<1, false>(k, view, px, py, c);
        case 2: return shade ? trace_one<2, true>(k, view, px, py, c) : trace_one<2, false>(k, view, px, py, c);
        default: return shade ? trace_one<3, true>(k, view, px, py, c) : trace_one<3, false>(k, view, px, py, c);
      }
    });
  } catch (const Cancelled&) {
    report();
    throw;
  }
  report();
  return img;
}

}  // namespace volsig::render
