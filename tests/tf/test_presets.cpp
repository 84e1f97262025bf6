// SPDX-License-Identifier: MIT
// Built-in presets: the colour maps against matplotlib and ParaView/VTK, the CT presets
// against what Hounsfield units mean.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_support.hpp"
#include "tf/paraview_python.hpp"
#include "volsig/error.hpp"
#include "volsig/tf/paraview.hpp"
#include "volsig/tf/presets.hpp"

namespace volsig::tf {
namespace {

std::vector<double> parse_numbers(const std::string& text) {
  std::istringstream in(text);
  std::vector<double> v;
  for (double d; in >> d;) v.push_back(d);
  return v;
}

Curve1D preset(std::string_view name, double min, double max) {
  Curve1D c;
  apply_preset(c, name, min, max);
  return c;
}

// Largest channel difference between the curve at `n` evenly spaced positions of
// [min, max] (position i at min + i/(n − 1)·(max − min)) and `want` (r g b per position).
double worst_difference(const Curve1D& c, const std::vector<double>& want, double min, double max) {
  const std::size_t n = want.size() / 3;
  double worst = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Rgba got = c.at(min + (max - min) * static_cast<double>(i) / static_cast<double>(n - 1));
    worst = std::max({worst, std::abs(got.r - want[3 * i]), std::abs(got.g - want[3 * i + 1]),
                      std::abs(got.b - want[3 * i + 2])});
  }
  return worst;
}

TEST(Presets, ViridisAndInfernoMatchMatplotlib) {
  VOLSIG_REQUIRE_PYTHON_VTK();  // the same Debian python3, which has matplotlib
  for (const char* name : {"viridis", "inferno"}) {
    const test::RunResult r = test::run_python(
        "import sys, numpy, matplotlib\n"
        "c = matplotlib.colormaps[sys.argv[1]](numpy.linspace(0, 1, 256))\n"
        "print(' '.join(repr(float(v)) for v in c[:, :3].ravel()))\n",
        {name});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::vector<double> want = parse_numbers(r.out);
    ASSERT_EQ(want.size(), 3u * 256);
    // The table's stated bound: 0.5/255, plus float storage; on any range.
    EXPECT_LE(worst_difference(preset(name, 0, 1), want, 0, 1), 0.5 / 255 + 1e-6) << name;
    EXPECT_LE(worst_difference(preset(name, -40, 1200), want, -40, 1200), 0.5 / 255 + 1e-6) << name;
  }
}

// "Cool to Warm" as ParaView ships it, evaluated by ParaView's VTK at 256 positions.
constexpr const char* kParaViewCoolToWarm = R"(
import json
from paraview import servermanager as sm
from vtkmodules.vtkRenderingCore import vtkColorTransferFunction
p = sm.vtkSMTransferFunctionPresets.GetInstance()
names = [p.GetPresetName(i) for i in range(p.GetNumberOfPresets())]
d = json.loads(p.GetPresetAsString(names.index('Cool to Warm')))
f = vtkColorTransferFunction()
getattr(f, 'SetColorSpaceTo' + d['ColorSpace'])()
n = d['RGBPoints']
for i in range(0, len(n), 4):
    f.AddRGBPoint(n[i], n[i + 1], n[i + 2], n[i + 3])
print(' '.join(repr(c) for k in range(256) for c in f.GetColor(n[0] + (n[-4] - n[0]) * k / 255)))
)";

TEST(Presets, CoolWarmMatchesParaViewsCoolToWarm) {
  VOLSIG_REQUIRE_PARAVIEW();
  const test::RunResult r = test::run_paraview_python(kParaViewCoolToWarm);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<double> want = parse_numbers(r.out);
  ASSERT_EQ(want.size(), 3u * 256);
  // ParaView stores the middle white as 0.865 grey (its 3 decimals) and the ends to 12.
  EXPECT_LE(worst_difference(preset("cool-warm", 0, 1), want, 0, 1), 1e-3);
}

TEST(Presets, CoolWarmMatchesVtkDivergingBetweenMorelandsEnds) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  const test::RunResult r = test::run_python(
      "import vtk\n"
      "f = vtk.vtkColorTransferFunction()\n"
      "f.SetColorSpaceToDiverging()\n"
      "f.AddRGBPoint(-3, 59 / 255, 76 / 255, 192 / 255)\n"
      "f.AddRGBPoint(7, 180 / 255, 4 / 255, 38 / 255)\n"
      "print(' '.join(repr(c) for k in range(256) for c in f.GetColor(-3 + 10 * k / 255)))\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<double> want = parse_numbers(r.out);
  ASSERT_EQ(want.size(), 3u * 256);
  EXPECT_LE(worst_difference(preset("cool-warm", -3, 7), want, -3, 7), 1e-3);
}

TEST(Presets, GreyIsTheIdentityRamp) {
  const Curve1D c = preset("grey", 10, 20);
  for (double x : {10.0, 12.5, 15.0, 19.0, 20.0}) {
    const Rgba got = c.at(x);
    const float want = static_cast<float>((x - 10) / 10);
    EXPECT_FLOAT_EQ(got.r, want);
    EXPECT_EQ(got.r, got.g);
    EXPECT_EQ(got.g, got.b);
  }
  EXPECT_EQ(c.at(0).r, 0.0f);   // constant beyond the ends
  EXPECT_EQ(c.at(30).r, 1.0f);
}

TEST(Presets, ColourPresetsKeepTheOpacity) {
  Curve1D c;
  c.opacity = {{0, 0.25f}, {1, 0.75f}};
  apply_preset(c, "viridis", 0, 1);
  EXPECT_EQ(c.opacity, (std::vector<OpacityPoint>{{0, 0.25f}, {1, 0.75f}}));
  EXPECT_FALSE(c.colour.empty());
}

// Opacity must not decrease over [from, to] (sampled every HU).
void expect_non_decreasing(const Curve1D& c, double from, double to, const char* name) {
  float last = c.at(from).a;
  for (double hu = from + 1; hu <= to; hu += 1) {
    const float a = c.at(hu).a;
    ASSERT_GE(a, last) << name << " at " << hu << " HU";
    last = a;
  }
}

TEST(Presets, CtPresetsFollowHounsfieldUnits) {
  // The range passed is ignored: CT presets are in HU.
  const Curve1D bone = preset("ct-bone", 0, 1);
  EXPECT_LE(bone.at(-1000).a, 0.0f);  // air
  EXPECT_LE(bone.at(0).a, 0.05f);     // water, soft tissue: (nearly) transparent
  EXPECT_GE(bone.at(1000).a, 0.7f);   // cortical bone: opaque
  expect_non_decreasing(bone, -1000, 640, "ct-bone");

  const Curve1D soft = preset("ct-soft-tissue", 0, 1);
  EXPECT_EQ(soft.at(-1000).a, 0.0f);  // air
  EXPECT_GE(soft.at(40).a, 0.5f);     // soft tissue visible
  expect_non_decreasing(soft, -1000, 40, "ct-soft-tissue");

  const Curve1D muscle = preset("ct-muscle", 0, 1);
  EXPECT_EQ(muscle.at(-1000).a, 0.0f);
  EXPECT_LE(muscle.at(-200).a, 0.0f);  // fat and below: hidden
  EXPECT_GE(muscle.at(300).a, 0.5f);
  expect_non_decreasing(muscle, -1000, 419, "ct-muscle");

  // They carry colours: muscle is red-dominated at 40 HU, bone white at 3000 HU.
  const Rgba m = muscle.at(40);
  EXPECT_GT(m.r, m.g);
  EXPECT_GT(m.r, m.b);
  EXPECT_GE(bone.at(3000).g, 0.95f);
}

TEST(Presets, ListAndUnknownNames) {
  const std::vector<PresetInfo> list = presets();
  std::vector<std::string> names;
  for (const PresetInfo& p : list) {
    names.push_back(p.name);
    EXPECT_TRUE(p.kind == "colour" || p.kind == "opacity") << p.name;
    EXPECT_FALSE(p.description.empty()) << p.name;
    Curve1D c;
    EXPECT_NO_THROW(apply_preset(c, p.name, 0, 1)) << p.name;
    EXPECT_FALSE(c.colour.empty()) << p.name;
    if (p.kind == "opacity") {
      EXPECT_FALSE(c.opacity.empty()) << p.name;
    }
  }
  EXPECT_EQ(names, (std::vector<std::string>{"viridis", "inferno", "cool-warm", "grey", "ct-bone",
                                             "ct-soft-tissue", "ct-muscle"}));
  Curve1D c;
  try {
    apply_preset(c, "jet", 0, 1);
    ADD_FAILURE() << "no error for an unknown preset";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "preset");
    EXPECT_NE(std::string(e.what()).find("viridis"), std::string::npos);  // lists the known
  }
  EXPECT_THROW(apply_preset(c, "viridis", 1, 1), Error);  // an empty range
}

}  // namespace
}  // namespace volsig::tf
