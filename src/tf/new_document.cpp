// SPDX-License-Identifier: MIT
// A starting TF for a space (tf new): what a ParaView or Slicer user sees first — a grey
// ramp in 1D, one widget in the middle of the data in 2D/3D — ready to be edited.
#include "volsig/error.hpp"
#include "volsig/tf/compose.hpp"
#include "volsig/tf/presets.hpp"

namespace volsig::tf {

Document new_document(const Space& space, const std::vector<std::string>& presets) {
  if (space.axes.empty()) throw Error("", "tf/new/space", "a space needs at least one axis");
  Document doc;
  doc.spaces.push_back(space);
  TransferFunction t{.id = "tf", .space = space.id, .name = "", .body = Curve1D{}};
  const SpaceAxis& x = space.axes[0];
  if (space.dims() == 1) {
    Curve1D c;
    c.colour = {{x.min, 0, 0, 0}, {x.max, 1, 1, 1}};
    c.opacity = {{x.min, 0}, {x.max, 1}};
    for (const std::string& p : presets) apply_preset(c, p, x.min, x.max);
    t.body = std::move(c);
  } else {
    if (!presets.empty())
      throw Error("", "tf/new/presets", "presets are 1D colour maps and opacity curves; this space is " +
                                      space.kind());
    const SpaceAxis& y = space.axes[1];
    Widget w;
    w.colour = {1.0f, 0.85f, 0.6f, 0.8f};
    w.softness = 0.5;
    w.centre[0] = 0.5 * (x.min + x.max);
    w.half[0] = 0.1 * (x.max - x.min);
    if (y.quantity == Quantity::gradmag && y.min >= 0) {
      // Kniss et al.'s triangle: apex at |∇f| = 0, widening up to the top of the axis. A
      // boundary's arc peaks in the middle of its value range (METHODS.md §9), near the
      // top of an automatic |∇f| axis: a lower triangle passes under it and shows nothing.
      w.shape = WidgetShape::triangle;
      w.centre[1] = 0;
      w.half[1] = y.max;
    } else {
      w.shape = WidgetShape::rectangle;
      w.centre[1] = 0.5 * (y.min + y.max);
      w.half[1] = 0.25 * (y.max - y.min);
    }
    if (space.dims() == 3) {
      const SpaceAxis& z = space.axes[2];
      w.centre[2] = 0.5 * (z.min + z.max);
      w.half[2] = 0.5 * (z.max - z.min);
    }
    t.body = WidgetSet{{w}};
  }
  doc.tfs.push_back(std::move(t));
  doc.output = "tf";
  doc.name = "new " + space.kind() + " TF";
  validate(doc);
  return doc;
}

}  // namespace volsig::tf
