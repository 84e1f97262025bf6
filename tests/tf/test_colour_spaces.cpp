// SPDX-License-Identifier: MIT
// Colour spaces and node interpolations against VTK itself (Debian's python3-vtk9):
// vtkMath's conversions, vtkColorTransferFunction in each colour space and
// vtkPiecewiseFunction with midpoints and sharpness.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_support.hpp"
#include "tf/colour_spaces.hpp"
#include "volsig/tf.hpp"

namespace volsig::tf {
namespace {

using colour::Space;
using colour::Triple;

std::vector<double> parse_numbers(const std::string& text) {
  std::istringstream in(text);
  std::vector<double> v;
  for (double d; in >> d;) v.push_back(d);
  return v;
}
std::string join_numbers(const std::vector<double>& v) {
  std::ostringstream out;
  out.precision(17);
  for (double d : v) out << d << ' ';
  return out.str();
}
// Runs `script` on Debian's python3 with `data` on stdin (too long for an argument) and
// returns the whitespace-separated numbers it prints.
std::vector<double> python_numbers(const std::string& script, const std::vector<std::string>& args,
                                   const std::string& data) {
  std::vector<std::string> argv{"/usr/bin/python3", "-c", script};
  argv.insert(argv.end(), args.begin(), args.end());
  const test::RunResult r = test::run(argv, data);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return parse_numbers(r.out);
}

// Every colour with channels in a small set: greys, primaries, mixes, near-black (the
// linear segment of sRGB) and near-white.
std::vector<Triple> colour_set() {
  const double levels[] = {0.0, 0.02, 0.25, 0.5, 0.75, 1.0};
  std::vector<Triple> out;
  for (double r : levels)
    for (double g : levels)
      for (double b : levels) out.push_back({r, g, b});
  return out;
}
std::vector<double> flatten(const std::vector<Triple>& cs) {
  std::vector<double> v;
  for (const Triple& c : cs) v.insert(v.end(), c.begin(), c.end());
  return v;
}

constexpr const char* kVtkMath = R"(
import sys, vtk
fn = getattr(vtk.vtkMath, sys.argv[1])
v = [float(t) for t in sys.stdin.read().split()]
out = []
for i in range(0, len(v), 3):
    r = [0.0, 0.0, 0.0]
    fn((v[i], v[i + 1], v[i + 2]), r)
    out.extend(r)
print(' '.join(repr(x) for x in out))
)";

void expect_matches_vtk(const char* vtk_name, Triple (*ours)(const Triple&),
                        const std::vector<Triple>& inputs, double tolerance) {
  const std::vector<double> want = python_numbers(kVtkMath, {vtk_name}, join_numbers(flatten(inputs)));
  ASSERT_EQ(want.size(), 3 * inputs.size());
  double worst = 0;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const Triple got = ours(inputs[i]);
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(got[c] - want[3 * i + c]));
  }
  EXPECT_LE(worst, tolerance) << vtk_name;
}

TEST(ColourSpaces, RgbLabHsvConversionsMatchVtkMath) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  const std::vector<Triple> rgb = colour_set();
  expect_matches_vtk("RGBToLab", colour::rgb_to_lab, rgb, 1e-9);
  expect_matches_vtk("RGBToHSV", colour::rgb_to_hsv, rgb, 1e-12);
  // Lab inputs, in gamut and out of it (VTK's clip), and HSV inputs on every sextant.
  std::vector<Triple> lab, hsv;
  for (double L : {0.0, 5.0, 30.0, 60.0, 88.0, 100.0})
    for (double a : {-100.0, -20.0, 0.0, 35.0, 90.0})
      for (double b : {-110.0, -10.0, 0.0, 50.0, 100.0}) lab.push_back({L, a, b});
  for (double h = 0; h <= 1.0; h += 1.0 / 24)
    for (double s : {0.0, 0.4, 1.0})
      for (double v : {0.0, 0.6, 1.0}) hsv.push_back({h, s, v});
  expect_matches_vtk("LabToRGB", colour::lab_to_rgb, lab, 1e-9);
  expect_matches_vtk("HSVToRGB", colour::hsv_to_rgb, hsv, 1e-12);
}

TEST(ColourSpaces, LabRoundTripRecoversRgb) {
  // VTK's matrices are rounded to 4 digits, so RGB → Lab → RGB is close, not exact: about
  // 2e-5 in linear light, × 12.92 in sRGB's linear segment near black.
  for (const Triple& c : colour_set()) {
    const Triple back = colour::lab_to_rgb(colour::rgb_to_lab(c));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], c[k], 4e-4);
  }
}

// vtkColorTransferFunction in a colour space, evaluated at xs.
constexpr const char* kVtkColour = R"(
import sys, vtk
f = vtk.vtkColorTransferFunction()
getattr(f, 'SetColorSpaceTo' + sys.argv[1])()
f.SetHSVWrap(int(sys.argv[2]))
n = [float(t) for t in sys.argv[3].split()]
for i in range(0, len(n), 4):
    f.AddRGBPoint(n[i], n[i + 1], n[i + 2], n[i + 3])
out = []
for x in sys.stdin.read().split():
    out.extend(f.GetColor(float(x)))
print(' '.join(repr(v) for v in out))
)";

// Nodes that exercise every branch of the diverging interpolation: saturated ends of
// distinct hues (white inserted), saturated → grey (hue adjusted), a purple hue (spun the
// other way), equal hues, and black.
std::vector<ColourPoint> test_nodes() {
  return {{0.0, 0.2314f, 0.2980f, 0.7529f}, {0.3, 0.8650f, 0.8650f, 0.8650f},
          {0.6, 0.7059f, 0.0157f, 0.1490f}, {1.0, 0.1f, 0.8f, 0.2f},
          {1.4, 0.55f, 0.1f, 0.9f},         {1.8, 1.0f, 1.0f, 1.0f},
          {2.1, 1.0f, 0.9f, 0.0f},          {2.5, 0.9f, 0.6f, 0.0f},
          {2.8, 0.0f, 0.0f, 0.0f}};
}

struct VtkSpace {
  Space ours;
  const char* vtk;
  int wrap;
};

TEST(ColourSpaces, InterpolationAndDensificationMatchVtkColorTransferFunction) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  const std::vector<ColourPoint> nodes = test_nodes();
  std::vector<double> flat;
  for (const ColourPoint& p : nodes) flat.insert(flat.end(), {p.x, p.r, p.g, p.b});
  // Off the nodes (a step's value exactly at a node is a matter of convention), and past
  // both ends (constant).
  std::vector<double> xs;
  for (int i = 0; i < 3100; ++i) xs.push_back(-0.15 + i * 0.001 + 0.00037);
  for (const VtkSpace& s : {VtkSpace{Space::lab, "Lab", 0}, VtkSpace{Space::diverging, "Diverging", 0},
                            VtkSpace{Space::hsv, "HSV", 0}, VtkSpace{Space::hsv_wrap, "HSV", 1},
                            VtkSpace{Space::step, "Step", 0}, VtkSpace{Space::rgb, "RGB", 0}}) {
    const std::vector<double> want = python_numbers(
        kVtkColour, {s.vtk, std::to_string(s.wrap), join_numbers(flat)}, join_numbers(xs));
    ASSERT_EQ(want.size(), 3 * xs.size()) << s.vtk;
    Curve1D dense;
    dense.colour = colour::to_rgb_points(nodes, s.ours);
    double worst_dense = 0, worst_exact = 0;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      const Rgba got = dense.at(xs[i]);
      const double g[3] = {got.r, got.g, got.b};
      for (int c = 0; c < 3; ++c) worst_dense = std::max(worst_dense, std::abs(g[c] - want[3 * i + c]));
      // The exact interpolation between the two surrounding nodes.
      const auto k = std::upper_bound(nodes.begin(), nodes.end(), xs[i],
                                      [](double x, const ColourPoint& p) { return x < p.x; });
      if (s.ours == Space::step || k == nodes.begin() || k == nodes.end()) continue;
      const ColourPoint &p = *(k - 1), &q = *k;
      const Triple e = colour::interpolate(s.ours, {p.r, p.g, p.b}, {q.r, q.g, q.b},
                                           (xs[i] - p.x) / (q.x - p.x));
      for (int c = 0; c < 3; ++c) worst_exact = std::max(worst_exact, std::abs(e[c] - want[3 * i + c]));
    }
    // Exact: double arithmetic against double (the nodes are floats on both sides).
    EXPECT_LE(worst_exact, 1e-6) << s.vtk << " wrap " << s.wrap;
    // Densified: the bisection tolerance (2.5e-4 at midpoints) plus float storage.
    EXPECT_LE(worst_dense, 1e-3) << s.vtk << " wrap " << s.wrap;
    if (s.ours == Space::rgb) {
      EXPECT_EQ(dense.colour, nodes);
    }
  }
}

constexpr const char* kVtkOpacity = R"(
import sys, vtk
f = vtk.vtkPiecewiseFunction()
n = [float(t) for t in sys.argv[1].split()]
for i in range(0, len(n), 4):
    f.AddPoint(n[i], n[i + 1], n[i + 2], n[i + 3])
print(' '.join(repr(f.GetValue(float(x))) for x in sys.stdin.read().split()))
)";

TEST(ColourSpaces, OpacityMidpointSharpnessMatchesVtkPiecewiseFunction) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  // Segments: linear; midpoint shifted (two linear pieces); moderate and high sharpness;
  // a step (sharpness 1); decreasing values; midpoints at the extremes.
  const std::vector<colour::OpacityNode> nodes = {
      {0.0, 0.0, 0.5, 0.0},  {1.0, 0.8, 0.2, 0.0},  {2.0, 0.1, 0.5, 0.3},
      {3.0, 0.9, 0.7, 0.75}, {4.0, 0.2, 0.5, 1.0},  {5.0, 1.0, 0.0, 0.5},
      {6.0, 0.3, 1.0, 0.9},  {7.0, 0.6, 0.35, 0.05}, {8.0, 0.0, 0.5, 0.0}};
  std::vector<double> flat, xs;
  for (const auto& n : nodes) flat.insert(flat.end(), {n.x, n.y, n.midpoint, n.sharpness});
  for (int i = 0; i < 8600; ++i) xs.push_back(-0.3 + i * 0.001 + 0.00021);
  const std::vector<double> want = python_numbers(kVtkOpacity, {join_numbers(flat)}, join_numbers(xs));
  ASSERT_EQ(want.size(), xs.size());
  Curve1D dense;
  dense.opacity = colour::to_linear_points(nodes);
  double worst_dense = 0, worst_exact = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    worst_dense = std::max(worst_dense, std::abs(dense.at(xs[i]).a - want[i]));
    const double x = xs[i];
    if (x <= nodes.front().x || x >= nodes.back().x) continue;
    const std::size_t k = static_cast<std::size_t>(std::floor(x));  // nodes at 0, 1, …, 8
    const double e = colour::piecewise_value(nodes[k], nodes[k + 1], x - nodes[k].x);
    worst_exact = std::max(worst_exact, std::abs(e - want[i]));
  }
  EXPECT_LE(worst_exact, 1e-9);
  EXPECT_LE(worst_dense, 1e-3);
  // The linear segments stay as they are: the first segment adds no point.
  EXPECT_EQ(dense.opacity[0].x, 0.0);
  EXPECT_EQ(dense.opacity[1].x, 1.0);
}

TEST(ColourSpaces, ParseSpaceNames) {
  EXPECT_EQ(colour::parse_space("Lab"), Space::lab);
  EXPECT_EQ(colour::parse_space("CIELAB"), Space::lab);
  EXPECT_EQ(colour::parse_space("Diverging"), Space::diverging);
  EXPECT_EQ(colour::parse_space("Step"), Space::step);
  EXPECT_FALSE(colour::parse_space("Lab/CIEDE2000"));
  EXPECT_FALSE(colour::parse_space("rgb"));
}

}  // namespace
}  // namespace volsig::tf
