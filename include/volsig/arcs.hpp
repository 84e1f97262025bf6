// SPDX-License-Identifier: MIT
#pragma once
// Boundaries found in a value × |∇f| histogram (docs/ARCS.md). Under the blurred-step
// model (METHODS.md §9) a boundary between materials of values v₁ < v₂ draws an arc from
// (v₁, 0) to (v₂, 0) with its apex at ((v₁ + v₂)/2, (v₂ − v₁)/(σ√(2π))). detect_arcs finds
// arcs by Hough transforms over (v₁, v₂, height) voting from the histogram's log-counts,
// one per curve family, refines each peak by least-squares fits of its ridge, and names
// the boundary model the histogram supports best: the blurred step, a ramp (a linear
// transition: a flat-topped arc) or a one-sided edge (an exponential approach from a
// sharp side: a skewed arc).
#include <cstdint>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "volsig/histogram.hpp"

namespace volsig::arcs {

enum class BoundaryModel { blurred_step, ramp, one_sided };
// "blurred_step", "ramp", "one_sided".
std::string_view model_name(BoundaryModel m);

// One boundary's curve |∇f| = g(v) over the value axis: 0 outside (v₁, v₂).
// - blurred_step: f = v₁ + (v₂ − v₁)(1 + erf(x / (σ√2)))/2 across the boundary (x the
//   distance along the normal), so g = height · exp(−erfinv(2u − 1)²), u = (v − v₁)/(v₂ − v₁);
// - ramp: f linear over a width w, so g = height = (v₂ − v₁)/w;
// - one_sided: f = v₁ + (v₂ − v₁)(1 − e^{−x/λ}) for x ≥ 0, sharp at v₁, so
//   g = height · (1 − u), height = (v₂ − v₁)/λ; sharp_high mirrors it (g = height · u).
// A ramp or one-sided edge may be blurred as a derivative estimator sees it: its |∇f|
// convolved with a Gaussian of standard deviation `blur` (world units) while the values
// stay the samples' own, which rounds its corners (docs/ARCS.md); a blurred step's σ takes
// in any blur.
struct BoundaryCurve {
  BoundaryModel model = BoundaryModel::blurred_step;
  double v1 = 0, v2 = 1;
  // The unblurred curve's largest |∇f|, in the data's units per world unit.
  double height = 1;
  bool sharp_high = false;
  double blur = 0;

  double gradient_at(double v) const;
  // The model's own width in world units: σ (blurred step), w (ramp), λ (one-sided).
  double width() const;
  // The standard deviation of the unblurred |∇f| across the boundary, as a distribution
  // along the normal, in world units: σ, w/√12, λ. One number that compares the models.
  double sigma() const;
};

struct Arc {
  BoundaryCurve curve;
  // Of the histogram columns the curve crosses (and those just past an end where it ends
  // high), the fraction that support it: samples along the curve, over twice as dense as
  // one band-width above (docs/ARCS.md, "Detection", step 5).
  double confidence = 0;
  std::uint64_t samples = 0;  // samples in the bins along the curve
  // Weighted RMS of each model's ridge about its best fit, relative to the ridge's top,
  // indexed by BoundaryModel (NaN where the fit ran off or was not made). The arc's model
  // is the one whose curve the histogram supports best, then the smaller residual.
  double residual[3] = {0, 0, 0};
};

struct ArcOptions {
  int parameter_bins = 128;   // v₁, v₂ and height cells of the Hough accumulator, at most
  double min_confidence = 0.6;
  double min_width = 0.03;    // v₂ − v₁, as a fraction of the value axis
  int max_arcs = 12;
  bool fit_models = true;     // false: every arc is a blurred step
};

// Throws volsig::Error (field "histogram") unless `h` is 2D with a value x axis and a
// gradmag y axis. Arcs are sorted by confidence, highest first.
std::vector<Arc> detect_arcs(const hist::Histogram& h, const ArcOptions& options = {});

// A point of a boundary's ridge: the count-weighted mean |∇f| of one histogram column
// near the curve, and the column's weight (Σ log(1 + count)).
// A column whose band held nothing is `empty`: it says only that the curve is not above
// `floor` there (the band's lower edge), and counts against a curve only where it is.
struct RidgePoint {
  double v = 0, g = 0, weight = 0;
  double column_width = 0;  // the column's extent in value
  double floor = 0;
  bool empty = false;
};
// Least-squares fit of `model` to the ridge points, from `start` (Levenberg–Marquardt on
// v₁, v₂, the height and, for a ramp or a one-sided edge, the blur; the prediction of a
// column is the curve's mean over its width, so the ends move continuously). A one-sided
// edge is fitted sharp at either end and the blur from a low and a high start, the best
// kept, unless `from_start_only` (and `start` is of `model`): then from start's side and
// blur alone (a refinement). Returns the fitted curve and its weighted RMS residual
// relative to the ridge's largest |∇f|.
std::pair<BoundaryCurve, double> fit_boundary(std::span<const RidgePoint> ridge, BoundaryModel model,
                                              const BoundaryCurve& start, bool from_start_only = false);

// The curve as points (v, g) for drawing, `n` of them from v₁ to v₂.
std::vector<std::pair<double, double>> curve_points(const BoundaryCurve& c, int n = 200);

}  // namespace volsig::arcs
