// SPDX-License-Identifier: MIT
#pragma once
// Transfer functions (METHODS.md §7, docs/TF_FORMAT.md): the in-memory model of a TF
// document and its baking into RGBA lookup tables. A document holds histogram spaces,
// TFs over them (1D curves, 2D/3D widgets, sampled tables), ensembles, a key-framed
// timeline and a range map; every node is referred to by id, so the browser designer can
// edit one part at a time. JSON, undo/redo: tf_document.hpp. Pictures: tf_picture.hpp.
#include <array>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "volsig/histogram.hpp"

namespace volsig::tf {

// Colour in [0, 1] (not premultiplied) and opacity in [0, 1].
struct Rgba {
  float r = 0, g = 0, b = 0, a = 0;
  friend bool operator==(const Rgba&, const Rgba&) = default;
};

// What an axis of a TF space measures: the histogram measures a TF can live over.
enum class Quantity { value, gradmag, d2, cov };
const char* quantity_name(Quantity q);  // "value", "gradmag", "d2", "cov"
std::optional<Quantity> parse_quantity(std::string_view name);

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
// document reader list from it); the operator, curve and range-map tables below alike.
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

// --- ensembles ----------------------------------------------------------------------------

// METHODS.md §7. Each input is first multiplied (colour and opacity) by its weight; then
// entry by entry: add: C1+C2, α1+α2; and: max C, min α; xor: fuzzy x⊕y = max(min(x,1−y),
// min(1−x,y)) per channel and α; subtract: C1−C2, α1−α2; max: max C, max α; multiply:
// C1·C2, α1·α2. Every result is clamped to [0, 1].
enum class Operator { add, and_, xor_, subtract, max, multiply };
const char* operator_name(Operator op);  // "add", "and", "xor", "subtract", "max", "multiply"
std::optional<Operator> parse_operator(std::string_view name);
struct OperatorInfo {
  Operator id;
  const char* name;
  const char* summary;
};
std::span<const OperatorInfo> operator_registry();
Rgba combine(Operator op, Rgba a, Rgba b);  // both already weighted; result clamped
Rgba weighted(Rgba c, double w);             // colour and opacity × w (not clamped)

struct Member {
  std::string ref;      // a TF or ensemble id
  double weight = 1;    // ≥ 0
  Operator op = Operator::add;  // how it combines with the members before it (ignored on
                                // the first member, which starts the result)
  friend bool operator==(const Member&, const Member&) = default;
};
// Members left to right over one space. A member over fewer axes is extruded (replicated
// along the missing axes); one over more axes is reduced with the histogram counts of its
// own space (METHODS.md §7), so baking it needs that histogram.
struct Ensemble {
  std::string id, space, name;
  std::vector<Member> members;
  friend bool operator==(const Ensemble&, const Ensemble&) = default;
};

// --- range maps and key-frames -------------------------------------------------------------

// METHODS.md §7: before lookup, the scalar normalised over the value axis, x ∈ [0, 1],
// becomes y = f(x). piecewise: monotone piecewise-linear through points from x = 0 to
// x = 1 (x strictly increasing, y non-decreasing, all in [0, 1]); equalize: the same, with
// the points the CDF of a value histogram at its bin edges. identity: y = x.
struct RangeMap {
  enum class Kind { identity, piecewise, equalize } kind = Kind::identity;
  std::vector<std::pair<double, double>> points;
  double apply(double x) const;  // x clamped to [0, 1]
  // Throws volsig::Error with field "points[i]" (prefixed by `path`) naming the problem.
  void validate(const std::string& path = "range_map") const;
  friend bool operator==(const RangeMap&, const RangeMap&) = default;
};
std::optional<RangeMap::Kind> parse_range_map_kind(std::string_view name);
const char* range_map_kind_name(RangeMap::Kind k);  // "identity", "piecewise", "equalize"
struct RangeMapKindInfo {
  RangeMap::Kind id;
  const char* name;
  const char* summary;
};
std::span<const RangeMapKindInfo> range_map_kind_registry();
// Equalisation from a 1D histogram (or the value axis of a 2D/3D one, summed): f(x) is the
// fraction of the samples at or below x, linear inside each bin.
RangeMap equalize(const hist::Histogram& h);
// (1 − w)·f_a + w·f_b, as a piecewise map through the union of both break points (a
// convex combination of monotone maps is monotone).
RangeMap blend(const RangeMap& a, const RangeMap& b, double w);

// The curve w = curve(s) between two keys (METHODS.md §7): linear; ease-in-out (the cubic
// Hermite with zero end slopes, 3s² − 2s³); hold (0 until s = 1); monotone: a monotone
// piecewise cubic (Fritsch–Carlson, as scipy's PchipInterpolator) through control points
// from (0, 0) to (1, 1), x strictly increasing, y non-decreasing.
struct TransitionCurve {
  enum class Kind { linear, ease_in_out, hold, monotone } kind = Kind::linear;
  std::vector<std::pair<double, double>> points;  // monotone only
  double operator()(double s) const;              // s clamped to [0, 1]
  void validate(const std::string& path = "curve") const;
  friend bool operator==(const TransitionCurve&, const TransitionCurve&) = default;
};
std::optional<TransitionCurve::Kind> parse_curve_kind(std::string_view name);
const char* curve_kind_name(TransitionCurve::Kind k);  // "linear", "ease-in-out", "hold", "monotone"
struct CurveKindInfo {
  TransitionCurve::Kind id;
  const char* name;
  const char* summary;
};
std::span<const CurveKindInfo> curve_kind_registry();

struct Key {
  double time = 0;
  std::string ref;                     // a TF or ensemble id
  std::optional<RangeMap> range_map;   // key-framed range map (else the document's)
  friend bool operator==(const Key&, const Key&) = default;
};
// Keys sorted by strictly increasing time; curves[i] runs from keys[i] to keys[i+1].
// Before the first key the first key's table holds, after the last the last one's.
struct Timeline {
  std::string space;
  std::vector<Key> keys;
  std::vector<TransitionCurve> curves;  // keys.size() − 1
  friend bool operator==(const Timeline&, const Timeline&) = default;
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

// --- baking ------------------------------------------------------------------------------------

// An RGBA float table over 1–3 axes: entry i of an axis (min, max, n) is centred at
// min + (i + ½)(max − min)/n, like a histogram bin (so reductions line up with counts).
struct Table {
  std::vector<SpaceAxis> axes;  // bins = table entries per axis
  std::vector<Rgba> rgba;       // x fastest
  int size(int axis) const { return axis < static_cast<int>(axes.size()) ? axes[axis].bins : 1; }
  const Rgba& at(int i, int j = 0, int k = 0) const;
  Rgba& at(int i, int j = 0, int k = 0);
  // Multilinear between entry centres, clamped at the ends (coordinates in data units).
  Rgba lookup(double x, double y = 0, double z = 0) const;
};
// A zero table; throws volsig::Error when a size is < 1 or the table would exceed 2^28
// entries.
Table make_table(std::vector<SpaceAxis> axes);

struct BakeRequest {
  std::string node;              // empty: document.output
  std::vector<int> size;         // entries per axis of the node's space; empty: its bins
  std::optional<double> time;    // for the timeline (default: the first key's time)
  // Histogram counts per space id, for members that must be reduced. Each must have the
  // space's axes (quantity order, bins, ranges); otherwise volsig::Error.
  std::map<std::string, hist::Histogram> histograms;
  bool apply_range_map = true;   // compose the range map, so the table is over raw values
};
Table bake(const Document& doc, const BakeRequest& request);

// The spaces whose histograms baking `node` needs (reductions), in document order.
std::vector<std::string> reduction_spaces(const Document& doc, std::string_view node);

}  // namespace volsig::tf
