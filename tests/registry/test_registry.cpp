// SPDX-License-Identifier: MIT
// The registry of named methods (include/volsig/registry.hpp): every name it lists is one
// its layer parses back to the same name, it lists every row of every layer table, names
// are unique, defaults lie within their limits, and the JSON carries all of it.
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "support/test_support.hpp"
#include "volsig/derivatives.hpp"
#include "volsig/error.hpp"
#include "volsig/histogram.hpp"
#include "volsig/neighbours.hpp"
#include "volsig/registry.hpp"
#include "volsig/smoothing.hpp"
#include "volsig/tf.hpp"
#include "volsig/tf/auto_boundary.hpp"
#include "volsig/tf/paraview.hpp"
#include "volsig/tf/presets.hpp"

namespace volsig {
namespace {

using registry::Category;
using registry::Entry;
using registry::Parameter;

// Name → the layer's parse function → the layer's name function: must give the name back.
// An empty optional: the layer did not parse it.
using RoundTrip = std::function<std::optional<std::string>(const std::string&)>;

template <typename Parse, typename Name>
RoundTrip round_trip(Parse parse, Name name) {
  return [parse, name](const std::string& s) -> std::optional<std::string> {
    const auto v = parse(s);
    if (!v) return std::nullopt;
    return std::string(name(*v));
  };
}

std::map<std::string, RoundTrip> round_trips() {
  std::map<std::string, RoundTrip> m;
  m["gradient"] = round_trip(deriv::parse_gradient, deriv::gradient_name);
  m["second-derivative"] = round_trip(deriv::parse_second_derivative, deriv::second_derivative_name);
  m["neighbourhood"] = round_trip(deriv::parse_neighbourhood, deriv::neighbourhood_name);
  m["smoothing"] = round_trip(deriv::parse_smoothing, deriv::smoothing_name);
  m["ensemble-operator"] = round_trip(tf::parse_operator, tf::operator_name);
  m["transition-curve"] = round_trip(tf::parse_curve_kind, tf::curve_kind_name);
  m["widget-shape"] = round_trip(tf::parse_widget_shape, tf::widget_shape_name);
  m["range-map"] = round_trip(tf::parse_range_map_kind, tf::range_map_kind_name);
  // The emphasis is parsed with its width ("tent:1"); its kind names the row.
  m["boundary-emphasis"] = [](const std::string& s) -> std::optional<std::string> {
    try {
      const tf::Emphasis e = tf::parse_emphasis(s + ":1");
      return std::string(tf::emphasis_registry()[static_cast<std::size_t>(e.kind)].name);
    } catch (const Error&) {
      return std::nullopt;
    }
  };
  // Presets have no enum: apply_preset takes the name or throws. A colour map replaces
  // the colour points only, an opacity preset the opacity points too.
  const auto preset = [](bool colour) {
    return [colour](const std::string& s) -> std::optional<std::string> {
      tf::Curve1D c{.colour = {}, .opacity = {{0.5, 0.25f}}};
      try {
        tf::apply_preset(c, s, 0, 1);
      } catch (const Error&) {
        return std::nullopt;
      }
      const bool opacity_kept = c.opacity.size() == 1 && c.opacity[0].a == 0.25f;
      if (c.colour.empty() || opacity_kept != colour) return std::nullopt;
      return s;
    };
  };
  m["colour-map"] = preset(true);
  m["preset"] = preset(false);
  // One filter and no enum: the name is the table's.
  m["outlier-filter"] = [](const std::string& s) -> std::optional<std::string> {
    for (const auto& f : hist::outlier_filter_registry())
      if (f.name == s) return s;
    return std::nullopt;
  };
  return m;
}

TEST(Registry, EveryNameParsesBackToItself) {
  const auto checks = round_trips();
  for (const Category& c : registry::categories()) {
    const auto it = checks.find(std::string(c.id));
    ASSERT_NE(it, checks.end()) << "no parse check for category " << c.id;
    for (const Entry& e : c.entries) {
      const auto back = it->second(std::string(e.name));
      ASSERT_TRUE(back.has_value()) << c.id << ": '" << e.name << "' does not parse";
      EXPECT_EQ(*back, e.name) << c.id;
    }
    // And something that is not a name is refused.
    EXPECT_FALSE(it->second("no-such-method").has_value()) << c.id;
  }
  EXPECT_EQ(checks.size(), registry::categories().size());
}

// The names of a layer table, in its order.
template <typename Rows>
std::vector<std::string> table_names(const Rows& rows) {
  std::vector<std::string> out;
  for (const auto& r : rows) out.emplace_back(r.name);
  return out;
}

std::vector<std::string> registry_names(std::string_view id) {
  std::vector<std::string> out;
  for (const Entry& e : registry::category(id).entries) out.emplace_back(e.name);
  return out;
}

TEST(Registry, ListsEveryRowOfEveryLayerTable) {
  EXPECT_EQ(registry_names("gradient"), table_names(deriv::gradient_registry()));
  EXPECT_EQ(registry_names("second-derivative"), table_names(deriv::second_derivative_registry()));
  EXPECT_EQ(registry_names("neighbourhood"), table_names(deriv::neighbourhood_registry()));
  EXPECT_EQ(registry_names("smoothing"), table_names(deriv::smoothing_registry()));
  EXPECT_EQ(registry_names("outlier-filter"), table_names(hist::outlier_filter_registry()));
  EXPECT_EQ(registry_names("ensemble-operator"), table_names(tf::operator_registry()));
  EXPECT_EQ(registry_names("transition-curve"), table_names(tf::curve_kind_registry()));
  EXPECT_EQ(registry_names("widget-shape"), table_names(tf::widget_shape_registry()));
  EXPECT_EQ(registry_names("range-map"), table_names(tf::range_map_kind_registry()));
  EXPECT_EQ(registry_names("boundary-emphasis"), table_names(tf::emphasis_registry()));
  // Colour maps and presets split the one preset table between them.
  std::vector<std::string> both = registry_names("colour-map");
  for (const std::string& n : registry_names("preset")) both.push_back(n);
  EXPECT_EQ(both, table_names(tf::presets()));
  // The layers' tables follow their enums, and every enumerator has a row.
  EXPECT_EQ(registry::category("gradient").entries.size(),
            static_cast<std::size_t>(deriv::Gradient::knn_wls_dc) + 1);
  EXPECT_EQ(registry::category("ensemble-operator").entries.size(),
            static_cast<std::size_t>(tf::Operator::multiply) + 1);
}

TEST(Registry, NamesAreUniqueWithinACategoryAndIdsAreUnique) {
  std::set<std::string> ids;
  for (const Category& c : registry::categories()) {
    EXPECT_TRUE(ids.insert(std::string(c.id)).second) << "category " << c.id << " twice";
    EXPECT_FALSE(c.summary.empty()) << c.id;
    EXPECT_FALSE(c.entries.empty()) << c.id;
    std::set<std::string> names;
    for (const Entry& e : c.entries) {
      EXPECT_TRUE(names.insert(std::string(e.name)).second) << c.id << ": " << e.name << " twice";
      EXPECT_FALSE(e.summary.empty()) << c.id << "/" << e.name;
      std::set<std::string> params;
      for (const Parameter& p : e.parameters)
        EXPECT_TRUE(params.insert(std::string(p.name)).second) << e.name << "." << p.name;
    }
  }
}

TEST(Registry, DefaultsLieWithinTheirLimitsAndChoicesNameEntries) {
  int numeric = 0, choices = 0;
  for (const Category& c : registry::categories())
    for (const Entry& e : c.entries)
      for (const Parameter& p : e.parameters) {
        const std::string where = std::string(c.id) + "/" + std::string(e.name) + "." + std::string(p.name);
        EXPECT_FALSE(p.summary.empty()) << where;
        if (p.required) continue;
        switch (p.type) {
          case Parameter::Type::integer:
            EXPECT_EQ(p.default_value, std::floor(p.default_value)) << where;
            [[fallthrough]];
          case Parameter::Type::number:
            ++numeric;
            EXPECT_TRUE(std::isfinite(p.default_value)) << where;
            EXPECT_LE(p.min, p.max) << where;
            if (p.exclusive_min)
              EXPECT_GT(p.default_value, p.min) << where;
            else
              EXPECT_GE(p.default_value, p.min) << where;
            EXPECT_LE(p.default_value, p.max) << where;
            break;
          case Parameter::Type::boolean:
            EXPECT_TRUE(p.default_value == 0 || p.default_value == 1) << where;
            break;
          case Parameter::Type::choice: {
            ++choices;
            const auto& names = registry::category(p.choices_of).entries;
            EXPECT_TRUE(std::any_of(names.begin(), names.end(),
                                    [&](const Entry& n) { return n.name == p.default_text; }))
                << where << ": default '" << p.default_text << "' is no " << p.choices_of;
            break;
          }
          case Parameter::Type::text:
            break;
        }
      }
  EXPECT_GT(numeric, 5);
  EXPECT_GT(choices, 0);
}

// The defaults are the option structs' own (a changed struct default shows up here).
TEST(Registry, DefaultsAreTheOptionStructs) {
  const auto param = [](std::string_view cat, std::string_view entry, std::string_view name) {
    for (const Entry& e : registry::category(cat).entries)
      if (e.name == entry)
        for (const Parameter& p : e.parameters)
          if (p.name == name) return p;
    ADD_FAILURE() << cat << "/" << entry << "." << name << " is missing";
    return Parameter{};
  };
  EXPECT_EQ(param("smoothing", "gaussian", "sigma").default_value, deriv::GridSmoothing{}.sigma);
  EXPECT_EQ(param("smoothing", "gaussian", "cutoff").default_value, deriv::GridSmoothing{}.cutoff);
  EXPECT_EQ(param("smoothing", "gaussian", "cutoff").max, deriv::kMaxGridCutoff);
  EXPECT_EQ(param("widget-shape", "rectangle", "softness").default_value, tf::Widget{}.softness);
  EXPECT_EQ(param("boundary-emphasis", "tent", "width").default_value, tf::Emphasis{}.width);
  EXPECT_EQ(param("ensemble-operator", "xor", "weight").default_value, tf::Member{}.weight);
  EXPECT_EQ(param("gradient", "knn-wls", "neighbourhood").default_text,
            deriv::neighbourhood_name(deriv::NeighbourhoodKind::knn));
  // The gaussian widget has no softness (tf.hpp: not used).
  for (const Entry& e : registry::category("widget-shape").entries) {
    if (e.name != tf::widget_shape_name(tf::WidgetShape::gaussian)) continue;
    for (const Parameter& p : e.parameters) {
      EXPECT_NE(p.name, "softness");
    }
  }
}

TEST(Registry, UnknownCategoryThrowsNamingIt) {
  try {
    registry::category("no-such-category");
    FAIL() << "expected volsig::Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "registry/no-such-category");
    EXPECT_NE(std::string(e.what()).find("gradient"), std::string::npos) << e.what();
  }
  EXPECT_THROW(registry::names("nope"), Error);
}

TEST(Registry, NamesJoinsTheEntries) {
  EXPECT_EQ(registry::names("neighbourhood"), "knn, ring1, ring2");
  EXPECT_EQ(registry::names("neighbourhood", "|"), "knn|ring1|ring2");
  EXPECT_EQ(registry::choice_list("neighbourhood"), "knn, ring1 or ring2");
  EXPECT_EQ(registry::choice_list("outlier-filter"), "gradmag-sigma");
}

TEST(Registry, JsonParsesAndCarriesEveryCategoryEntryAndParameter) {
  const nlohmann::json j = nlohmann::json::parse(registry::to_json());
  const auto& cats = registry::categories();
  ASSERT_EQ(j.at("categories").size(), cats.size());
  for (std::size_t i = 0; i < cats.size(); ++i) {
    const auto& jc = j["categories"][i];
    EXPECT_EQ(jc.at("id"), std::string(cats[i].id));
    EXPECT_EQ(jc.at("summary"), std::string(cats[i].summary));
    ASSERT_EQ(jc.at("entries").size(), cats[i].entries.size()) << cats[i].id;
    for (std::size_t k = 0; k < cats[i].entries.size(); ++k) {
      const Entry& e = cats[i].entries[k];
      const auto& je = jc["entries"][k];
      EXPECT_EQ(je.at("name"), std::string(e.name));
      EXPECT_EQ(je.at("applies_to"), std::string(e.applies_to));
      ASSERT_EQ(je.at("parameters").size(), e.parameters.size());
      for (std::size_t m = 0; m < e.parameters.size(); ++m) {
        const Parameter& p = e.parameters[m];
        const auto& jp = je["parameters"][m];
        EXPECT_EQ(jp.at("name"), std::string(p.name));
        EXPECT_EQ(jp.at("required"), p.required);
        if (p.required) {
          EXPECT_TRUE(jp.at("default").is_null());
        } else if (p.type == Parameter::Type::number || p.type == Parameter::Type::integer) {
          EXPECT_EQ(jp.at("default").get<double>(), p.default_value) << p.name;
          EXPECT_EQ(jp.at("max").is_null(), std::isinf(p.max)) << p.name;
          if (p.type == Parameter::Type::integer) {
            EXPECT_TRUE(jp.at("default").is_number_integer()) << p.name;
          }
        } else if (p.type == Parameter::Type::choice) {
          EXPECT_EQ(jp.at("default"), std::string(p.default_text));
          EXPECT_EQ(jp.at("choices_of"), std::string(p.choices_of));
        }
      }
    }
  }
}

}  // namespace
}  // namespace volsig
