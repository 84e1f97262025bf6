// SPDX-License-Identifier: MIT
#pragma once
// Volume rendering of grids and tetrahedral meshes with baked TFs (METHODS.md §8):
// emission–absorption, front to back, C ← C + (1 − A)·α'·c, A ← A + (1 − A)·α', with the
// opacity corrected for the step, α' = 1 − (1 − α)^(Δs/Δs₀); early ray termination;
// Blinn–Phong shading from the gradient (a headlight). The TF is a tf::Table (1D/2D/3D)
// whose axes name the per-sample quantities it needs (value, gradmag, d2, cov); bake it
// with the range map composed and at the wanted time first. Multi-threaded over image
// tiles (oneTBB); every pixel is computed independently, so the image is the same for any
// thread count.
#include <array>
#include <atomic>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "volsig/camera.hpp"
#include "volsig/dataset.hpp"
#include "volsig/image.hpp"
#include "volsig/float_buffer.hpp"
#include "volsig/statistics.hpp"
#include "volsig/tf/bake.hpp"

namespace volsig::render {

// Per-sample (grid node or mesh vertex) quantities. A table axis over gradmag needs
// `gradmag`, over d2 `d2`, over cov `cov`; shading needs the gradient (gx, gy, gz, world
// coordinates). Empty: not available. Each is owned, or borrowed from where it was
// computed (a session's cache shares its arrays with the renderer: no copies).
struct SampleChannels {
  FloatBuffer value;
  FloatBuffer gradmag, d2, cov;
  FloatBuffer gx, gy, gz;
  const FloatBuffer* channel(tf::Quantity q) const;  // nullptr when empty
};

struct ChannelNeeds {
  bool gradient = true;  // shading or a gradmag axis
  bool d2 = false;
  bool cov = false;      // a time series' coefficient of variation (value then stays the step's value)
};
// The channels of one step of `data`, derivatives by the statistics pipeline's estimators
// (`estimator`: gradient, smoothing, k…; grids prewitt, meshes knn-wls by default; the
// outlier filter does not apply to channels). Errors name fields ("render/time_step").
SampleChannels make_channels(const Dataset& data, std::size_t step, const ChannelNeeds& needs,
                             const stats::EstimatorOptions& estimator = {});
// What a table needs (plus the gradient when shading).
ChannelNeeds needs_for(const tf::Table& table, bool shading);
// The cov channel of a series' steps (make_channels' rule: 0 where the CoV is undefined or
// a step is not finite); Error naming `source` and "render/table" for fewer than 2 steps.
std::vector<float> cov_channel(const std::vector<ScalarField>& steps, const std::string& source);

struct Lighting {
  bool enabled = true;
  double ambient = 0.25, diffuse = 0.65, specular = 0.3, shininess = 24;
};

struct RenderOptions {
  Camera camera;
  // Sampling distance and the TF's reference step Δs₀, both in units of the data's
  // reference length: the smallest grid spacing, or a mesh's mean edge length. The TF's α
  // is the opacity of one Δs₀.
  double step = 0.5;
  double reference_step = 1.0;
  Lighting lighting;
  bool empty_space_skipping = true;  // grids: macro-cells whose value range maps to α = 0
  bool jitter = true;                // grids: each pixel's samples start a fixed fraction of
                                     // a step in (no wood-grain rings; reproducible)
  double termination = 0.99;         // stop a ray at A ≥ this (≥ 1: never)
  int threads = 0;                   // 0: oneTBB's default; the image does not depend on it
  int tile = 16;                     // pixels per tile side
  int subsample = 1;                 // progressive mode: trace every n-th pixel in x and y
                                     // (n = 1, 2, 4, 8) and fill the rest bilinearly
  // Interactive rendering: when another thread sets *cancel, the tiles not yet started are
  // skipped and render() throws volsig::Cancelled (with *stats, if given, counting the
  // work done). Checked before the precomputations and before each tile.
  const std::atomic<bool>* cancel = nullptr;
};

// The casters' image is RgbaFloatImage (image.hpp): composited colour (premultiplied:
// Σ (1 − A)·α'·c) and accumulated opacity A per pixel, rows top to bottom.
// Over a background colour: C + (1 − A)·background, to 8 bits.
Rgb8Image to_picture(const RgbaFloatImage& img, std::array<float, 3> background = {0, 0, 0});
// Root-mean-square difference of the composited RGB over a background (for quality checks).
double rmse(const RgbaFloatImage& a, const RgbaFloatImage& b, std::array<float, 3> background = {0, 0, 0});

struct RenderStats {
  std::size_t rays = 0;          // rays that hit the data's bounds
  std::size_t samples = 0;       // TF lookups
  std::size_t skipped = 0;       // macro-cells (grids) skipped as empty
  std::size_t reentries = 0;     // meshes: rays re-entering through further boundary faces
  std::size_t degenerate = 0;    // meshes: degenerate tets stepped over
  double seconds = 0;
};

// A ray caster over one dataset step: grids and tetrahedral meshes alike (make_renderer in
// scene.hpp picks one). A designer keeps one per dataset and re-renders on every TF edit;
// render() leaves the renderer unchanged.
class Renderer {
 public:
  virtual ~Renderer() = default;
  // Throws volsig::Error for bad options or a table over a channel the renderer lacks,
  // volsig::Cancelled when options.cancel is set.
  virtual RgbaFloatImage render(const tf::Table& table, const RenderOptions& options,
                       RenderStats* stats = nullptr) const = 0;
  virtual std::array<double, 6> bounds() const = 0;  // xmin, xmax, ymin, ymax, zmin, zmax
  virtual double reference_length() const = 0;       // the unit of RenderOptions::step
  virtual const SampleChannels& channels() const = 0;
  virtual bool grid() const = 0;                      // false: a tetrahedral mesh
};

// A box of a larger grid, for a distributed render (dist::render): a rank holds only its
// blocks' boxes and renders each as a piece of the whole grid's image. The piece's rays,
// sample positions and bounds are the whole render's, and it composites only the samples
// whose midpoint lies on the ray's span through its own cells, so that its image composited
// front to back with the others' gives the whole grid's image up to the compositing's
// rounding (docs/DISTRIBUTED.md).
struct GridPiece {
  GridGeometry whole;                       // the whole grid
  Index3 box_lo{0, 0, 0};                   // the box's first node in the whole grid
  Index3 own_lo{0, 0, 0}, own_hi{0, 0, 0};  // its own cells: index coordinates [own_lo, own_hi]
};

// Trilinear sampling of the channels on a regular grid (axis-aligned or rotated by the
// direction matrix). Construction precomputes the macro-cells (min/max of every channel
// per 8³ block of cells).
class GridRenderer final : public Renderer {
 public:
  GridRenderer(const GridGeometry& grid, SampleChannels channels);
  // A piece: `box` is the channels' grid, the box of the whole grid from piece.box_lo. It
  // must hold one node around the own cells (where the whole grid has it): a sample on a
  // face may round across it.
  GridRenderer(const GridPiece& piece, const GridGeometry& box, SampleChannels channels);
  ~GridRenderer() override;
  GridRenderer(GridRenderer&&) noexcept;
  RgbaFloatImage render(const tf::Table& table, const RenderOptions& options,
               RenderStats* stats = nullptr) const override;
  double reference_length() const override;  // the smallest spacing
  std::array<double, 6> bounds() const override;
  const SampleChannels& channels() const override;
  bool grid() const override { return true; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Rays enter through boundary faces (a BVH over them), walk tet to tet through face
// adjacency with exact exit faces, interpolate the channels linearly inside each tet and
// integrate each segment in sub-steps no longer than `step`; rays leaving a non-convex or
// disconnected mesh re-enter through the next boundary face along the ray; degenerate or
// inverted tets are stepped over.
class MeshRenderer final : public Renderer {
 public:
  MeshRenderer(const TetMesh& mesh, SampleChannels channels);
  ~MeshRenderer() override;
  MeshRenderer(MeshRenderer&&) noexcept;
  RgbaFloatImage render(const tf::Table& table, const RenderOptions& options,
               RenderStats* stats = nullptr) const override;
  double reference_length() const override;  // the mean edge length
  std::array<double, 6> bounds() const override;
  const SampleChannels& channels() const override;
  bool grid() const override { return false; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace volsig::render
