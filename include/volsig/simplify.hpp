// SPDX-License-Identifier: MIT
#pragma once
// Histogram-preserving simplification of tetrahedral meshes (METHODS.md §11,
// docs/SIMPLIFY.md): half-edge collapses that keep every tet valid (no inversion, no new
// tet below a quality bound), the boundary surface within a distance of the original, and
// the samples of the selected histogram features in them, so that the value × |∇f|
// histogram of the simplified mesh shows what the original's did.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "volsig/arcs.hpp"
#include "volsig/derivatives.hpp"
#include "volsig/geometry.hpp"
#include "volsig/histogram.hpp"
#include "volsig/tf/model.hpp"

namespace volsig::simplify {

// The selected features: the samples (f, |∇f|) a zone holds. An empty zone selects nothing
// (the simplification then keeps the whole histogram close, with no feature held back).
struct FeatureZone {
  std::function<bool(double value, double gradmag)> contains;
  std::string description;  // for reports: "box ...", "TF opacity > ...", "arcs ..."
  bool empty() const { return !contains; }
};
// The box [v0, v1] × [g0, g1] of the value × |∇f| histogram (data units).
FeatureZone box_zone(double v0, double v1, double g0, double g1);
// Where a TF document's output is more opaque than `min_opacity`: its space must be over
// value or value × |∇f| (the range map applied, so in data units); outside the space's
// ranges nothing is in the zone. Throws volsig::Error (field "space") otherwise.
FeatureZone tf_zone(const tf::Document& doc, double min_opacity = 0);
// The detected arcs' widgets (tf_from_arcs over the value × |∇f| histogram): the default
// zone. Throws volsig::Error (field "arcs") when `found` is empty.
FeatureZone arcs_zone(const hist::Histogram& value_gradmag, std::span<const arcs::Arc> found);

struct SimplifyOptions {
  double target = 0.2;                // fraction of the tets to keep, in (0, 1]
  double min_quality = 0.05;          // mean ratio of a new tet (or the star's worst, if lower)
  double surface_tolerance = 0.005;   // boundary distance, a fraction of the box diagonal
  double histogram_weight = 0.003;    // per coarse |∇f| bin a neighbour's sample moves
  double balance_weight = 1;          // for removing a sample from a bin short of its share
  double feature_weight = 0;          // the cost of removing a sample in the zone
  deriv::Gradient gradient = deriv::Gradient::knn_wls;  // fitted over each vertex's 1-ring
  int cost_bins = 64;                 // per axis of the coarse histogram the cost keeps
};

struct SimplifyResult {
  TetMesh mesh;                      // the kept vertices, renumbered, and their tets
  std::vector<float> values;         // f at the kept vertices
  std::vector<std::uint32_t> kept;   // the original index of each kept vertex
  std::vector<std::uint32_t> removed;  // original vertices no longer in the mesh
  std::size_t collapses = 0;
  bool reached_target = false;       // false: no valid collapse was left before it
  double min_quality_before = 0, min_quality_after = 0;  // mean ratio over the tets
  // Original vertices in the zone, and those of them the simplified mesh keeps and still
  // places in the zone (with its own 1-ring gradient).
  std::size_t feature_samples = 0, feature_samples_kept = 0;
  double seconds = 0;
};

// Simplifies `mesh` (values: f per point) towards options.target × its tets. Throws
// volsig::Error on a mesh without tets, a size mismatch or an option out of range.
SimplifyResult simplify_mesh(const TetMesh& mesh, std::span<const float> values, const FeatureZone& zone,
                             const SimplifyOptions& options);

// The mesh's per-vertex |∇f| as simplification measures it: the fit `gradient` over each
// vertex's 1-ring (points in no tet get 0).
std::vector<float> ring_gradient_magnitude(const TetMesh& mesh, std::span<const float> values,
                                           deriv::Gradient gradient);

// Mean ratio of a tet, 12·(3|V|)^(2/3) / Σ edge²: 1 for the regular tet, 0 when flat.
double mean_ratio(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

// Distances between two histograms over the same axes, each normalised to unit mass
// (counts in range only):
// - L1: Σ |a − b| over the bins, in [0, 2];
// - earth mover's distance with the L1 ground distance in units of each axis's range, on
//   the histograms summed into `coarse` bins per axis (exact, by min-cost flow on the bin
//   grid; docs/SIMPLIFY.md). A 2D histogram's EMD is at most 2.
double histogram_l1(const hist::Histogram& a, const hist::Histogram& b);
double histogram_emd(const hist::Histogram& a, const hist::Histogram& b, int coarse = 32);

// f's linear interpolant on `mesh` at each of `points`, against `exact` there: the error's
// maximum, mean and RMS over the points inside the mesh, and how many lie in no tet (left
// out of the error, as vtkProbeFilter leaves them out).
struct InterpolationError {
  double max = 0, mean = 0, rms = 0;
  std::size_t points = 0, outside = 0;
};
InterpolationError interpolation_error(const TetMesh& mesh, std::span<const float> values,
                                       std::span<const Vec3> points, std::span<const float> exact);

// What a simplification changed, measured the same way for any simplified mesh (ours or a
// peer's, whose vertices may have moved): the value × |∇f| histograms of both meshes (the
// 1-ring fit `gradient`) over the original's axes, kReportBins per axis, their L1 and EMD
// (kEmdBins), the samples in the zone on each, and the simplified interpolant's error at
// every original vertex that was in a tet.
inline constexpr int kReportBins = 64, kEmdBins = 32;
struct MeshComparison {
  hist::Histogram before, after;
  double l1 = 0, emd = 0;
  std::size_t feature_samples_before = 0, feature_samples_after = 0;
  InterpolationError at_original_points;
};
MeshComparison compare_meshes(const TetMesh& original, std::span<const float> original_values,
                              const TetMesh& simplified, std::span<const float> simplified_values,
                              const FeatureZone& zone, deriv::Gradient gradient);

}  // namespace volsig::simplify
