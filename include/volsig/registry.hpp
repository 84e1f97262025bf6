// SPDX-License-Identifier: MIT
#pragma once
// The one registry of every named method of volsig: derivative estimators, neighbourhoods,
// smoothing kernels, the outlier filter, ensemble operators, transition curves, widget
// shapes, range maps, boundary emphases, colour maps and presets. The CLI's --help and
// `volsig methods`, the server's /api/methods and docs/METHODS_REGISTRY.md all read it.
// The names and summaries are the layers' own tables (deriv::gradient_registry,
// tf::operator_registry, ...), the defaults are those of the layers' option structs; this
// layer only gathers them, so no name and no default is written twice.
#include <string>
#include <string_view>
#include <vector>

namespace volsig::registry {

struct Parameter {
  std::string_view name;     // "k", "weight", "softness", ...
  std::string_view summary;  // one line
  enum class Type { integer, number, boolean, choice, text } type = Type::number;
  // Numbers and integers: the default and the limits; max = +infinity: no upper limit,
  // min = −infinity: no lower limit. Booleans: default_value 0 or 1.
  double default_value = 0, min = 0, max = 0;
  bool exclusive_min = false;  // the value must exceed min (an open lower end)
  std::string_view default_text;  // choices and text
  std::string_view choices_of;    // Type::choice: the category whose names it takes
  bool required = false;          // no default: the caller must give a value
};

struct Entry {
  std::string_view name;        // "prewitt", "knn-wls", "and", "monotone", ...
  std::string_view summary;     // one line
  std::string_view applies_to;  // "grids", "meshes", "grids, meshes", "" (not data)
  std::vector<Parameter> parameters;
};

struct Category {
  // "gradient", "second-derivative", "neighbourhood", "smoothing", "outlier-filter",
  // "ensemble-operator", "transition-curve", "widget-shape", "range-map",
  // "boundary-emphasis", "colour-map", "preset"
  std::string_view id;
  std::string_view summary;  // what the methods are, where they are chosen, the default
  std::vector<Entry> entries;
};

// Built once, on first use; the order is that of the pipeline, then of the TF model.
const std::vector<Category>& categories();
// Throws volsig::Error(field "registry/<id>") for an unknown id.
const Category& category(std::string_view id);
// The entry names of a category joined by `separator` ("prewitt, sobel, ...").
std::string names(std::string_view category_id, std::string_view separator = ", ");
// The same, the last two joined by " or " ("knn, ring1 or ring2"): for help texts.
std::string choice_list(std::string_view category_id);

// How the docs and the CLI show a parameter: its type ("integer", "choice of
// neighbourhood"), its default ("32", "knn", "" when required) and its range ("[3, 1024]",
// "(0, ∞)"; "" for choices and text).
std::string type_text(const Parameter& p);
std::string default_text(const Parameter& p);
std::string range_text(const Parameter& p);

// {"categories":[{"id":..,"summary":..,"entries":[{"name":..,"summary":..,"applies_to":..,
//   "parameters":[{"name":..,"summary":..,"type":..,"required":..,"default":..}]}]}]};
// integer and number parameters add "min", "max" (null where there is no limit) and
// "exclusive_min", choices add "choices_of"; a required parameter's default is null.
std::string to_json();
// docs/METHODS_REGISTRY.md.
std::string to_markdown();

}  // namespace volsig::registry
