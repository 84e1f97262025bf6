// SPDX-License-Identifier: MIT
// 2D/3D TF widgets (METHODS.md §7; geometry in include/volsig/tf/model.hpp). Each shape gives
// a normalised radius u (1 on its edge); the opacity is the peak opacity times a falloff
// of u. Overlapping widgets combine by max opacity (METHODS.md decision), the colour is
// the opacity-weighted mean of the covering widgets (docs/TF_FORMAT.md).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "volsig/tf/model.hpp"

namespace volsig::tf {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kGaussianCut = 3.0;  // standard deviations: beyond, the gaussian is 0

// |d| / half, guarding a zero half-width (validation forbids it; a point then lies on
// the widget only where d = 0).
double ratio(double d, double half) {
  if (half > 0) return std::abs(d) / half;
  return d == 0 ? 0.0 : kInf;
}

constexpr WidgetShapeInfo kShapes[] = {
    {WidgetShape::triangle, "triangle",
     "Kniss et al.'s triangle: apex at (centre x, 0), half-width growing to half x at y = half y"},
    {WidgetShape::rectangle, "rectangle", "centre +- half per axis"},
    {WidgetShape::ellipse, "ellipse", "an ellipse (ellipsoid in 3D) about centre, radii = half"},
    {WidgetShape::gaussian, "gaussian",
     "opacity a exp(-u^2/2), standard deviations = half, cut to 0 beyond u = 3"},
};
static_assert(std::size(kShapes) == static_cast<std::size_t>(WidgetShape::gaussian) + 1,
              "one row per WidgetShape");
constexpr bool in_enum_order() {
  for (std::size_t i = 0; i < std::size(kShapes); ++i)
    if (static_cast<std::size_t>(kShapes[i].id) != i) return false;
  return true;
}
static_assert(in_enum_order(), "widget_shape_name indexes kShapes by enumerator");

}  // namespace

std::span<const WidgetShapeInfo> widget_shape_registry() { return kShapes; }

const char* widget_shape_name(WidgetShape s) { return kShapes[static_cast<int>(s)].name; }

std::optional<WidgetShape> parse_widget_shape(std::string_view name) {
  for (const WidgetShapeInfo& w : kShapes)
    if (name == w.name) return w.id;
  return std::nullopt;
}

Rgba Widget::at(const double* p, int dims) const {
  const int n = std::clamp(dims, 1, 3);
  double u = 0;
  switch (shape) {
    case WidgetShape::rectangle:
      for (int i = 0; i < n; ++i) u = std::max(u, ratio(p[i] - centre[i], half[i]));
      break;
    case WidgetShape::triangle: {
      // Kniss et al.: apex at (centre[0], 0), opening upwards to half[0] at y = half[1].
      // Only the x distance (over the half-width at this height) and, in 3D, the z
      // distance are normalised; y just has to lie in [0, half[1]].
      const double y = n > 1 ? p[1] : 0.0;
      if (y < 0 || y > half[1]) return Rgba{colour.r, colour.g, colour.b, 0};
      const double width = half[1] > 0 ? half[0] * y / half[1] : 0.0;
      u = ratio(p[0] - centre[0], width);
      if (n > 2) u = std::max(u, ratio(p[2] - centre[2], half[2]));
      break;
    }
    case WidgetShape::ellipse:
    case WidgetShape::gaussian: {
      double s = 0;
      for (int i = 0; i < n; ++i) {
        const double r = ratio(p[i] - centre[i], half[i]);
        s += r * r;
      }
      u = std::sqrt(s);
      break;
    }
  }
  double falloff = 0;
  if (shape == WidgetShape::gaussian) {
    falloff = u > kGaussianCut ? 0.0 : std::exp(-0.5 * u * u);
  } else if (softness <= 0) {
    falloff = u <= 1 ? 1.0 : 0.0;  // hard edge
  } else if (u <= 1 - softness) {
    falloff = 1;
  } else if (u < 1) {
    falloff = (1 - u) / softness;  // linear ramp over the last `softness` of the radius
  }
  return Rgba{colour.r, colour.g, colour.b, static_cast<float>(colour.a * falloff)};
}

Rgba WidgetSet::at(const double* p, int dims) const {
  double sum_a = 0, r = 0, g = 0, b = 0;
  float max_a = 0;
  for (const Widget& w : widgets) {
    const Rgba c = w.at(p, dims);
    if (c.a <= 0) continue;
    max_a = std::max(max_a, c.a);
    sum_a += c.a;
    r += static_cast<double>(c.a) * c.r;
    g += static_cast<double>(c.a) * c.g;
    b += static_cast<double>(c.a) * c.b;
  }
  if (sum_a <= 0) return Rgba{};
  return Rgba{static_cast<float>(r / sum_a), static_cast<float>(g / sum_a),
              static_cast<float>(b / sum_a), max_a};
}

}  // namespace volsig::tf
