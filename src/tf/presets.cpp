// SPDX-License-Identifier: MIT
// Built-in presets (include/volsig/tf/presets.hpp): colour maps that span the value
// axis and CT opacity presets in Hounsfield units. One table lists them all; the CLI's
// choices and `presets()` come from it.
#include <array>
#include <span>
#include <string>

#include "colour_spaces.hpp"
#include "volsig/error.hpp"
#include "volsig/tf/presets.hpp"

namespace volsig::tf {

namespace {

// An entry of a 256-colour listed map (x = index / 255) kept as a control point.
struct ListedPoint {
  int index;
  float r, g, b;
};

// matplotlib's viridis and inferno (van der Walt & Smith, CC0), from the 256-entry
// listed colour data of matplotlib 3.6 (`matplotlib.colormaps[name].colors`). The entries
// kept are those a greedy pass needs so that linear interpolation between them (values
// rounded to 4 decimals) is within 0.5/255 of every one of the 256 entries.
// viridis: 23 points
constexpr ListedPoint kViridis[] = {
    {0, 0.2670f, 0.0049f, 0.3294f}, {7, 0.2760f, 0.0442f, 0.3702f},
    {20, 0.2832f, 0.1157f, 0.4361f}, {32, 0.2788f, 0.1755f, 0.4834f},
    {44, 0.2651f, 0.2330f, 0.5166f}, {58, 0.2412f, 0.2965f, 0.5397f},
    {77, 0.2049f, 0.3757f, 0.5535f}, {108, 0.1548f, 0.4933f, 0.5578f},
    {130, 0.1254f, 0.5743f, 0.5491f}, {141, 0.1195f, 0.6148f, 0.5377f},
    {149, 0.1263f, 0.6441f, 0.5253f}, {157, 0.1466f, 0.6730f, 0.5089f},
    {165, 0.1807f, 0.7014f, 0.4882f}, {174, 0.2328f, 0.7322f, 0.4593f},
    {185, 0.3119f, 0.7678f, 0.4156f}, {198, 0.4219f, 0.8058f, 0.3519f},
    {213, 0.5655f, 0.8424f, 0.2629f}, {233, 0.7729f, 0.8779f, 0.1311f},
    {239, 0.8353f, 0.8860f, 0.1026f}, {243, 0.8762f, 0.8911f, 0.0952f},
    {247, 0.9162f, 0.8961f, 0.1007f}, {252, 0.9649f, 0.9023f, 0.1239f},
    {255, 0.9932f, 0.9062f, 0.1439f},
};
// inferno: 30 points
constexpr ListedPoint kInferno[] = {
    {0, 0.0015f, 0.0005f, 0.0139f}, {3, 0.0045f, 0.0034f, 0.0309f},
    {11, 0.0224f, 0.0172f, 0.0973f}, {19, 0.0564f, 0.0346f, 0.1684f},
    {28, 0.1046f, 0.0470f, 0.2534f}, {36, 0.1558f, 0.0446f, 0.3253f},
    {42, 0.1973f, 0.0384f, 0.3675f}, {48, 0.2383f, 0.0366f, 0.3964f},
    {56, 0.2908f, 0.0456f, 0.4186f}, {67, 0.3603f, 0.0692f, 0.4315f},
    {81, 0.4474f, 0.1016f, 0.4311f}, {96, 0.5409f, 0.1347f, 0.4151f},
    {111, 0.6340f, 0.1690f, 0.3837f}, {127, 0.7299f, 0.2128f, 0.3339f},
    {142, 0.8122f, 0.2668f, 0.2747f}, {156, 0.8780f, 0.3321f, 0.2123f},
    {170, 0.9296f, 0.4115f, 0.1454f}, {183, 0.9634f, 0.4955f, 0.0791f},
    {192, 0.9784f, 0.5579f, 0.0349f}, {196, 0.9829f, 0.5866f, 0.0247f},
    {200, 0.9860f, 0.6158f, 0.0256f}, {204, 0.9876f, 0.6453f, 0.0399f},
    {210, 0.9875f, 0.6904f, 0.0800f}, {219, 0.9812f, 0.7591f, 0.1569f},
    {227, 0.9698f, 0.8208f, 0.2387f}, {234, 0.9568f, 0.8741f, 0.3240f},
    {240, 0.9476f, 0.9174f, 0.4107f}, {245, 0.9479f, 0.9493f, 0.4914f},
    {250, 0.9618f, 0.9759f, 0.5719f}, {255, 0.9884f, 0.9984f, 0.6449f},
};
constexpr double kListedLast = 255.0;

void set_listed(Curve1D& c, std::span<const ListedPoint> map, double min, double max) {
  c.colour.clear();
  for (const ListedPoint& p : map)
    c.colour.push_back({min + (max - min) * (p.index / kListedLast), p.r, p.g, p.b});
}
void set_viridis(Curve1D& c, double min, double max) { set_listed(c, kViridis, min, max); }
void set_inferno(Curve1D& c, double min, double max) { set_listed(c, kInferno, min, max); }

// Moreland's cool-warm map (2009): his end colours (59, 76, 192) and (180, 4, 38) / 255,
// interpolated in Msh with the white inserted between them, as ParaView's "Cool to Warm"
// (whose middle point, 0.865 grey, is that white), densified into RGB points.
void set_cool_warm(Curve1D& c, double min, double max) {
  const std::vector<ColourPoint> ends = {{min, 59 / 255.0f, 76 / 255.0f, 192 / 255.0f},
                                         {max, 180 / 255.0f, 4 / 255.0f, 38 / 255.0f}};
  c.colour = colour::to_rgb_points(ends, colour::Space::diverging);
}

void set_grey(Curve1D& c, double min, double max) { c.colour = {{min, 0, 0, 0}, {max, 1, 1, 1}}; }

// CT opacity presets, in Hounsfield units (air −1000, fat ≈ −100, water 0, soft tissue
// +20…+80, cancellous bone ≈ +300…+800, cortical bone > +1000). The points are those of 3D
// Slicer's volume-rendering presets (Modules/Loadable/VolumeRendering/Resources/presets.xml,
// values rounded to 4 digits), which clinicians know:
// - ct-bone (Slicer "CT-Bone"): transparent up to −16 HU, opacity ramping to 0.72 at 641 HU
//   and staying ≈ 0.71 to 3071 HU; colours from dark red through bone yellow to white.
// - ct-soft-tissue (Slicer "CT-Soft-Tissue"): transparent below −167 HU, opaque from
//   −160 HU up (a skin/soft-tissue surface), grey ramping to white at 240 HU.
// - ct-muscle (Slicer "CT-Muscle"): transparent below −155 HU, opacity 0.68 at 218 HU and
//   0.83 at 420 HU; muscle red, then bone white.
struct HuPoint {
  double hu;
  float r, g, b, a;
};
void set_hu(Curve1D& c, std::span<const HuPoint> points) {
  c.colour.clear();
  c.opacity.clear();
  for (const HuPoint& p : points) {
    c.colour.push_back({p.hu, p.r, p.g, p.b});
    c.opacity.push_back({p.hu, p.a});
  }
}
constexpr HuPoint kCtBone[] = {{-3024, 0, 0, 0, 0},
                               {-16.4458, 0.7294f, 0.2549f, 0.3020f, 0},
                               {641.385, 0.9059f, 0.8157f, 0.5529f, 0.7157f},
                               {3071, 1, 1, 1, 0.7059f}};
constexpr HuPoint kCtSoftTissue[] = {{-2048, 0, 0, 0, 0},
                                     {-167.01, 0, 0, 0, 0},
                                     {-160, 0.0556f, 0.0556f, 0.0556f, 1},
                                     {240, 1, 1, 1, 1},
                                     {3661, 1, 1, 1, 1}};
constexpr HuPoint kCtMuscle[] = {{-3024, 0, 0, 0, 0},
                                 {-155.407, 0.5490f, 0.2510f, 0.1490f, 0},
                                 {217.641, 0.8824f, 0.6039f, 0.2902f, 0.6765f},
                                 {419.736, 1, 0.9370f, 0.9545f, 0.8333f},
                                 {3071, 0.8275f, 0.6588f, 1, 0.8039f}};
void set_ct_bone(Curve1D& c, double, double) { set_hu(c, kCtBone); }
void set_ct_soft_tissue(Curve1D& c, double, double) { set_hu(c, kCtSoftTissue); }
void set_ct_muscle(Curve1D& c, double, double) { set_hu(c, kCtMuscle); }

struct Preset {
  const char* name;
  const char* kind;
  const char* description;
  void (*apply)(Curve1D&, double, double);
};
constexpr Preset kPresets[] = {
    {"viridis", "colour", "matplotlib's viridis: perceptually uniform, blue to yellow",
     set_viridis},
    {"inferno", "colour", "matplotlib's inferno: perceptually uniform, black to yellow",
     set_inferno},
    {"cool-warm", "colour", "Moreland's diverging blue-white-red map (ParaView's Cool to Warm)",
     set_cool_warm},
    {"grey", "colour", "black to white", set_grey},
    {"ct-bone", "opacity", "CT bone in Hounsfield units (after 3D Slicer's CT-Bone)",
     set_ct_bone},
    {"ct-soft-tissue", "opacity",
     "CT soft-tissue surface in Hounsfield units (after 3D Slicer's CT-Soft-Tissue)",
     set_ct_soft_tissue},
    {"ct-muscle", "opacity", "CT muscle and bone in Hounsfield units (after 3D Slicer's CT-Muscle)",
     set_ct_muscle},
};
static_assert(std::size(kPresets) == 7, "presets(): update the list and its tests together");

}  // namespace

std::vector<PresetInfo> presets() {
  std::vector<PresetInfo> out;
  for (const Preset& p : kPresets) out.push_back({p.name, p.kind, p.description});
  return out;
}

void apply_preset(Curve1D& curve, std::string_view name, double min, double max) {
  for (const Preset& p : kPresets) {
    if (name != p.name) continue;
    if (std::string_view(p.kind) == "colour" && !(min < max))
      throw Error({}, "range", "a colour preset needs min < max (got " + std::to_string(min) +
                                   ", " + std::to_string(max) + ")");
    p.apply(curve, min, max);
    return;
  }
  std::string known;
  for (const Preset& p : kPresets) known += (known.empty() ? "" : ", ") + std::string(p.name);
  throw Error({}, "preset", "unknown preset '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace volsig::tf
