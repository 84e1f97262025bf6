// SPDX-License-Identifier: MIT
// The registry's categories, gathered from the layers' own name tables and option structs
// (include/volsig/registry.hpp): a name comes from its layer's table, a default from a
// default-constructed option struct, a limit from the constant its validation uses. Only
// the category ids, their one-line summaries and the parameters' summaries are written
// here.
#include <deque>
#include <limits>
#include <string>

#include "volsig/derivatives.hpp"
#include "volsig/error.hpp"
#include "volsig/histogram.hpp"
#include "volsig/neighbours.hpp"
#include "volsig/registry.hpp"
#include "volsig/smoothing.hpp"
#include "volsig/statistics.hpp"
#include "volsig/tf.hpp"
#include "volsig/tf/auto_boundary.hpp"
#include "volsig/tf/paraview.hpp"
#include "volsig/tf/presets.hpp"

namespace volsig::registry {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using Type = Parameter::Type;

// One default, one set of limits, for the grid and the mesh Gaussian (METHODS.md §3 gives
// the same numbers in samples and in mean edge lengths); if they ever part, the registry
// needs a parameter per data kind.
constexpr deriv::GridSmoothing kGridSmoothing{};
constexpr deriv::MeshSmoothing kMeshSmoothing{};
static_assert(kGridSmoothing.sigma == kMeshSmoothing.sigma_edges &&
                  kGridSmoothing.cutoff == kMeshSmoothing.cutoff_edges &&
                  kGridSmoothing.levels == kMeshSmoothing.levels,
              "the registry documents one Gaussian default for grids and meshes");

// The registry and the text it made (summaries that quote a default), which the
// string_views of the categories point into.
struct Registry {
  Registry();
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;

  std::deque<std::string> text;  // a deque: growing it moves no string
  std::vector<tf::PresetInfo> presets = tf::presets();
  std::vector<Category> categories;

  std::string_view keep(std::string s) { return text.emplace_back(std::move(s)); }
};

std::string_view applies(bool grids, bool meshes) {
  if (grids && meshes) return "grids, meshes";
  return grids ? "grids" : meshes ? "meshes" : "";
}

Parameter number(std::string_view name, std::string_view summary, double value, double min,
                 double max, bool exclusive_min = false) {
  return {.name = name, .summary = summary, .type = Type::number, .default_value = value,
          .min = min, .max = max, .exclusive_min = exclusive_min};
}
Parameter integer(std::string_view name, std::string_view summary, double value, double min,
                  double max) {
  return {.name = name, .summary = summary, .type = Type::integer, .default_value = value,
          .min = min, .max = max};
}
Parameter required_text(std::string_view name, std::string_view summary) {
  return {.name = name, .summary = summary, .type = Type::text, .required = true};
}

void add_derivatives(Registry& r) {
  const stats::EstimatorOptions request;
  const std::string_view grid_default = deriv::gradient_name(deriv::GridDerivativeOptions{}.gradient);
  const std::string_view mesh_default = deriv::gradient_name(deriv::MeshDerivativeOptions{}.gradient);
  const Parameter neighbourhood{.name = "neighbourhood",
                                .summary = "the samples each fit uses",
                                .type = Type::choice,
                                .default_text = deriv::neighbourhood_name(request.neighbourhood),
                                .choices_of = "neighbourhood"};

  Category gradient{.id = "gradient",
                    .summary = r.keep("estimators of grad f (METHODS.md §2); default " +
                                      std::string(grid_default) + " on grids, " +
                                      std::string(mesh_default) + " on meshes")};
  for (const deriv::GradientInfo& g : deriv::gradient_registry()) {
    Entry e{.name = g.name, .summary = g.summary, .applies_to = applies(g.for_grids, !g.for_grids)};
    if (!g.for_grids) e.parameters.push_back(neighbourhood);
    gradient.entries.push_back(std::move(e));
  }
  r.categories.push_back(std::move(gradient));

  Category second{.id = "second-derivative",
                  .summary = r.keep("estimators of f'', the second derivative along grad f "
                                    "(METHODS.md §2); default " +
                                    std::string(deriv::second_derivative_name(request.second)) +
                                    "; " +
                                    std::string(deriv::second_derivative_name(
                                        deriv::SecondDerivative::none)) +
                                    " skips f''")};
  for (const deriv::SecondDerivativeInfo& s : deriv::second_derivative_registry())
    second.entries.push_back(
        {.name = s.name, .summary = s.summary, .applies_to = applies(s.for_grids, s.for_meshes)});
  r.categories.push_back(std::move(second));

  Category neighbourhoods{
      .id = "neighbourhood",
      .summary = r.keep("the neighbours of a mesh sample, built once for the mesh estimators and "
                        "smoothing (METHODS.md §2); default " +
                        std::string(deriv::neighbourhood_name(request.neighbourhood)))};
  for (const deriv::NeighbourhoodInfo& n : deriv::neighbourhood_registry()) {
    Entry e{.name = n.name, .summary = n.summary, .applies_to = "meshes"};
    if (n.id == deriv::NeighbourhoodKind::knn)
      e.parameters.push_back(integer("k", "neighbours per sample", static_cast<double>(request.k),
                                     static_cast<double>(stats::kMinNeighbours),
                                     static_cast<double>(stats::kMaxNeighbours)));
    neighbourhoods.entries.push_back(std::move(e));
  }
  r.categories.push_back(std::move(neighbourhoods));

  Category smoothing{
      .id = "smoothing",
      .summary = r.keep("filters applied before the derivatives, `levels` times (METHODS.md §3); "
                        "the pipeline smooths with " +
                        std::string(deriv::smoothing_name(kGridSmoothing.kernel)) +
                        ", and only when asked to")};
  const Parameter levels =
      integer("levels", "times the filter is applied", kGridSmoothing.levels, 0, stats::kMaxSmoothLevels);
  for (const deriv::SmoothingInfo& s : deriv::smoothing_registry()) {
    Entry e{.name = s.name, .summary = s.summary, .applies_to = applies(true, s.for_meshes)};
    if (s.id == deriv::GridKernel::gaussian) {
      e.parameters.push_back(number("sigma",
                                    "standard deviation: samples (grids) or mean edge lengths (meshes)",
                                    kGridSmoothing.sigma, 0, kInf, true));
      e.parameters.push_back(number("cutoff",
                                    "radius beyond which weights are 0: samples (grids) or mean "
                                    "edge lengths (meshes)",
                                    kGridSmoothing.cutoff, 0, deriv::kMaxGridCutoff));
    }
    e.parameters.push_back(levels);
    smoothing.entries.push_back(std::move(e));
  }
  r.categories.push_back(std::move(smoothing));

  Category outliers{.id = "outlier-filter",
                    .summary = "filters that drop samples from the histograms, never from the data "
                               "(METHODS.md §4); off unless asked for"};
  for (const hist::OutlierFilterInfo& f : hist::outlier_filter_registry())
    outliers.entries.push_back(
        {.name = f.name,
         .summary = f.summary,
         .applies_to = applies(true, true),
         .parameters = {number("n", "standard deviations", hist::kDefaultOutlierSigmas, 0, kInf, true)}});
  r.categories.push_back(std::move(outliers));
}

void add_transfer_functions(Registry& r) {
  const tf::Member member;
  Category ops{.id = "ensemble-operator",
               .summary = r.keep("how an ensemble member combines with the members before it, "
                                 "after both are weighted; every result is clamped to [0, 1] "
                                 "(METHODS.md §7); default " +
                                 std::string(tf::operator_name(member.op)))};
  for (const tf::OperatorInfo& o : tf::operator_registry())
    ops.entries.push_back(
        {.name = o.name,
         .summary = o.summary,
         .parameters = {number("weight", "the member's colour and opacity are multiplied by it",
                               member.weight, 0, kInf)}});
  r.categories.push_back(std::move(ops));

  Category curves{.id = "transition-curve",
                  .summary = r.keep("the weight w = curve(s) of the next key between two key "
                                    "frames (METHODS.md §7); default " +
                                    std::string(tf::curve_kind_name(tf::TransitionCurve{}.kind)))};
  for (const tf::CurveKindInfo& c : tf::curve_kind_registry()) {
    Entry e{.name = c.name, .summary = c.summary};
    if (c.id == tf::TransitionCurve::Kind::monotone)
      e.parameters.push_back(required_text(
          "points", "control points X:Y,... from 0:0 to 1:1, x increasing, y non-decreasing"));
    curves.entries.push_back(std::move(e));
  }
  r.categories.push_back(std::move(curves));

  const tf::Widget widget;
  Category shapes{.id = "widget-shape",
                  .summary = r.keep("2D/3D TF widgets; overlaps combine by max opacity "
                                    "(METHODS.md §7); default " +
                                    std::string(tf::widget_shape_name(widget.shape)))};
  for (const tf::WidgetShapeInfo& s : tf::widget_shape_registry()) {
    Entry e{.name = s.name, .summary = s.summary};
    e.parameters.push_back(number("opacity", "peak opacity", widget.colour.a, 0, 1));
    if (s.id != tf::WidgetShape::gaussian)
      e.parameters.push_back(number("softness",
                                    "fraction of the radius over which the opacity falls to 0 "
                                    "at the edge",
                                    widget.softness, 0, 1));
    shapes.entries.push_back(std::move(e));
  }
  r.categories.push_back(std::move(shapes));

  Category ranges{.id = "range-map",
                  .summary = r.keep("the map y = f(x) of the value normalised to [0, 1] before "
                                    "the TF lookup (METHODS.md §7); default " +
                                    std::string(tf::range_map_kind_name(tf::RangeMap{}.kind)))};
  for (const tf::RangeMapKindInfo& k : tf::range_map_kind_registry()) {
    Entry e{.name = k.name, .summary = k.summary};
    if (k.id == tf::RangeMap::Kind::piecewise)
      e.parameters.push_back(required_text(
          "points", "X:Y,... on [0, 1] from x = 0 to x = 1, x increasing, y non-decreasing"));
    ranges.entries.push_back(std::move(e));
  }
  r.categories.push_back(std::move(ranges));

  const tf::Emphasis emphasis;
  Category emphases{
      .id = "boundary-emphasis",
      .summary = r.keep("the opacity b(p) over the distance p to a boundary, in units of sigma, "
                        "of the automatic boundary TF (Kindlmann & Durkin; METHODS.md §7); "
                        "default " +
                        std::string(tf::emphasis_registry()[static_cast<std::size_t>(emphasis.kind)].name))};
  for (const tf::EmphasisInfo& k : tf::emphasis_registry())
    emphases.entries.push_back(
        {.name = k.name,
         .summary = k.summary,
         .parameters = {number("width", "w, in units of sigma", emphasis.width, 0, kInf, true),
                        number("offset", "o, in units of sigma (> 0: the high-value side)",
                               emphasis.offset, -kInf, kInf),
                        number("peak", "opacity at the top", emphasis.peak, 0, 1, true)}});
  r.categories.push_back(std::move(emphases));

  Category colours{.id = "colour-map",
                   .summary = "built-in colour maps: they replace a 1D TF's colour points, "
                              "spanning the value axis"};
  Category presets{.id = "preset",
                   .summary = "built-in opacity presets for CT, in Hounsfield units, with "
                              "their own colours"};
  for (const tf::PresetInfo& p : r.presets)
    (p.kind == "colour" ? colours : presets).entries.push_back({.name = p.name, .summary = p.description});
  r.categories.push_back(std::move(colours));
  r.categories.push_back(std::move(presets));
}

Registry::Registry() {
  add_derivatives(*this);
  add_transfer_functions(*this);
}

const Registry& the_registry() {
  static const Registry r;
  return r;
}

}  // namespace

const std::vector<Category>& categories() { return the_registry().categories; }

const Category& category(std::string_view id) {
  for (const Category& c : categories())
    if (c.id == id) return c;
  std::string known;
  for (const Category& c : categories()) known += (known.empty() ? "" : ", ") + std::string(c.id);
  throw Error("", "registry/" + std::string(id),
              "unknown method category (known: " + known + ")");
}

std::string names(std::string_view category_id, std::string_view separator) {
  std::string out;
  for (const Entry& e : category(category_id).entries) {
    if (!out.empty()) out += separator;
    out += e.name;
  }
  return out;
}

std::string choice_list(std::string_view category_id) {
  const auto& entries = category(category_id).entries;
  std::string out;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (i > 0) out += i + 1 == entries.size() ? " or " : ", ";
    out += entries[i].name;
  }
  return out;
}

}  // namespace volsig::registry
