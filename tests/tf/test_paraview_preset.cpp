// SPDX-License-Identifier: MIT
// ParaView presets: our export read back by us and by ParaView itself, ParaView's own
// presets read by us and compared with VTK's evaluation of them, and broken presets.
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

namespace volsig::tf {
namespace {

Curve1D sample_curve() {
  Curve1D c;
  // A jump at x = 1 (two points at equal x) and colours that are not short decimals.
  c.colour = {{-2.0, 0.1f, 0.2f, 0.3f},
              {1.0, 0.9f, 0.25f, 1.0f / 3},
              {1.0, 0.0f, 0.7f, 0.05f},
              {5.0, 1.0f, 1.0f, 0.123456f}};
  c.opacity = {{-1.5, 0.0f}, {0.5, 0.8f}, {3.25, 0.4f}};
  return c;
}

Document curve_document(const Curve1D& c, double min = -2, double max = 5) {
  Document doc;
  doc.spaces.push_back(Space{"value", {SpaceAxis{Quantity::value, min, max, 64}}});
  doc.tfs.push_back(TransferFunction{"tf", "value", "sample", c});
  doc.output = "tf";
  return doc;
}

const Curve1D& curve_of(const Document& doc) { return std::get<Curve1D>(doc.tfs.at(0).body); }

std::vector<double> parse_numbers(const std::string& text) {
  std::istringstream in(text);
  std::vector<double> v;
  for (double d; in >> d;) v.push_back(d);
  return v;
}

// The volsig::Error field that importing `text` reports.
std::string import_error_field(const std::string& text, const std::string& name = {}) {
  try {
    import_paraview_preset(text, "p.json", name);
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), "p.json");
    return e.field();
  }
  ADD_FAILURE() << "no error for " << text;
  return {};
}

TEST(ParaViewPreset, ExportThenImportGivesTheSameCurve) {
  const Curve1D c = sample_curve();
  const Document doc = curve_document(c);
  const std::string text = export_paraview_preset(doc, "", "volsig-rt");
  const Document back = import_paraview_preset(text, "rt.json");
  EXPECT_EQ(curve_of(back), c);  // floats and doubles exactly: short decimals round-trip
  EXPECT_EQ(back.name, "volsig-rt");
  EXPECT_EQ(back.output, "tf");
  ASSERT_EQ(back.spaces.size(), 1u);
  EXPECT_EQ(back.spaces[0].id, "value");
  ASSERT_EQ(back.spaces[0].dims(), 1);
  EXPECT_EQ(back.spaces[0].axes[0].min, -2.0);  // the points' range
  EXPECT_EQ(back.spaces[0].axes[0].max, 5.0);
  EXPECT_EQ(back.spaces[0].axes[0].bins, 256);
  EXPECT_EQ(back.tfs[0].name, "volsig-rt");
  EXPECT_NO_THROW(validate(back));
}

TEST(ParaViewPreset, ExportIsTheParaViewLayout) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  // Python's json module reads it: a one-element array with ParaView's keys.
  const std::string text = export_paraview_preset(curve_document(sample_curve()), "tf", "n");
  const test::RunResult r = test::run(
      {"/usr/bin/python3", "-c",
       "import json, sys\n"
       "a = json.load(sys.stdin)\n"
       "p = a[0]\n"
       "print(len(a), p['Name'], p['ColorSpace'], len(p['RGBPoints']), len(p['Points']),\n"
       "      set(p['Points'][2::4]), set(p['Points'][3::4]), p['NanColor'])\n"},
      text);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "1 n RGB 16 12 {0.5} {0.0} [1, 0, 0]\n");
}

TEST(ParaViewPreset, BakedExportWritesEntryCentres) {
  // A 1D sampled TF baked at its own resolution is its samples, at the bin centres.
  Document doc;
  doc.spaces.push_back(Space{"value", {SpaceAxis{Quantity::value, 0, 8, 4}}});
  SampledTF s;
  s.values = {{0, 0, 0, 0}, {1, 0.5f, 0, 0.25f}, {0, 1, 0, 0.5f}, {0, 0, 1, 1}};
  doc.tfs.push_back(TransferFunction{"s", "value", "", s});
  doc.output = "s";
  const Document back = import_paraview_preset(export_paraview_preset(doc, "s", "baked", 4));
  const Curve1D& c = curve_of(back);
  ASSERT_EQ(c.colour.size(), 4u);
  ASSERT_EQ(c.opacity.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(c.colour[i].x, 1.0 + 2.0 * i);
    EXPECT_EQ(c.colour[i].r, s.values[i].r);
    EXPECT_EQ(c.colour[i].g, s.values[i].g);
    EXPECT_EQ(c.colour[i].b, s.values[i].b);
    EXPECT_EQ(c.opacity[i].a, s.values[i].a);
  }
}

TEST(ParaViewPreset, ARangeMapIsBakedIn) {
  // Grey over [0, 1] behind the piecewise map (0, 0)–(0.5, 0.8)–(1, 1): ParaView has no
  // range map, so the export is the baked table, r = f(x) at the 4 entry centres.
  Curve1D grey;
  grey.colour = {{0, 0, 0, 0}, {1, 1, 1, 1}};
  grey.opacity = {{0, 1}};
  Document doc = curve_document(grey, 0, 1);
  doc.range_map = RangeMap{RangeMap::Kind::piecewise, {{0, 0}, {0.5, 0.8}, {1, 1}}};
  const Curve1D c = curve_of(import_paraview_preset(export_paraview_preset(doc, "tf", "m", 4)));
  ASSERT_EQ(c.colour.size(), 4u);
  const double want[] = {1.6 * 0.125, 1.6 * 0.375, 0.8 + 0.4 * 0.125, 0.8 + 0.4 * 0.375};
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(c.colour[i].x, 0.125 + 0.25 * i);
    EXPECT_NEAR(c.colour[i].r, want[i], 1e-6);
  }
}

TEST(ParaViewPreset, TwoDimensionalNodesAreRefused) {
  Document doc;
  doc.spaces.push_back(Space{"vg", {SpaceAxis{Quantity::value, 0, 1, 8},
                                    SpaceAxis{Quantity::gradmag, 0, 1, 8}}});
  doc.tfs.push_back(TransferFunction{"w", "vg", "", WidgetSet{}});
  doc.output = "w";
  EXPECT_THROW(export_paraview_preset(doc, "w", "x"), Error);
}

// ParaView reads our file: ImportPresets, the preset manager's copy of it, and a LUT the
// preset is applied to.
constexpr const char* kParaViewReadBack = R"(
import sys, json
from paraview.simple import *
from paraview import servermanager as sm
path, name = sys.argv[1], sys.argv[2]
print('import', ImportPresets(path))
p = sm.vtkSMTransferFunctionPresets.GetInstance()
names = [p.GetPresetName(i) for i in range(p.GetNumberOfPresets())]
d = json.loads(p.GetPresetAsString(names.index(name)))
lut = GetColorTransferFunction('volsig')
print('apply', lut.ApplyPreset(name, True))
print('rgb', ' '.join(repr(v) for v in d['RGBPoints']))
print('points', ' '.join(repr(v) for v in d['Points']))
)";

std::string line_after(const std::string& out, const std::string& key) {
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key + " ", 0) == 0) return line.substr(key.size() + 1);
  return "(no line '" + key + "' in the output)";
}

TEST(ParaViewPreset, ParaViewLoadsOurExport) {
  VOLSIG_REQUIRE_PARAVIEW();
  test::TempDir dir;
  const Curve1D c = sample_curve();
  test::write_text(dir / "ours.json", export_paraview_preset(curve_document(c), "tf", "volsig-ours"));
  const test::RunResult r =
      test::run_paraview_python(kParaViewReadBack, {(dir / "ours.json").string(), "volsig-ours"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(line_after(r.out, "import"), "True");
  EXPECT_EQ(line_after(r.out, "apply"), "True");
  const std::vector<double> rgb = parse_numbers(line_after(r.out, "rgb"));
  const std::vector<double> points = parse_numbers(line_after(r.out, "points"));
  ASSERT_EQ(rgb.size(), 4 * c.colour.size());
  ASSERT_EQ(points.size(), 4 * c.opacity.size());
  for (std::size_t i = 0; i < c.colour.size(); ++i) {
    EXPECT_DOUBLE_EQ(rgb[4 * i], c.colour[i].x);
    EXPECT_NEAR(rgb[4 * i + 1], c.colour[i].r, 1e-7);
    EXPECT_NEAR(rgb[4 * i + 2], c.colour[i].g, 1e-7);
    EXPECT_NEAR(rgb[4 * i + 3], c.colour[i].b, 1e-7);
  }
  for (std::size_t i = 0; i < c.opacity.size(); ++i) {
    EXPECT_DOUBLE_EQ(points[4 * i], c.opacity[i].x);
    EXPECT_NEAR(points[4 * i + 1], c.opacity[i].a, 1e-7);
    EXPECT_EQ(points[4 * i + 2], 0.5);
    EXPECT_EQ(points[4 * i + 3], 0.0);
  }
}

TEST(ParaViewPreset, BrokenPresetsAreRefusedByParaViewAndByUs) {
  VOLSIG_REQUIRE_PARAVIEW();
  test::TempDir dir;
  // RGBPoints of 5 numbers: ParaView 5.11 stores it on import but refuses to apply it.
  const std::string five = R"([{"Name": "volsig-five", "RGBPoints": [0, 0, 0, 0, 1]}])";
  test::write_text(dir / "five.json", five);
  const test::RunResult r = test::run_paraview_python(
      "import sys\nfrom paraview.simple import *\nImportPresets(sys.argv[1])\n"
      "print('apply', GetColorTransferFunction('v').ApplyPreset('volsig-five', True))\n",
      {(dir / "five.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(line_after(r.out, "apply"), "False");
  EXPECT_EQ(import_error_field(five), "[0].RGBPoints");
  // Cut-off JSON: ParaView's import says False, ours names no field but the file.
  const std::string cut = R"([{"Name": "volsig-cut", "RGBPoints": [0, 0, 0)";
  test::write_text(dir / "cut.json", cut);
  const test::RunResult r2 = test::run_paraview_python(
      "import sys\nfrom paraview.simple import *\nprint('import', ImportPresets(sys.argv[1]))\n",
      {(dir / "cut.json").string()});
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_EQ(line_after(r2.out, "import"), "False");
  EXPECT_EQ(import_error_field(cut), "");
}

TEST(ParaViewPreset, ImportErrorsNameTheJsonPath) {
  EXPECT_EQ(import_error_field(R"([{"Name": "c", "IndexedColors": [1, 0, 0]}])"),
            "[0].IndexedColors");
  EXPECT_EQ(import_error_field(R"([{"Name": "n"}])"), "[0].RGBPoints");
  EXPECT_EQ(import_error_field(R"([{"RGBPoints": [0, 0, 0, 0, 1, 1, 1, 1],
                                    "ColorSpace": "Lab/CIEDE2000"}])"),
            "[0].ColorSpace");
  EXPECT_EQ(import_error_field(R"([{"RGBPoints": [1, 0, 0, 0, 0, 1, 1, 1]}])"),
            "[0].RGBPoints[4]");  // x decreases
  EXPECT_EQ(import_error_field(R"([{"RGBPoints": [0, 1.5, 0, 0]}])"), "[0].RGBPoints[1]");
  EXPECT_EQ(import_error_field(R"([{"RGBPoints": [0, 0, 0, 0], "Points": [0, 1, 0.5]}])"),
            "[0].Points");
  EXPECT_EQ(import_error_field(R"([{"RGBPoints": [0, 0, 0, 0], "Points": [0, 1, 0.5, 2]}])"),
            "[0].Points[3]");  // sharpness beyond [0, 1]
  // One object rather than an array: paths without the index.
  EXPECT_EQ(import_error_field(R"({"RGBPoints": [0, 0, "x", 0]})"), "RGBPoints[2]");
  EXPECT_EQ(import_error_field(R"([{"Name": "a", "RGBPoints": [0, 0, 0, 0]}])", "b"), "Name");
}

TEST(ParaViewPreset, PicksThePresetByNameOrTheFirstWithRgbPoints) {
  const std::string file = R"([{"Name": "cat", "IndexedColors": [1, 0, 0]},
      {"Name": "first", "RGBPoints": [0, 1, 0, 0, 2, 1, 0, 0]},
      {"Name": "second", "RGBPoints": [10, 0, 0, 1, 20, 0, 0, 1],
       "Points": [10, 0, 0.5, 0, 20, 0.5, 0.5, 0]}])";
  const Document first = import_paraview_preset(file);
  EXPECT_EQ(first.name, "first");
  // No opacity in the preset: opaque everywhere (colour-only presets are for surfaces).
  EXPECT_EQ(curve_of(first).at(1).a, 1.0f);
  const Document second = import_paraview_preset(file, "", "second");
  EXPECT_EQ(second.spaces[0].axes[0].min, 10.0);
  EXPECT_FLOAT_EQ(curve_of(second).at(15).a, 0.25f);
  EXPECT_EQ(curve_of(second).at(15).b, 1.0f);
}

// pvpython writes some of ParaView's own presets (one per colour space) to a file, with
// ParaView's VTK evaluating each at xs: "name" lines, then "eval" lines of r g b triples.
constexpr const char* kParaViewPresets = R"(
import sys, json
from paraview.simple import *
from paraview import servermanager as sm
from vtkmodules.vtkRenderingCore import vtkColorTransferFunction
out, count = sys.argv[1], int(sys.argv[2])
p = sm.vtkSMTransferFunctionPresets.GetInstance()
all = [json.loads(p.GetPresetAsString(i)) for i in range(p.GetNumberOfPresets())]
want = ['Cool to Warm', 'Viridis (matplotlib)', 'Blue to Red Rainbow']
for space in ['Lab', 'Step', 'RGB']:
    want.append(next(d['Name'] for d in all if d.get('ColorSpace') == space and 'RGBPoints' in d))
chosen = [next(d for d in all if d['Name'] == n) for n in want]
json.dump(chosen, open(out, 'w'))
for d in chosen:
    f = vtkColorTransferFunction()
    getattr(f, 'SetColorSpaceTo' + d['ColorSpace'])()
    f.SetHSVWrap(0)  # ParaView's LUTs default to HSVWrap off
    n = d['RGBPoints']
    f.AllowDuplicateScalarsOn()
    for i in range(0, len(n), 4):
        f.AddRGBPoint(n[i], n[i + 1], n[i + 2], n[i + 3])
    lo, hi = n[0], n[-4]
    xs = [lo + (hi - lo) * (k + 0.5) / count for k in range(count)]
    print('name', d['Name'])
    print('eval', ' '.join(repr(c) for x in xs for c in f.GetColor(x)))
)";

TEST(ParaViewPreset, ParaViewsOwnPresetsMatchVtkEvaluation) {
  VOLSIG_REQUIRE_PARAVIEW();
  test::TempDir dir;
  const std::string path = (dir / "paraview.json").string();
  // x = (2k + 1) / (2·1000) of the range: an odd numerator over 2000 is never a node
  // (i/255, i/4, 0.083, …), where a step's value is a matter of convention.
  constexpr int kCount = 1000;
  const test::RunResult r =
      test::run_paraview_python(kParaViewPresets, {path, std::to_string(kCount)});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string text = test::read_text(path);
  std::istringstream in(r.out);
  int checked = 0;
  for (std::string line, name; std::getline(in, line);) {
    if (line.rfind("name ", 0) == 0) name = line.substr(5);
    if (line.rfind("eval ", 0) != 0) continue;
    const std::vector<double> want = parse_numbers(line.substr(5));
    ASSERT_EQ(want.size(), 3u * kCount) << name;
    const Document doc = import_paraview_preset(text, path, name);
    EXPECT_NO_THROW(validate(doc)) << name;
    EXPECT_EQ(doc.name, name);
    const SpaceAxis& axis = doc.spaces.at(0).axes.at(0);
    double worst = 0;
    for (int k = 0; k < kCount; ++k) {
      const Rgba got = curve_of(doc).at(axis.min + (axis.max - axis.min) * (k + 0.5) / kCount);
      const double e = std::max({std::abs(got.r - want[3 * k]), std::abs(got.g - want[3 * k + 1]),
                                 std::abs(got.b - want[3 * k + 2])});
      worst = std::max(worst, e);
      EXPECT_EQ(got.a, 1.0f);
    }
    EXPECT_LE(worst, 1e-3) << name;
    ++checked;
  }
  EXPECT_EQ(checked, 6) << r.out.substr(0, 2000);
}

TEST(ParaViewPreset, AFileIsSizeCheckedBeforeItIsRead) {
  test::TempDir dir;
  const Curve1D c = sample_curve();
  test::write_text(dir / "ours.json", export_paraview_preset(curve_document(c), "tf", "ours"));
  EXPECT_EQ(curve_of(import_paraview_preset_file(dir / "ours.json")).colour.size(), c.colour.size());
  // 65 MiB of nothing (a sparse file): refused by its size, not read into memory.
  test::write_text(dir / "huge.json", "");
  test::fs::resize_file(dir / "huge.json", std::uintmax_t{65} << 20);
  try {
    import_paraview_preset_file(dir / "huge.json");
    ADD_FAILURE() << "a 65 MiB preset file was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), (dir / "huge.json").string());
    EXPECT_NE(e.detail().find("64 MiB"), std::string::npos) << e.what();
  }
  EXPECT_THROW(import_paraview_preset_file(dir / "missing.json"), Error);
}

}  // namespace
}  // namespace volsig::tf
