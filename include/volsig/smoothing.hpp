// SPDX-License-Identifier: MIT
#pragma once
// Smoothing before histogramming (METHODS.md §3). "Level N" = the filter applied N times.
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "volsig/geometry.hpp"
#include "volsig/neighbours.hpp"

namespace volsig::deriv {

// Separable Gaussian on a grid. σ and the cut-off radius are in samples (per axis, so
// anisotropic spacing is respected by the caller's choice); defaults from METHODS.md §3:
// inflection point (σ) at 2 samples, cut-off at 3 samples. Borders: clamp to edge.
// `kernel = small3` is the 3×3×3 binomial (1 2 1)/4 per axis, the other filter of §3.
enum class GridKernel { gaussian, small3 };
// The widest Gaussian cut-off on grids, in samples: a wider one belongs in a
// frequency-domain filter.
inline constexpr double kMaxGridCutoff = 64;
// The one table of smoothing-kernel names ("gaussian", "small3"), in enum order; the mesh
// smoothing below is the Gaussian, so `for_meshes` is true for it alone.
struct SmoothingInfo {
  GridKernel id;
  std::string_view name;
  bool for_meshes;
  std::string_view summary;
};
std::span<const SmoothingInfo> smoothing_registry();
std::optional<GridKernel> parse_smoothing(std::string_view name);
std::string_view smoothing_name(GridKernel kernel);

struct GridSmoothing {
  GridKernel kernel = GridKernel::gaussian;
  double sigma = 2.0;   // samples
  double cutoff = 3.0;  // samples
  int levels = 1;
};
std::vector<float> smooth_grid(const GridGeometry& grid, std::span<const float> values,
                               const GridSmoothing& options);

// Gaussian-weighted average over each sample's neighbours (and itself) with σ and cut-off
// in multiples of the mesh's mean edge length (METHODS.md §3: 2 and 3).
struct MeshSmoothing {
  double sigma_edges = 2.0;
  double cutoff_edges = 3.0;
  int levels = 1;
};
std::vector<float> smooth_mesh(const TetMesh& mesh, std::span<const float> values,
                               const Neighbours& neighbours, double mean_edge,
                               const MeshSmoothing& options);

}  // namespace volsig::deriv
