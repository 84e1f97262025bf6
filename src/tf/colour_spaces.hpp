// SPDX-License-Identifier: MIT
#pragma once
// Colour spaces and the interpolations of vtkColorTransferFunction and
// vtkPiecewiseFunction, so that ParaView presets (paraview_preset.cpp) and the cool-warm
// preset (presets.cpp) become the piecewise-linear RGB/opacity points of a Curve1D
// (METHODS.md §7: a 1D TF is piecewise linear). Private to src/tf/ (tests include it).
#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "volsig/tf/model.hpp"

namespace volsig::tf::colour {

using Triple = std::array<double, 3>;

// sRGB in [0, 1] ↔ CIELAB (D65 white, 2° observer), with the constants and the gamut clip
// of vtkMath::RGBToLab / LabToRGB (out-of-gamut results are scaled down by their largest
// channel, then negatives set to 0).
Triple rgb_to_lab(const Triple& rgb);
Triple lab_to_rgb(const Triple& lab);
// RGB ↔ HSV, all in [0, 1] (hue 0 = red), as vtkMath::RGBToHSV / HSVToRGB.
Triple rgb_to_hsv(const Triple& rgb);
Triple hsv_to_rgb(const Triple& hsv);

// The interpolation between two colour nodes (vtkColorTransferFunction's ColorSpace).
// hsv_wrap takes the shorter way round the hue circle (HSVWrap on); step holds the colour
// of the right node over (x_i, x_{i+1}], as VTK does.
enum class Space { rgb, hsv, hsv_wrap, lab, diverging, step };
// ParaView's preset names: "RGB", "HSV", "Lab", "CIELAB" (taken as Lab), "Diverging",
// "Step"; nullopt for anything else ("Lab/CIEDE2000" included: not supported).
std::optional<Space> parse_space(std::string_view name);

// The colour at s ∈ [0, 1] between c1 and c2 (midpoint 0.5, sharpness 0, the only values
// ParaView presets carry for colour nodes). Not for Space::step.
Triple interpolate(Space space, const Triple& c1, const Triple& c2, double s);

// How far (max channel difference) the linear interpolation of the densified points may be
// from the exact curve, at the sub-interval midpoints where it is checked.
inline constexpr double kDensifyTolerance = 2.5e-4;

// Colour nodes interpolated in `space` → RGB points whose piecewise-linear interpolation
// follows the same curve: each interval is bisected (at least 16 sub-intervals, at most
// 1024) until the midpoint error is ≤ tolerance; step becomes pairs of points at equal x.
// Nodes must be sorted by x (equal x allowed).
std::vector<ColourPoint> to_rgb_points(const std::vector<ColourPoint>& nodes, Space space,
                                       double tolerance = kDensifyTolerance);

// An opacity node of vtkPiecewiseFunction: the midpoint and sharpness shape the segment
// from this node to the next one.
struct OpacityNode {
  double x = 0, y = 0, midpoint = 0.5, sharpness = 0;
};
// vtkPiecewiseFunction's value at s ∈ [0, 1] between nodes a and b (a's midpoint and
// sharpness): midpoint remap, then linear (sharpness < 0.01), a step at the midpoint
// (sharpness > 0.99) or a Hermite curve with slope (1 − sharpness)(y_b − y_a), clamped
// to [min y, max y].
double piecewise_value(const OpacityNode& a, const OpacityNode& b, double s);
// Nodes → piecewise-linear opacity points; segments with midpoint 0.5 and sharpness 0 are
// kept as they are (they are linear), others are densified as in to_rgb_points, and a
// sharpness > 0.99 becomes a step (two points at equal x).
std::vector<OpacityPoint> to_linear_points(const std::vector<OpacityNode>& nodes,
                                           double tolerance = kDensifyTolerance);

}  // namespace volsig::tf::colour
