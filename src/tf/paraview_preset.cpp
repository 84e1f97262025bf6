// SPDX-License-Identifier: MIT
// ParaView colour-map presets (the JSON of "Import/Export presets" and
// paraview.simple.ImportPresets) ↔ TF documents. ParaView keeps a 1D TF as two point
// lists, "RGBPoints" (x, r, g, b) and "Points" (x, opacity, midpoint, sharpness), which is
// what Curve1D holds (METHODS.md §7, 1D TF); what ParaView interpolates non-linearly
// (Lab, Msh, HSV colour; midpoint/sharpness opacity) is densified into linear points
// (colour_spaces.hpp).
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <variant>

#include <nlohmann/json.hpp>

#include "colour_spaces.hpp"
#include "volsig/error.hpp"
#include "volsig/json_limits.hpp"
#include "volsig/tf/bake.hpp"
#include "volsig/tf/paraview.hpp"

namespace volsig::tf {

namespace {

using nlohmann::json;

// The entries of the space an imported preset gets: the default histogram resolution.
constexpr int kImportBins = 256;

// The double nearest to the shortest decimal that reads back as `f`: the file shows
// 0.2313725 rather than 0.23137255012989044, and still round-trips to the same float.
double short_double(float f) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, f).ptr;
  double d = f;
  std::from_chars(buf, end, d);
  return d;
}

// --- export ---------------------------------------------------------------------------------

bool has_range_map(const Document& doc) {
  return doc.range_map && doc.range_map->kind != RangeMap::Kind::identity;
}

// The curve to write: a Curve1D TF as it is (unless a range map reshapes its lookups),
// anything else baked at `samples` entries, written at the entry centres.
Curve1D curve_to_export(const Document& doc, const std::string& id, int samples, double time) {
  const TransferFunction* tf = doc.find_tf(id);
  if (tf && std::holds_alternative<Curve1D>(tf->body) && !has_range_map(doc))
    return std::get<Curve1D>(tf->body);
  if (samples < 2) throw Error({}, "samples", "must be ≥ 2 (got " + std::to_string(samples) + ")");
  BakeRequest request;
  request.node = id;
  request.size = {samples};
  if (id == kTimelineId) request.time = time;
  const Table table = bake(doc, request);
  const SpaceAxis& axis = table.axes.at(0);
  Curve1D curve;
  for (int i = 0; i < axis.bins; ++i) {
    const double x = axis.min + (i + 0.5) * (axis.max - axis.min) / axis.bins;
    const Rgba& c = table.at(i);
    curve.colour.push_back({x, c.r, c.g, c.b});
    curve.opacity.push_back({x, c.a});
  }
  return curve;
}

}  // namespace

std::string export_paraview_preset(const Document& doc, std::string_view node,
                                   const std::string& name, int samples, double time) {
  const std::string id = node.empty() ? doc.output : std::string(node);
  const Space& space = doc.space_of(id);
  if (space.dims() != 1)
    throw Error({}, id,
                "is over the " + std::to_string(space.dims()) + "D space '" + space.id +
                    "': ParaView presets hold 1D transfer functions only");
  Curve1D curve = curve_to_export(doc, id, samples, time);
  // ParaView needs points in both lists; an empty list means black / transparent.
  const SpaceAxis& axis = space.axes[0];
  if (curve.colour.empty()) curve.colour = {{axis.min, 0, 0, 0}, {axis.max, 0, 0, 0}};
  if (curve.opacity.empty()) curve.opacity = {{axis.min, 0}, {axis.max, 0}};

  json rgb = json::array(), points = json::array();
  for (const ColourPoint& p : curve.colour)
    for (double v : {p.x, short_double(p.r), short_double(p.g), short_double(p.b)})
      rgb.push_back(v);
  // Midpoint 0.5 and sharpness 0: ParaView then interpolates linearly, as Curve1D does.
  for (const OpacityPoint& p : curve.opacity)
    for (double v : {p.x, short_double(p.a), 0.5, 0.0}) points.push_back(v);
  json preset = {{"Name", name},
                 {"ColorSpace", "RGB"},
                 {"RGBPoints", std::move(rgb)},
                 {"Points", std::move(points)},
                 {"NanColor", {1, 0, 0}}};
  return json::array({std::move(preset)}).dump(1, '\t') + "\n";
}

// --- import ---------------------------------------------------------------------------------

namespace {

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
std::string element(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

class PresetReader {
 public:
  PresetReader(const json& preset, std::string path, std::string file)
      : p_(preset), path_(std::move(path)), file_(std::move(file)) {}

  Document read() const {
    if (p_.contains("IndexedColors"))
      fail(join(path_, "IndexedColors"),
           "indexed (categorical) colour presets are not supported: a TF is continuous");
    if (!p_.contains("RGBPoints")) fail(join(path_, "RGBPoints"), "missing");
    const std::string name = p_.contains("Name") && p_["Name"].is_string()
                                 ? p_["Name"].get<std::string>()
                                 : std::string();
    Curve1D curve;
    curve.colour = colour::to_rgb_points(colour_nodes(), colour_space());
    curve.opacity = opacity();
    double lo = curve.colour.front().x, hi = curve.colour.back().x;
    if (!curve.opacity.empty())
      lo = std::min(lo, curve.opacity.front().x), hi = std::max(hi, curve.opacity.back().x);
    if (curve.opacity.empty()) {
      // No "Points": ParaView's colour-only presets are meant for surfaces, where nothing is
      // transparent, so the TF is opaque everywhere.
      curve.opacity = {{lo, 1.0f}, {hi, 1.0f}};
    }
    // A preset of one colour (or all points at one x) still needs a range to live on.
    if (!(hi > lo)) hi = lo + 1;

    Document doc;
    doc.spaces.push_back(Space{"value", {SpaceAxis{Quantity::value, lo, hi, kImportBins}}});
    doc.tfs.push_back(TransferFunction{"tf", "value", name, std::move(curve)});
    doc.output = "tf";
    doc.name = name;
    return doc;
  }

 private:
  [[noreturn]] void fail(const std::string& field, const std::string& message) const {
    throw Error(file_, field, message);
  }

  // A flat list of numbers in groups of `group`, x (every group's first) non-decreasing,
  // the other members in [0, 1].
  std::vector<double> numbers(const std::string& key, std::size_t group) const {
    const std::string path = join(path_, key);
    const json& a = p_[key];
    if (!a.is_array() || a.empty() || a.size() % group != 0)
      fail(path, "expected " + std::to_string(group) + "·n numbers, n ≥ 1" +
                     (a.is_array() ? " (got " + std::to_string(a.size()) + ")" : ""));
    std::vector<double> v;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!a[i].is_number() || !std::isfinite(a[i].get<double>()))
        fail(element(path, i), "expected a finite number");
      v.push_back(a[i].get<double>());
      if (i % group == 0 && i >= group && v[i] < v[i - group])
        fail(element(path, i), "x must not decrease (" + std::to_string(v[i]) + " after " +
                                   std::to_string(v[i - group]) + ")");
      if (i % group != 0 && (v[i] < 0 || v[i] > 1)) fail(element(path, i), "must be in [0, 1]");
    }
    return v;
  }

  std::vector<ColourPoint> colour_nodes() const {
    const std::vector<double> v = numbers("RGBPoints", 4);
    std::vector<ColourPoint> nodes;
    for (std::size_t i = 0; i < v.size(); i += 4)
      nodes.push_back({v[i], static_cast<float>(v[i + 1]), static_cast<float>(v[i + 2]),
                       static_cast<float>(v[i + 3])});
    return nodes;
  }

  colour::Space colour_space() const {
    if (!p_.contains("ColorSpace")) return colour::Space::rgb;  // VTK's default
    const std::string path = join(path_, "ColorSpace");
    if (!p_["ColorSpace"].is_string()) fail(path, "expected a string");
    const std::string name = p_["ColorSpace"].get<std::string>();
    const std::optional<colour::Space> space = colour::parse_space(name);
    if (!space)
      fail(path, "unsupported colour space '" + name +
                     "' (expected RGB, Lab, CIELAB, Diverging, HSV or Step)");
    // HSVWrap (a LUT property ParaView may save with the preset): the shorter way round.
    if (*space == colour::Space::hsv && p_.contains("HSVWrap")) {
      const json& w = p_["HSVWrap"];
      if (!w.is_boolean() && !w.is_number()) fail(join(path_, "HSVWrap"), "expected true/false or 0/1");
      if (w.is_boolean() ? w.get<bool>() : w.get<double>() != 0) return colour::Space::hsv_wrap;
    }
    return *space;
  }

  std::vector<OpacityPoint> opacity() const {
    if (!p_.contains("Points")) return {};
    const std::vector<double> v = numbers("Points", 4);
    std::vector<colour::OpacityNode> nodes;
    for (std::size_t i = 0; i < v.size(); i += 4) nodes.push_back({v[i], v[i + 1], v[i + 2], v[i + 3]});
    return colour::to_linear_points(nodes);
  }

  const json& p_;
  std::string path_, file_;
};

}  // namespace

Document import_paraview_preset(const std::string& json_text, const std::string& file,
                                const std::string& name) {
  // ParaView's own file of every preset it ships is under 1 MiB.
  check_json_limits(json_text, file, {}, std::size_t{64} << 20);
  json root;
  try {
    root = json::parse(json_text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number too large
    throw Error(file, {}, std::string("not valid JSON: ") + e.what());
  }
  // (path, preset) for every preset in the file.
  std::vector<std::pair<std::string, const json*>> presets;
  if (root.is_array()) {
    for (std::size_t i = 0; i < root.size(); ++i) presets.emplace_back(element("", i), &root[i]);
  } else if (root.is_object()) {
    presets.emplace_back("", &root);
  } else {
    throw Error(file, {}, "expected a preset object or an array of presets");
  }
  if (presets.empty()) throw Error(file, {}, "the file holds no preset");
  std::string names;
  for (const auto& [path, p] : presets) {
    if (!p->is_object()) throw Error(file, path, "expected a preset object");
    const bool named = p->contains("Name") && (*p)["Name"].is_string();
    if (named) names += (names.empty() ? "" : ", ") + (*p)["Name"].get<std::string>();
    const bool chosen = name.empty() ? p->contains("RGBPoints")
                                     : named && (*p)["Name"].get<std::string>() == name;
    if (chosen) return PresetReader(*p, path, file).read();
  }
  if (!name.empty())
    throw Error(file, "Name", "no preset named '" + name + "' (the file has: " + names + ")");
  // No preset has RGBPoints: let the reader name what the first one has instead.
  return PresetReader(*presets.front().second, presets.front().first, file).read();
}

Document import_paraview_preset_file(const std::filesystem::path& path, const std::string& name) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path.string(), "", "no such preset file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw Error(path.string(), "", "cannot read the file size: " + ec.message());
  if (size > (std::uintmax_t{64} << 20)) throw Error(path.string(), "", "a preset file over 64 MiB is not a preset file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string(), "", "cannot open the file");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw Error(path.string(), "", "cannot read the file");
  return import_paraview_preset(text, path.string(), name);
}

}  // namespace volsig::tf
