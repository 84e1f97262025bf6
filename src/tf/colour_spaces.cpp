// SPDX-License-Identifier: MIT
// Colour-space conversions and the node interpolations of vtkColorTransferFunction and
// vtkPiecewiseFunction, reimplemented from their published algorithms (VTK's vtkMath,
// Moreland 2009 "Diverging Color Maps for Scientific Visualization"), so that presets
// interpolated in Lab, HSV or Msh become piecewise-linear RGB points (METHODS.md §7).
#include "colour_spaces.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <stdexcept>

namespace volsig::tf::colour {

namespace {

constexpr double kPi = std::numbers::pi;

// VTK's D65 reference white (its rounded values, so results match VTK's).
constexpr Triple kWhite{0.9505, 1.000, 1.089};
// CIE's linear segment of the Lab companding: below (6/29)³ the cube root is replaced by
// 7.787 t + 16/116.
constexpr double kLabEpsilon = 0.008856;
constexpr double kLabSlope = 7.787;

double srgb_to_linear(double c) {
  return c > 0.04045 ? std::pow((c + 0.055) / 1.055, 2.4) : c / 12.92;
}
double linear_to_srgb(double c) {
  return c > 0.0031308 ? 1.055 * std::pow(c, 1 / 2.4) - 0.055 : 12.92 * c;
}
double lab_forward(double t) {
  return t > kLabEpsilon ? std::cbrt(t) : kLabSlope * t + 16.0 / 116.0;
}
double lab_inverse(double f) {
  const double cube = f * f * f;
  return cube > kLabEpsilon ? cube : (f - 16.0 / 116.0) / kLabSlope;
}

Triple lerp(const Triple& a, const Triple& b, double s) {
  return {(1 - s) * a[0] + s * b[0], (1 - s) * a[1] + s * b[1], (1 - s) * a[2] + s * b[2]};
}

// Msh: CIELAB in polar form (magnitude, saturation angle from the L axis, hue angle).
Triple lab_to_msh(const Triple& lab) {
  const double m = std::sqrt(lab[0] * lab[0] + lab[1] * lab[1] + lab[2] * lab[2]);
  const double s = m > 0.001 ? std::acos(lab[0] / m) : 0.0;
  const double h = s > 0.001 ? std::atan2(lab[2], lab[1]) : 0.0;
  return {m, s, h};
}
Triple msh_to_lab(const Triple& msh) {
  return {msh[0] * std::cos(msh[1]), msh[0] * std::sin(msh[1]) * std::cos(msh[2]),
          msh[0] * std::sin(msh[1]) * std::sin(msh[2])};
}
// The smaller angle between two hues.
double angle_between(double a, double b) {
  double d = std::fmod(std::abs(a - b), 2 * kPi);
  return d > kPi ? 2 * kPi - d : d;
}
// Moreland's hue for an unsaturated end: spin the saturated end's hue so that the
// perceptual change along the map stays close to constant (away from 0, except purples).
double adjusted_hue(const Triple& saturated, double unsaturated_m) {
  if (saturated[0] >= unsaturated_m - 0.1) return saturated[2];
  const double spin = saturated[1] *
                      std::sqrt(unsaturated_m * unsaturated_m - saturated[0] * saturated[0]) /
                      (saturated[0] * std::sin(saturated[1]));
  return saturated[2] > -0.3 * kPi ? saturated[2] + spin : saturated[2] - spin;
}

// Thresholds of Moreland's method: a colour with saturation below 0.05 rad has no
// meaningful hue; hues further apart than 0.33π get a white (M ≥ 88) in the middle.
constexpr double kUnsaturated = 0.05;
constexpr double kDistinctHues = 0.33 * kPi;
constexpr double kMidMagnitude = 88.0;

Triple diverging(const Triple& c1, const Triple& c2, double s) {
  Triple m1 = lab_to_msh(rgb_to_lab(c1)), m2 = lab_to_msh(rgb_to_lab(c2));
  if (m1[1] > kUnsaturated && m2[1] > kUnsaturated &&
      angle_between(m1[2], m2[2]) > kDistinctHues) {
    const double mid = std::max({m1[0], m2[0], kMidMagnitude});
    if (s < 0.5) {
      m2 = {mid, 0, 0};
      s = 2 * s;
    } else {
      m1 = {mid, 0, 0};
      s = 2 * s - 1;
    }
  }
  if (m1[1] < kUnsaturated && m2[1] > kUnsaturated)
    m1[2] = adjusted_hue(m2, m1[0]);
  else if (m2[1] < kUnsaturated && m1[1] > kUnsaturated)
    m2[2] = adjusted_hue(m1, m2[0]);
  return lab_to_rgb(msh_to_lab(lerp(m1, m2, s)));
}

Triple hsv_interpolate(const Triple& c1, const Triple& c2, double s, bool wrap) {
  Triple h1 = rgb_to_hsv(c1), h2 = rgb_to_hsv(c2);
  if (wrap && std::abs(h1[0] - h2[0]) > 0.5) (h1[0] > h2[0] ? h1[0] : h2[0]) -= 1.0;
  Triple h = lerp(h1, h2, s);
  if (h[0] < 0) h[0] += 1.0;
  return hsv_to_rgb(h);
}

Triple clamp01(Triple c) {
  for (double& v : c) v = std::clamp(v, 0.0, 1.0);
  return c;
}

// Samples f on [0, 1] at s values such that linear interpolation between consecutive
// samples is within `tolerance` of f at every sub-interval midpoint (bisection). Each span
// between consecutive `breaks` (where f may have a kink: 0, the opacity midpoint, 1)
// starts as kMinPieces uniform pieces; no piece gets narrower than 1/kMaxPieces.
// Returns the s values, from 0 to 1.
constexpr int kMinPieces = 16;
constexpr int kMaxPieces = 1024;

template <class F, class V>
void bisect(const F& f, double a, double b, const V& fa, const V& fb, double tolerance,
            std::vector<double>& out) {
  const double m = 0.5 * (a + b);
  const V fm = f(m);
  double err = 0;
  for (std::size_t i = 0; i < fm.size(); ++i)
    err = std::max(err, std::abs(fm[i] - 0.5 * (fa[i] + fb[i])));
  if (err > tolerance && (b - a) > 1.0 / kMaxPieces) {
    bisect(f, a, m, fa, fm, tolerance, out);
    bisect(f, m, b, fm, fb, tolerance, out);
  } else {
    out.push_back(b);
  }
}

template <class F>
std::vector<double> adaptive_samples(const F& f, double tolerance,
                                     std::initializer_list<double> breaks = {0.0, 1.0}) {
  std::vector<double> s{0.0};
  for (auto lo = breaks.begin(), hi = lo + 1; hi != breaks.end(); ++lo, ++hi) {
    if (!(*hi > *lo)) continue;
    for (int i = 0; i < kMinPieces; ++i) {
      const double a = *lo + (*hi - *lo) * i / kMinPieces;
      const double b = i + 1 == kMinPieces ? *hi : *lo + (*hi - *lo) * (i + 1) / kMinPieces;
      bisect(f, a, b, f(a), f(b), tolerance, s);
    }
  }
  return s;
}

double at_fraction(double x1, double x2, double s) { return s >= 1 ? x2 : x1 + s * (x2 - x1); }

ColourPoint colour_point(double x, const Triple& c) {
  return {x, static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2])};
}
Triple triple(const ColourPoint& p) { return {p.r, p.g, p.b}; }

}  // namespace

Triple rgb_to_lab(const Triple& rgb) {
  const double r = srgb_to_linear(rgb[0]), g = srgb_to_linear(rgb[1]),
               b = srgb_to_linear(rgb[2]);
  // sRGB primaries → XYZ (VTK's 4-digit matrix).
  const double x = r * 0.4124 + g * 0.3576 + b * 0.1805;
  const double y = r * 0.2126 + g * 0.7152 + b * 0.0722;
  const double z = r * 0.0193 + g * 0.1192 + b * 0.9505;
  const double fx = lab_forward(x / kWhite[0]), fy = lab_forward(y / kWhite[1]),
               fz = lab_forward(z / kWhite[2]);
  return {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
}

Triple lab_to_rgb(const Triple& lab) {
  const double fy = (lab[0] + 16) / 116, fx = lab[1] / 500 + fy, fz = fy - lab[2] / 200;
  const double x = kWhite[0] * lab_inverse(fx), y = kWhite[1] * lab_inverse(fy),
               z = kWhite[2] * lab_inverse(fz);
  Triple rgb{linear_to_srgb(x * 3.2406 + y * -1.5372 + z * -0.4986),
             linear_to_srgb(x * -0.9689 + y * 1.8758 + z * 0.0415),
             linear_to_srgb(x * 0.0557 + y * -0.2040 + z * 1.0570)};
  // Out of gamut: VTK scales by the largest channel, then cuts negatives.
  const double top = std::max({rgb[0], rgb[1], rgb[2]});
  if (top > 1.0)
    for (double& c : rgb) c /= top;
  for (double& c : rgb) c = std::max(c, 0.0);
  return rgb;
}

Triple rgb_to_hsv(const Triple& rgb) {
  const double hi = std::max({rgb[0], rgb[1], rgb[2]});
  const double lo = std::min({rgb[0], rgb[1], rgb[2]});
  const double v = hi, s = hi > 0 ? (hi - lo) / hi : 0.0;
  if (s <= 0) return {0.0, s, v};
  const double d = hi - lo;
  double h = 0;
  if (rgb[0] == hi)
    h = (rgb[1] - rgb[2]) / (6 * d);
  else if (rgb[1] == hi)
    h = 1.0 / 3.0 + (rgb[2] - rgb[0]) / (6 * d);
  else
    h = 2.0 / 3.0 + (rgb[0] - rgb[1]) / (6 * d);
  if (h < 0) h += 1.0;
  return {h, s, v};
}

Triple hsv_to_rgb(const Triple& hsv) {
  const double h = hsv[0], s = hsv[1], v = hsv[2];
  // The fully saturated colour of hue h: one channel 1, one 0, one ramping (sextants of
  // the hue circle, each half-open at its lower end as in VTK).
  Triple c;
  if (h > 1.0 / 6 && h <= 1.0 / 3)
    c = {(1.0 / 3 - h) * 6, 1, 0};
  else if (h > 1.0 / 3 && h <= 0.5)
    c = {0, 1, (h - 1.0 / 3) * 6};
  else if (h > 0.5 && h <= 2.0 / 3)
    c = {0, (2.0 / 3 - h) * 6, 1};
  else if (h > 2.0 / 3 && h <= 5.0 / 6)
    c = {(h - 2.0 / 3) * 6, 0, 1};
  else if (h > 5.0 / 6 && h <= 1.0)
    c = {1, 0, (1.0 - h) * 6};
  else
    c = {1, h * 6, 0};
  for (double& x : c) x = (s * x + (1 - s)) * v;
  return c;
}

std::optional<Space> parse_space(std::string_view name) {
  if (name == "RGB") return Space::rgb;
  if (name == "HSV") return Space::hsv;
  if (name == "Lab" || name == "CIELAB") return Space::lab;
  if (name == "Diverging") return Space::diverging;
  if (name == "Step") return Space::step;
  return std::nullopt;
}

Triple interpolate(Space space, const Triple& c1, const Triple& c2, double s) {
  switch (space) {
    case Space::rgb: return lerp(c1, c2, s);
    case Space::hsv: return clamp01(hsv_interpolate(c1, c2, s, false));
    case Space::hsv_wrap: return clamp01(hsv_interpolate(c1, c2, s, true));
    case Space::lab: return lab_to_rgb(lerp(rgb_to_lab(c1), rgb_to_lab(c2), s));
    case Space::diverging: return diverging(c1, c2, s);
    case Space::step: break;
  }
  throw std::logic_error("colour::interpolate: no interpolation for Space::step");
}

std::vector<ColourPoint> to_rgb_points(const std::vector<ColourPoint>& nodes, Space space,
                                       double tolerance) {
  if (nodes.size() < 2 || space == Space::rgb) return nodes;
  std::vector<ColourPoint> out;
  if (space == Space::step) {
    // VTK holds the right node's colour over (x_i, x_{i+1}]: a jump at every node.
    out.push_back(nodes.front());
    for (std::size_t i = 1; i < nodes.size(); ++i) {
      out.push_back(colour_point(nodes[i - 1].x, triple(nodes[i])));
      out.push_back(nodes[i]);
    }
    return out;
  }
  for (std::size_t i = 0; i + 1 < nodes.size(); ++i) {
    const ColourPoint &p = nodes[i], &q = nodes[i + 1];
    const Triple c1 = triple(p), c2 = triple(q);
    if (p.x == q.x) {  // a jump: both colours, as they are
      if (i == 0) out.push_back(p);
      out.push_back(q);
      continue;
    }
    const auto f = [&](double s) { return interpolate(space, c1, c2, s); };
    const std::vector<double> s = adaptive_samples(f, tolerance);
    // The first sample of each interval is the last of the one before (same node).
    for (std::size_t k = (i == 0 ? 0 : 1); k < s.size(); ++k)
      out.push_back(colour_point(at_fraction(p.x, q.x, s[k]), f(s[k])));
  }
  return out;
}

double piecewise_value(const OpacityNode& a, const OpacityNode& b, double s) {
  // VTK keeps the midpoint away from 0 and 1 to avoid dividing by zero.
  const double mid = std::clamp(a.midpoint, 0.00001, 0.99999);
  s = s < mid ? 0.5 * s / mid : 0.5 + 0.5 * (s - mid) / (1 - mid);
  if (a.sharpness > 0.99) return s < 0.5 ? a.y : b.y;
  if (a.sharpness < 0.01) return (1 - s) * a.y + s * b.y;
  // Sharper: compress s towards the ends, then a Hermite curve with equal end slopes.
  const double power = 1 + 10 * a.sharpness;
  if (s < 0.5)
    s = 0.5 * std::pow(2 * s, power);
  else if (s > 0.5)
    s = 1 - 0.5 * std::pow(2 * (1 - s), power);
  const double ss = s * s, sss = ss * s;
  const double h1 = 2 * sss - 3 * ss + 1, h2 = -2 * sss + 3 * ss, h3 = sss - 2 * ss + s,
               h4 = sss - ss;
  const double t = (1 - a.sharpness) * (b.y - a.y);
  const double v = h1 * a.y + h2 * b.y + h3 * t + h4 * t;
  return std::clamp(v, std::min(a.y, b.y), std::max(a.y, b.y));
}

std::vector<OpacityPoint> to_linear_points(const std::vector<OpacityNode>& nodes,
                                           double tolerance) {
  std::vector<OpacityPoint> out;
  const auto push = [&](double x, double y) { out.push_back({x, static_cast<float>(y)}); };
  if (nodes.empty()) return out;
  push(nodes.front().x, nodes.front().y);
  for (std::size_t i = 0; i + 1 < nodes.size(); ++i) {
    const OpacityNode &a = nodes[i], &b = nodes[i + 1];
    const double mid = std::clamp(a.midpoint, 0.00001, 0.99999);
    const double xm = a.x + mid * (b.x - a.x);
    if (a.x == b.x || (a.midpoint == 0.5 && a.sharpness < 0.01)) {
      // linear as it is
    } else if (a.sharpness < 0.01) {
      push(xm, 0.5 * (a.y + b.y));  // two linear pieces meeting at the midpoint
    } else if (a.sharpness > 0.99) {
      push(xm, a.y);  // a step at the midpoint
      push(xm, b.y);
    } else {
      const auto f = [&](double s) { return std::array<double, 1>{piecewise_value(a, b, s)}; };
      const std::vector<double> s = adaptive_samples(f, tolerance, {0.0, mid, 1.0});
      for (std::size_t k = 1; k + 1 < s.size(); ++k) push(at_fraction(a.x, b.x, s[k]), f(s[k])[0]);
    }
    push(b.x, b.y);
  }
  return out;
}

}  // namespace volsig::tf::colour
