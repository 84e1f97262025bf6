// SPDX-License-Identifier: MIT
#pragma once
// The in-memory model of a TF document (METHODS.md §7, docs/TF_FORMAT.md): histogram
// spaces, TFs over them (1D curves, 2D/3D widgets, sampled tables), and the document that
// holds them with its ensembles (tf/ensemble.hpp), key-framed timeline (tf/timeline.hpp)
// and range map (tf/range_map.hpp). Every node is referred to by id, so the browser
// designer can edit one part at a time.
#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "volsig/quantity.hpp"
#include "volsig/tf/ensemble.hpp"
#include "volsig/tf/range_map.hpp"
#include "volsig/tf/rgba.hpp"
#include "volsig/tf/timeline.hpp"

namespace volsig::tf {

// What an axis of a TF space measures (volsig/quantity.hpp): value, gradmag, d2 or cov;
// no TF space is over time (validate() and the readers refuse it).
using volsig::Quantity;
using volsig::quantity_name;
using volsig::parse_quantity;

struct SpaceAxis {
  Quantity quantity = Quantity::value;
  double min = 0, max = 1;  // the range of the histogram the TF was designed on
  int bins = 256;           // that histogram's bins (reductions need counts at these bins)
  friend bool operator==(const SpaceAxis&, const SpaceAxis&) = default;
};

// A histogram space: 1–3 axes, the first is always value. The kinds: "value",
// "value-gradmag", "value-d2", "value-cov", "value-gradmag-d2".
struct Space {
  std::string id;
  std::vector<SpaceAxis> axes;
  int dims() const { return static_cast<int>(axes.size()); }
  std::string kind() const;  // the quantities joined by '-'
  friend bool operator==(const Space&, const Space&) = default;
};
// "value-gradmag" → {value, gradmag}; nullopt for anything but the five kinds above.
std::optional<std::vector<Quantity>> parse_space_kind(std::string_view kind);

// --- TFs --------------------------------------------------------------------------------

struct ColourPoint {
  double x = 0;
  float r = 0, g = 0, b = 0;
  friend bool operator==(const ColourPoint&, const ColourPoint&) = default;
};
struct OpacityPoint {
  double x = 0;
  float a = 0;
  friend bool operator==(const OpacityPoint&, const OpacityPoint&) = default;
};
// 1D TF over value: piecewise-linear colour and opacity, as two point lists (as ParaView
// keeps them), each sorted by x (equal x allowed: a step). Constant beyond the end points;
// an empty list gives 0 (colour black, opacity 0).
struct Curve1D {
  std::vector<ColourPoint> colour;
  std::vector<OpacityPoint> opacity;
  Rgba at(double v) const;
  friend bool operator==(const Curve1D&, const Curve1D&) = default;
};

enum class WidgetShape { triangle, rectangle, ellipse, gaussian };
const char* widget_shape_name(WidgetShape s);
std::optional<WidgetShape> parse_widget_shape(std::string_view name);
// The one table of shape names, in enum order (the registry, volsig/registry.hpp, and the
// document reader list from it); the operator, curve and range-map tables alike.
struct WidgetShapeInfo {
  WidgetShape id;
  const char* name;
  const char* summary;
};
std::span<const WidgetShapeInfo> widget_shape_registry();

// A 2D/3D widget in space coordinates (METHODS.md §7). colour.a is its peak opacity.
// - rectangle: centre ± half per axis.
// - ellipse: centre, radii = half.
// - gaussian: centre, standard deviations = half; opacity a·exp(−u²/2), u the normalised
//   radius; cut to 0 beyond u = 3. `softness` is not used.
// - triangle (Kniss et al.): apex at (centre[0], 0); it spans y ∈ [0, half[1]] and its
//   half-width grows linearly from 0 at the apex to half[0] at y = half[1]; centre[1] is
//   not used.
// In 3D spaces the third axis is centre[2] ± half[2] for every shape (an ellipsoid for
// ellipse and gaussian, an extrusion for rectangle and triangle).
// softness ∈ [0, 1]: the fraction of the half-width (normalised radius) over which the
// opacity falls linearly from a to 0 at the edge; 0 is a hard edge.
struct Widget {
  WidgetShape shape = WidgetShape::rectangle;
  std::array<double, 3> centre{0, 0, 0};
  std::array<double, 3> half{1, 1, 1};
  Rgba colour{1, 1, 1, 1};
  double softness = 0.5;
  // The widget's colour with its opacity at a point of a `dims`-dimensional space.
  Rgba at(const double* p, int dims) const;
  friend bool operator==(const Widget&, const Widget&) = default;
};
// Widgets over a 2D or 3D space. Overlaps combine by max opacity (METHODS.md decision);
// the colour is the opacity-weighted mean of the covering widgets' colours (docs/TF_FORMAT.md).
struct WidgetSet {
  std::vector<Widget> widgets;
  Rgba at(const double* p, int dims) const;
  friend bool operator==(const WidgetSet&, const WidgetSet&) = default;
};
// A TF given by samples at the bin centres of its space (axes[i].bins per axis, x fastest),
// multilinear between them, constant beyond: what the automatic boundary TF produces in 2D.
struct SampledTF {
  std::vector<Rgba> values;
  friend bool operator==(const SampledTF&, const SampledTF&) = default;
};

struct TransferFunction {
  std::string id;
  std::string space;  // a Space id; Curve1D needs a 1D space, WidgetSet a 2D/3D one
  std::string name;   // for people; may be empty
  std::variant<Curve1D, WidgetSet, SampledTF> body;
  friend bool operator==(const TransferFunction&, const TransferFunction&) = default;
};

// --- the document ----------------------------------------------------------------------------

inline constexpr const char* kTimelineId = "timeline";

struct Document {
  std::vector<Space> spaces;
  std::vector<TransferFunction> tfs;
  std::vector<Ensemble> ensembles;
  std::optional<Timeline> timeline;
  std::optional<RangeMap> range_map;  // applies to every lookup (keys may override)
  std::string output;  // the node bake/plot/export use by default: a TF or ensemble id, or
                       // "timeline"
  std::string name;    // for people

  const Space* find_space(std::string_view id) const;
  const TransferFunction* find_tf(std::string_view id) const;
  const Ensemble* find_ensemble(std::string_view id) const;
  // The space id of a node (TF, ensemble or "timeline"); throws volsig::Error if unknown.
  const Space& space_of(std::string_view node) const;
  friend bool operator==(const Document&, const Document&) = default;
};

// Checks everything a document must satisfy (ids unique and resolved, spaces well formed,
// points sorted, colours and opacities in [0, 1], weights ≥ 0, no ensemble cycles, member
// spaces compatible (extrusion or reduction), timeline sorted, range maps and curves
// valid). Throws volsig::Error whose field is the JSON path of the problem, as in
// "ensembles[0].members[2].weight" with message "must be ≥ 0".
void validate(const Document& doc);

}  // namespace volsig::tf
