// SPDX-License-Identifier: MIT
// TFs from detected arcs: a triangle widget per boundary, in an ensemble (docs/ARCS.md).
#include "volsig/tf/arcs_tf.hpp"

#include <algorithm>
#include <string>

#include "volsig/error.hpp"

namespace volsig::tf {

namespace {

// Okabe & Ito, "Color Universal Design" (2008), without its black.
constexpr Rgba kPalette[] = {{0.902, 0.624, 0.000, 1}, {0.337, 0.706, 0.914, 1}, {0.000, 0.620, 0.451, 1},
                             {0.941, 0.894, 0.259, 1}, {0.000, 0.447, 0.698, 1}, {0.835, 0.369, 0.000, 1},
                             {0.800, 0.475, 0.655, 1}};

}  // namespace

Document tf_from_arcs(const hist::Histogram& h, std::span<const arcs::Arc> found, double opacity) {
  if (h.axes.size() != 2 || h.axes[0].quantity != Quantity::value || h.axes[1].quantity != Quantity::gradmag)
    throw Error("", "histogram", "TFs from arcs need the value × gradmag histogram the arcs were found in");
  if (found.empty())
    throw Error("", "arcs", "no boundary was found in the histogram, so there is no TF to make from it");
  if (!(opacity > 0 && opacity <= 1)) throw Error("", "opacity", "expected an opacity in (0, 1]");
  Document doc;
  doc.name = "boundaries found in the histogram (volsig arcs)";
  Space space;
  space.id = "value-gradmag";
  for (const hist::Axis& a : h.axes) space.axes.push_back({a.quantity, a.min, a.max, a.bins});
  doc.spaces.push_back(space);
  Ensemble all;
  all.id = "arcs";
  all.space = space.id;
  all.name = "every boundary";
  for (std::size_t i = 0; i < found.size(); ++i) {
    const arcs::BoundaryCurve& c = found[i].curve;
    double top = 0;
    for (const auto& [v, g] : arcs::curve_points(c)) top = std::max(top, g);
    Widget w;
    w.shape = WidgetShape::triangle;
    w.centre = {0.5 * (c.v1 + c.v2), 0, 0};
    w.half = {0.25 * (c.v2 - c.v1), 1.15 * top, 1};  // the unused third axis: 1, as validate() asks
    Rgba colour = kPalette[i % std::size(kPalette)];
    colour.a = static_cast<float>(opacity);
    w.colour = colour;
    w.softness = 0.5;
    TransferFunction tf;
    tf.id = "arc-" + std::to_string(i + 1);
    tf.space = space.id;
    tf.name = std::string(arcs::model_name(c.model)) + " from " + std::to_string(c.v1) + " to " + std::to_string(c.v2);
    tf.body = WidgetSet{{w}};
    doc.tfs.push_back(tf);
    all.members.push_back({tf.id, 1.0, Operator::max});
  }
  doc.ensembles.push_back(all);
  doc.output = all.id;
  validate(doc);
  return doc;
}

}  // namespace volsig::tf
