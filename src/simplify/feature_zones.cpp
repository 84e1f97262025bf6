// SPDX-License-Identifier: MIT
// Feature zones from a TF document (its baked output's opacity) and from detected arcs
// (the widgets tf_from_arcs draws over them).
#include <memory>

#include "volsig/error.hpp"
#include "volsig/simplify.hpp"
#include "volsig/tf/arcs_tf.hpp"
#include "volsig/tf/bake.hpp"

namespace volsig::simplify {

FeatureZone tf_zone(const tf::Document& doc, double min_opacity) {
  auto table = std::make_shared<tf::Table>(tf::bake(doc, {}));
  const auto& axes = table->axes;
  const bool over_value = !axes.empty() && axes[0].quantity == Quantity::value;
  if (!over_value || axes.size() > 2 || (axes.size() == 2 && axes[1].quantity != Quantity::gradmag))
    throw Error("", "space", "a feature zone needs a TF over value or value × |∇f|");
  FeatureZone z;
  const bool two = axes.size() == 2;
  z.contains = [table, two, min_opacity](double v, double g) {
    const auto& a = table->axes;
    if (!(v >= a[0].min && v <= a[0].max)) return false;
    if (two && !(g >= a[1].min && g <= a[1].max)) return false;
    return table->lookup(v, two ? g : 0.0).a > min_opacity;
  };
  z.description = "TF opacity > " + std::to_string(min_opacity);
  return z;
}

FeatureZone arcs_zone(const hist::Histogram& value_gradmag, std::span<const arcs::Arc> found) {
  FeatureZone z = tf_zone(tf::tf_from_arcs(value_gradmag, found));
  z.description = std::to_string(found.size()) + (found.size() == 1 ? " arc" : " arcs") + " (their TF widgets)";
  return z;
}

}  // namespace volsig::simplify
