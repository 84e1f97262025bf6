// SPDX-License-Identifier: MIT
// TF documents as JSON (docs/TF_FORMAT.md, schema "volsig-tf", version 1). Writing puts
// every member explicitly, in one fixed order, so a saved file diffs cleanly and an edit's
// JSON Patch paths are stable; reading is strict (unknown members, wrong types and missing
// members are errors with their JSON path) and never guesses.
#include "document_json.hpp"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <limits>
#include <system_error>

#include "json_read.hpp"
#include "json_text.hpp"
#include "volsig/error.hpp"
#include "volsig/tf/document.hpp"

namespace volsig::tf {

namespace detail {

namespace {

constexpr const char* kSchema = "volsig-tf";

// Names for the "expected one of …" messages, from the enums' own name functions.
// The TF quantities are the first four (a space is never over time).
constexpr int kQuantities = 4;
static_assert(kQuantities == static_cast<int>(Quantity::time), "time is the last Quantity");

template <typename E, typename F>
std::string choices(int n, F name) {
  std::string out;
  for (int i = 0; i < n; ++i) {
    if (i > 0) out += ", ";
    out += name(static_cast<E>(i));
  }
  return out;
}

// "a, b, c" from one of the layer's name tables (tf.hpp).
template <typename Row>
std::string choices(std::span<const Row> rows) {
  std::string out;
  for (const Row& r : rows) {
    if (!out.empty()) out += ", ";
    out += r.name;
  }
  return out;
}

// --- writing ------------------------------------------------------------------------------

json pairs_to_json(const std::vector<std::pair<double, double>>& points) {
  json out = json::array();
  for (const auto& [x, y] : points) out.push_back(json::array({x, y}));
  return out;
}

}  // namespace

json space_to_json(const Space& s) {
  json axes = json::array();
  for (const auto& a : s.axes)
    axes.push_back(json{
        {"quantity", quantity_name(a.quantity)}, {"min", a.min}, {"max", a.max}, {"bins", a.bins}});
  return json{{"id", s.id}, {"axes", std::move(axes)}};
}

namespace {

json range_map_to_json(const RangeMap& m) {
  json out{{"kind", range_map_kind_name(m.kind)}};
  if (m.kind != RangeMap::Kind::identity) out["points"] = pairs_to_json(m.points);
  return out;
}

json curve_to_json(const TransitionCurve& c) {
  json out{{"kind", curve_kind_name(c.kind)}};
  if (c.kind == TransitionCurve::Kind::monotone) out["points"] = pairs_to_json(c.points);
  return out;
}

void body_to_json(const Curve1D& c, int, json& out) {
  out["kind"] = "curve";
  json colour = json::array(), opacity = json::array();
  for (const auto& p : c.colour)
    colour.push_back(
        json::array({p.x, float_to_json(p.r), float_to_json(p.g), float_to_json(p.b)}));
  for (const auto& p : c.opacity) opacity.push_back(json::array({p.x, float_to_json(p.a)}));
  out["colour"] = std::move(colour);
  out["opacity"] = std::move(opacity);
}
void body_to_json(const WidgetSet& w, int dims, json& out) {
  out["kind"] = "widgets";
  json widgets = json::array();
  for (const auto& x : w.widgets) widgets.push_back(widget_to_json(x, dims));
  out["widgets"] = std::move(widgets);
}
void body_to_json(const SampledTF& s, int, json& out) {
  out["kind"] = "sampled";
  json values = json::array();
  for (const auto& v : s.values)
    for (float c : {v.r, v.g, v.b, v.a}) values.push_back(float_to_json(c));
  out["values"] = std::move(values);
}

}  // namespace

json tf_to_json(const Document& doc, const TransferFunction& tf) {
  json out{{"id", tf.id}, {"space", tf.space}, {"name", tf.name}};
  const Space* s = doc.find_space(tf.space);
  const int dims = s != nullptr && s->dims() >= 1 && s->dims() <= 3 ? s->dims() : 3;
  std::visit([&](const auto& body) { body_to_json(body, dims, out); }, tf.body);
  return out;
}

json ensemble_to_json(const Ensemble& e) {
  json members = json::array();
  for (const auto& m : e.members)
    members.push_back(json{{"ref", m.ref}, {"weight", m.weight}, {"op", operator_name(m.op)}});
  return json{{"id", e.id}, {"space", e.space}, {"name", e.name}, {"members", std::move(members)}};
}

namespace {

json timeline_to_json(const Timeline& t) {
  json keys = json::array(), curves = json::array();
  for (const auto& k : t.keys) {
    json key{{"time", k.time}, {"ref", k.ref}};
    if (k.range_map) key["range_map"] = range_map_to_json(*k.range_map);
    keys.push_back(std::move(key));
  }
  for (const auto& c : t.curves) curves.push_back(curve_to_json(c));
  return json{{"space", t.space}, {"keys", std::move(keys)}, {"curves", std::move(curves)}};
}

// --- reading ------------------------------------------------------------------------------

std::vector<std::pair<double, double>> pairs_from_json(const json& j, const std::string& path) {
  std::vector<std::pair<double, double>> out;
  as_array(j, path);
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string p = index_path(path, i);
    const json& e = as_tuple(j[i], p, 2, "[x, y]");
    out.emplace_back(as_number(e[0], index_path(p, 0)), as_number(e[1], index_path(p, 1)));
  }
  return out;
}

Space space_from_json(const json& j, const std::string& path) {
  const Obj o(j, path);
  o.only({"id", "axes"});
  Space s{.id = o.string("id"), .axes = {}};
  const json& axes = o.array("axes");
  for (std::size_t i = 0; i < axes.size(); ++i) {
    const Obj a(axes[i], index_path(o.at("axes"), i));
    a.only({"quantity", "min", "max", "bins"});
    const std::string q = a.string("quantity");
    const auto quantity = parse_quantity(q);
    if (!quantity || *quantity == Quantity::time)
      throw Error(
          {}, a.at("quantity"),
          "unknown quantity '" + q + "' (" + choices<Quantity>(kQuantities, quantity_name) + ")");
    const json& bins = a.need("bins");
    if (!bins.is_number_integer()) throw Error({}, a.at("bins"), "expected an integer");
    const auto n = bins.get<std::int64_t>();
    // Out-of-int values cannot be valid; validate() states the real range.
    const int clamped = n < 0
                            ? -1
                            : (n > std::numeric_limits<int>::max() ? std::numeric_limits<int>::max()
                                                                   : static_cast<int>(n));
    s.axes.push_back(
        {.quantity = *quantity, .min = a.number("min"), .max = a.number("max"), .bins = clamped});
  }
  return s;
}

RangeMap range_map_from_json(const json& j, const std::string& path) {
  const Obj o(j, path);
  const std::string kind = o.string("kind");
  RangeMap m;
  const auto k = parse_range_map_kind(kind);
  if (!k)
    throw Error({}, o.at("kind"),
                "unknown range map kind '" + kind + "' (" + choices(range_map_kind_registry()) + ")");
  m.kind = *k;
  if (m.kind == RangeMap::Kind::identity) {
    o.only({"kind"});
  } else {
    o.only({"kind", "points"});
    m.points = pairs_from_json(o.need("points"), o.at("points"));
  }
  return m;
}

TransitionCurve curve_from_json(const json& j, const std::string& path) {
  const Obj o(j, path);
  const std::string kind = o.string("kind");
  const auto k = parse_curve_kind(kind);
  if (!k)
    throw Error({}, o.at("kind"),
                "unknown curve kind '" + kind + "' (" +
                    choices(curve_kind_registry()) + ")");
  TransitionCurve c{.kind = *k, .points = {}};
  if (c.kind == TransitionCurve::Kind::monotone) {
    o.only({"kind", "points"});
    c.points = pairs_from_json(o.need("points"), o.at("points"));
  } else {
    o.only({"kind"});
  }
  return c;
}

std::array<double, 3> axes_from_json(const json& j, const std::string& path, int dims,
                                     double unused) {
  as_tuple(j, path, static_cast<std::size_t>(dims),
           std::to_string(dims) + " numbers (one per axis of the space)");
  std::array<double, 3> out{unused, unused, unused};
  for (int i = 0; i < dims; ++i) out[i] = as_number(j[i], index_path(path, i));
  return out;
}

Widget widget_from_json(const json& j, const std::string& path, int dims) {
  const Obj o(j, path);
  o.only({"shape", "centre", "half", "colour", "opacity", "softness"});
  const std::string shape = o.string("shape");
  const auto s = parse_widget_shape(shape);
  if (!s)
    throw Error({}, o.at("shape"),
                "unknown widget shape '" + shape + "' (" +
                    choices(widget_shape_registry()) + ")");
  Widget w;
  w.shape = *s;
  w.centre = axes_from_json(o.need("centre"), o.at("centre"), dims, 0);
  w.half = axes_from_json(o.need("half"), o.at("half"), dims, 1);
  const json& c = as_tuple(o.need("colour"), o.at("colour"), 3, "[r, g, b]");
  w.colour = {as_float(c[0], index_path(o.at("colour"), 0)),
              as_float(c[1], index_path(o.at("colour"), 1)),
              as_float(c[2], index_path(o.at("colour"), 2)), o.channel("opacity")};
  w.softness = o.number_or("softness", 0.5);
  return w;
}

Curve1D curve1d_from_json(const Obj& o) {
  o.only({"id", "space", "name", "kind", "colour", "opacity"});
  Curve1D c;
  const json& colour = o.array("colour");
  for (std::size_t i = 0; i < colour.size(); ++i) {
    const std::string p = index_path(o.at("colour"), i);
    const json& e = as_tuple(colour[i], p, 4, "[x, r, g, b]");
    c.colour.push_back({.x = as_number(e[0], index_path(p, 0)),
                        .r = as_float(e[1], index_path(p, 1)),
                        .g = as_float(e[2], index_path(p, 2)),
                        .b = as_float(e[3], index_path(p, 3))});
  }
  const json& opacity = o.array("opacity");
  for (std::size_t i = 0; i < opacity.size(); ++i) {
    const std::string p = index_path(o.at("opacity"), i);
    const json& e = as_tuple(opacity[i], p, 2, "[x, a]");
    c.opacity.push_back(
        {.x = as_number(e[0], index_path(p, 0)), .a = as_float(e[1], index_path(p, 1))});
  }
  return c;
}

WidgetSet widgets_from_json(const Obj& o, const std::vector<Space>& spaces,
                            const std::string& space) {
  o.only({"id", "space", "name", "kind", "widgets"});
  const Space* s = nullptr;
  for (const auto& x : spaces)
    if (x.id == space) s = &x;
  // The widgets' arrays have one entry per axis, so the space must be known here.
  if (s == nullptr) throw Error({}, o.at("space"), "unknown space '" + space + "'");
  if (s->dims() < 1 || s->dims() > 3)
    throw Error({}, o.at("space"),
                "widgets need a 2D or 3D space; '" + space + "' has " + std::to_string(s->dims()) +
                    " axes");
  WidgetSet w;
  const json& list = o.array("widgets");
  for (std::size_t i = 0; i < list.size(); ++i)
    w.widgets.push_back(widget_from_json(list[i], index_path(o.at("widgets"), i), s->dims()));
  return w;
}

SampledTF sampled_from_json(const Obj& o) {
  o.only({"id", "space", "name", "kind", "values"});
  const json& v = o.array("values");
  if (v.size() % 4 != 0)
    throw Error({}, o.at("values"),
                "expected r, g, b, a per bin (a multiple of 4 numbers), got " +
                    std::to_string(v.size()) + " numbers");
  SampledTF s;
  s.values.reserve(v.size() / 4);
  for (std::size_t i = 0; i < v.size(); i += 4) {
    Rgba c;
    float* ch[] = {&c.r, &c.g, &c.b, &c.a};
    for (std::size_t k = 0; k < 4; ++k)
      *ch[k] = as_float(v[i + k], index_path(o.at("values"), i + k));
    s.values.push_back(c);
  }
  return s;
}

TransferFunction tf_from_json(const json& j, const std::string& path,
                              const std::vector<Space>& spaces) {
  const Obj o(j, path);
  TransferFunction tf{.id = o.string("id"),
                      .space = o.string("space"),
                      .name = o.string_or("name", ""),
                      .body = {}};
  const std::string kind = o.string("kind");
  if (kind == "curve")
    tf.body = curve1d_from_json(o);
  else if (kind == "widgets")
    tf.body = widgets_from_json(o, spaces, tf.space);
  else if (kind == "sampled")
    tf.body = sampled_from_json(o);
  else
    throw Error({}, o.at("kind"), "unknown TF kind '" + kind + "' (curve, widgets, sampled)");
  return tf;
}

Ensemble ensemble_from_json(const json& j, const std::string& path) {
  const Obj o(j, path);
  o.only({"id", "space", "name", "members"});
  Ensemble e{.id = o.string("id"),
             .space = o.string("space"),
             .name = o.string_or("name", ""),
             .members = {}};
  const json& members = o.array("members");
  for (std::size_t i = 0; i < members.size(); ++i) {
    const Obj m(members[i], index_path(o.at("members"), i));
    m.only({"ref", "weight", "op"});
    Member member{.ref = m.string("ref"), .weight = m.number_or("weight", 1), .op = Operator::add};
    if (m.find("op") != nullptr) {
      const std::string name = m.string("op");
      const auto op = parse_operator(name);
      if (!op)
        throw Error({}, m.at("op"),
                    "unknown operator '" + name + "' (" +
                        choices(operator_registry()) + ")");
      member.op = *op;
    }
    e.members.push_back(std::move(member));
  }
  return e;
}

Timeline timeline_from_json(const json& j, const std::string& path) {
  const Obj o(j, path);
  o.only({"space", "keys", "curves"});
  Timeline t{.space = o.string("space"), .keys = {}, .curves = {}};
  const json& keys = o.array("keys");
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const Obj k(keys[i], index_path(o.at("keys"), i));
    k.only({"time", "ref", "range_map"});
    Key key{.time = k.number("time"), .ref = k.string("ref"), .range_map = std::nullopt};
    if (const json* r = k.find("range_map"))
      key.range_map = range_map_from_json(*r, k.at("range_map"));
    t.keys.push_back(std::move(key));
  }
  const json& curves = o.array("curves");
  for (std::size_t i = 0; i < curves.size(); ++i)
    t.curves.push_back(curve_from_json(curves[i], index_path(o.at("curves"), i)));
  return t;
}

void check_header(const Obj& o) {
  const std::string schema = o.string("schema");
  if (schema != kSchema)
    throw Error({}, "schema", "expected \"" + std::string(kSchema) + "\", got \"" + schema + "\"");
  const json& v = o.need("version");
  if (!v.is_number_integer()) throw Error({}, "version", "expected an integer");
  const auto version = v.get<std::int64_t>();
  if (version > kSchemaVersion)
    throw Error({}, "version",
                std::to_string(version) + " is newer than this volsig (" +
                    std::to_string(kSchemaVersion) + ")");
  if (version != kSchemaVersion)
    throw Error({}, "version",
                "expected " + std::to_string(kSchemaVersion) + ", got " + std::to_string(version));
}

}  // namespace

json float_to_json(float f) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, f);  // shortest round-trip for float
  double d = f;
  if (r.ec == std::errc{}) {
    double shortest = 0;
    const auto back = std::from_chars(buf, r.ptr, shortest);
    // Reading the decimal as a double and rounding to float could in principle land on the
    // other float next to a rounding midpoint; then keep the exact value.
    if (back.ec == std::errc{} && static_cast<float>(shortest) == f) d = shortest;
  }
  return d;
}

json widget_to_json(const Widget& w, int dims) {
  json centre = json::array(), half = json::array();
  for (int i = 0; i < dims; ++i) {
    centre.push_back(w.centre[i]);
    half.push_back(w.half[i]);
  }
  return json{{"shape", widget_shape_name(w.shape)},
              {"centre", std::move(centre)},
              {"half", std::move(half)},
              {"colour", json::array({float_to_json(w.colour.r), float_to_json(w.colour.g),
                                      float_to_json(w.colour.b)})},
              {"opacity", float_to_json(w.colour.a)},
              {"softness", w.softness}};
}

json document_to_json(const Document& doc) {
  json j{{"schema", kSchema}, {"version", kSchemaVersion}, {"name", doc.name}};
  json spaces = json::array(), tfs = json::array(), ensembles = json::array();
  for (const auto& s : doc.spaces) spaces.push_back(space_to_json(s));
  for (const auto& tf : doc.tfs) tfs.push_back(tf_to_json(doc, tf));
  for (const auto& e : doc.ensembles) ensembles.push_back(ensemble_to_json(e));
  j["spaces"] = std::move(spaces);
  j["tfs"] = std::move(tfs);
  j["ensembles"] = std::move(ensembles);
  if (doc.timeline) j["timeline"] = timeline_to_json(*doc.timeline);
  if (doc.range_map) j["range_map"] = range_map_to_json(*doc.range_map);
  j["output"] = doc.output;
  return j;
}

Document document_from_json(const json& j) {
  const Obj o(j, "");
  check_header(o);
  o.only({"schema", "version", "name", "spaces", "tfs", "ensembles", "timeline", "range_map",
          "output", "history"});
  Document doc;
  doc.name = o.string_or("name", "");
  const json& spaces = o.array("spaces");
  for (std::size_t i = 0; i < spaces.size(); ++i)
    doc.spaces.push_back(space_from_json(spaces[i], index_path("spaces", i)));
  const json& tfs = o.array("tfs");
  for (std::size_t i = 0; i < tfs.size(); ++i)
    doc.tfs.push_back(tf_from_json(tfs[i], index_path("tfs", i), doc.spaces));
  const json& ensembles = o.array("ensembles");
  for (std::size_t i = 0; i < ensembles.size(); ++i)
    doc.ensembles.push_back(ensemble_from_json(ensembles[i], index_path("ensembles", i)));
  if (const json* t = o.find("timeline")) doc.timeline = timeline_from_json(*t, "timeline");
  if (const json* r = o.find("range_map")) doc.range_map = range_map_from_json(*r, "range_map");
  doc.output = o.string("output");
  return doc;
}

Document document_from_json_valid(const json& j) {
  Document doc = document_from_json(j);
  validate(doc);
  return doc;
}

}  // namespace detail

Document parse_document(const std::string& json_text, const std::string& file) {
  const detail::json j = detail::parse_json_text(json_text, file, "");
  try {
    return detail::document_from_json_valid(j);
  } catch (const Error& e) {
    throw e.with_file(file);
  }
}

std::string serialise_document(const Document& doc) {
  return detail::pretty(detail::document_to_json(doc));
}

}  // namespace volsig::tf
