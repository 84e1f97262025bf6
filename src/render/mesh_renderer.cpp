// SPDX-License-Identifier: MIT
// The tetrahedral ray caster (render.hpp, METHODS.md §8). Construction keeps the tets with
// their face neighbours (compute_face_adjacency) and builds the BVH over the boundary
// faces; a render packs the channels it needs per vertex (the table's axes, then the
// gradient when shading) so the walk reads one short run of floats per vertex, and picks
// the kernel for the table's dimension × shading once (tet_walk.hpp).
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>

#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "boundary_bvh.hpp"
#include "sampling.hpp"
#include "tet_walk.hpp"
#include "volsig/error.hpp"

namespace volsig::render {

struct MeshRenderer::Impl {
  std::vector<Vec3> points;
  std::vector<detail::TetRecord> tets;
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
  const std::pair<const char*, const std::vector<float>*> all[] = {
      {"value", &c.value}, {"gradmag", &c.gradmag}, {"d2", &c.d2}, {"cov", &c.cov},
      {"gx", &c.gx},       {"gy", &c.gy},           {"gz", &c.gz}};
  if (c.value.empty()) throw Error("", "value", "the renderer needs the value channel");
  for (const auto& [name, v] : all)
    if (!v->empty() && v->size() != n)
      throw Error("", name,
                  "has " + std::to_string(v->size()) + " values for " + std::to_string(n) + " points");
  const bool any_g = !c.gx.empty() || !c.gy.empty() || !c.gz.empty();
  if (any_g && (c.gx.empty() || c.gy.empty() || c.gz.empty()))
    throw Error("", "gradient", "needs all of gx, gy, gz or none");
}

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// Boundary face f of tet t (opposite vertex f), ordered so its normal points into the tet.
detail::BoundaryFace boundary_face(const TetMesh& mesh, std::size_t t, int f) {
  const Tet& tet = mesh.tets[t];
  detail::BoundaryFace face{};
  int m = 0;
  for (int i = 0; i < 4; ++i)
    if (i != f) face.v[m++] = tet[static_cast<std::size_t>(i)];
  face.tet = static_cast<std::uint32_t>(t);
  const Vec3& a = mesh.points[face.v[0]];
  const Vec3 n = cross(sub(mesh.points[face.v[1]], a), sub(mesh.points[face.v[2]], a));
  if (dot(n, sub(mesh.points[tet[static_cast<std::size_t>(f)]], a)) < 0) std::swap(face.v[1], face.v[2]);
  return face;
}

// Per vertex: the table axes' channels, then gx, gy, gz when shading.
std::vector<float> pack_channels(const detail::AxisChannels& axes, const SampleChannels& ch,
                                 bool shade, std::size_t points) {
  const std::size_t k = static_cast<std::size_t>(axes.dims) + (shade ? 3 : 0);
  std::vector<float> out(k * points);
  for (std::size_t p = 0; p < points; ++p) {
    float* dst = &out[k * p];
    for (int a = 0; a < axes.dims; ++a) *dst++ = (*axes.channel[static_cast<std::size_t>(a)])[p];
    if (shade) {
      *dst++ = ch.gx[p];
      *dst++ = ch.gy[p];
      *dst++ = ch.gz[p];
    }
  }
  return out;
}

// Traces every pixel the tile loop will ask for, tile by tile in parallel, kLanes rays at
// a time (tet_walk.hpp), into `rgba`; `done` marks them. Which pixels are traced follows
// for_each_tile (every subsample-th column and row, and the last); any other pixel it
// asks for is traced on the spot, so the image never depends on this guess.
template <int kDims, bool kShade>
void trace_all(const detail::MeshKernel& k, const View& view, const RenderOptions& o,
               std::vector<std::array<float, 4>>& rgba, std::vector<std::uint8_t>& done,
               tbb::enumerable_thread_specific<detail::WalkCounts>& counts) {
  const int w = o.camera.width, h = o.camera.height, n = o.subsample, tile = o.tile;
  const auto traced = [n](int i, int size) { return i % n == 0 || i == size - 1; };
  const int tiles_x = (w + tile - 1) / tile, tiles_y = (h + tile - 1) / tile;
  const auto ray_of = [&view](int x, int y) { return view.ray(x + 0.5, y + 0.5); };
  const auto run = [&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y), [&](const tbb::blocked_range<int>& r) {
      std::vector<std::array<int, 2>> pixels;
      std::vector<std::array<float, 4>> out;
      detail::WalkCounts& c = counts.local();
      for (int t = r.begin(); t != r.end(); ++t) {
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
  };
  if (o.threads > 0) {
    tbb::task_arena arena(o.threads);
    arena.execute(run);
  } else {
    run();
  }
}

template <int kDims>
void trace_dims(const detail::MeshKernel& k, bool shade, const View& view, const RenderOptions& o,
                std::vector<std::array<float, 4>>& rgba, std::vector<std::uint8_t>& done,
                tbb::enumerable_thread_specific<detail::WalkCounts>& counts) {
  if (shade)
    trace_all<kDims, true>(k, view, o, rgba, done, counts);
  else
    trace_all<kDims, false>(k, view, o, rgba, done, counts);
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
  for (std::size_t t = 0; t < nt; ++t) {
    detail::TetRecord& r = m.tets[t];
    for (int f = 0; f < 4; ++f) {
      r.v[f] = mesh.tets[t][static_cast<std::size_t>(f)];
      r.nb[f] = static_cast<std::int32_t>(adj.neighbour[4 * t + static_cast<std::size_t>(f)]);
      // Unpaired faces (boundary or non-manifold) are where rays enter and leave.
      if (r.nb[f] < 0) faces.push_back(boundary_face(mesh, t, f));
    }
    const Tet& v = mesh.tets[t];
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

Image MeshRenderer::render(const tf::Table& table, const RenderOptions& options,
                           RenderStats* stats) const {
  const auto start = std::chrono::steady_clock::now();
  detail::check_options(options);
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
  k.bvh = &impl_->bvh;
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
  switch (axes.dims) {
    case 1: trace_dims<1>(k, shade, view, options, rgba, done, counts); break;
    case 2: trace_dims<2>(k, shade, view, options, rgba, done, counts); break;
    default: trace_dims<3>(k, shade, view, options, rgba, done, counts); break;
  }
  Image img;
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
  if (stats != nullptr) {
    *stats = RenderStats{};
    for (const auto& c : counts) {
      stats->rays += c.rays;
      stats->samples += c.samples;
      stats->reentries += c.reentries;
      stats->degenerate += c.degenerate;
      stats->skipped += c.steps;  // I-TEMP
    }
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return img;
}

}  // namespace volsig::render
