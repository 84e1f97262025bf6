// SPDX-License-Identifier: MIT
// validate(): everything a TF document must satisfy before it is baked or accepted as an
// edit (docs/TF_FORMAT.md, "Constraints"). The first problem found throws volsig::Error
// whose field is the JSON path of the offending member, so the CLI and the browser
// designer can point at it. Checks run in document order: spaces, ids, TFs, ensembles
// (then cycles), timeline, range map, output.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <set>

#include "json_read.hpp"
#include "volsig/error.hpp"
#include "volsig/tf/model.hpp"

namespace volsig::tf {

namespace {

using detail::index_path;
using detail::member_path;

constexpr int kMaxBins = 4096;  // per axis: a 4096² float RGBA table is already 256 MiB
constexpr const char* kSpaceKinds = "value, value-gradmag, value-d2, value-cov, value-gradmag-d2";

std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

void check_finite(double v, const std::string& path) {
  if (!std::isfinite(v)) throw Error({}, path, "must be finite");
}
void check_unit(double v, const std::string& path) {
  if (!(v >= 0 && v <= 1)) throw Error({}, path, "must be in [0, 1]");
}

std::string axes_word(int n) { return std::to_string(n) + (n == 1 ? " axis" : " axes"); }

void check_space(const Space& s, const std::string& path) {
  const std::string axes = member_path(path, "axes");
  if (s.axes.empty() || s.axes.size() > 3)
    throw Error({}, axes, "expected 1 to 3 axes, got " + std::to_string(s.axes.size()));
  if (s.axes[0].quantity != Quantity::value)
    throw Error({}, member_path(index_path(axes, 0), "quantity"), "the first axis must be value");
  if (!parse_space_kind(s.kind()))
    throw Error({}, axes, "'" + s.kind() + "' is not a space kind (" + kSpaceKinds + ")");
  for (std::size_t i = 0; i < s.axes.size(); ++i) {
    const auto& a = s.axes[i];
    const std::string p = index_path(axes, i);
    check_finite(a.min, member_path(p, "min"));
    check_finite(a.max, member_path(p, "max"));
    if (!(a.min < a.max))
      throw Error({}, member_path(p, "max"), "must be > min (" + num(a.min) + ")");
    if (a.bins < 1 || a.bins > kMaxBins)
      throw Error({}, member_path(p, "bins"), "must be in [1, " + std::to_string(kMaxBins) + "]");
  }
}

// Space ids, and node ids (TFs and ensembles share one namespace with "timeline").
void check_ids(const Document& doc) {
  std::map<std::string, std::string> seen;  // id → path of its first use
  for (std::size_t i = 0; i < doc.spaces.size(); ++i) {
    const std::string p = member_path(index_path("spaces", i), "id");
    if (doc.spaces[i].id.empty()) throw Error({}, p, "must not be empty");
    if (const auto [it, fresh] = seen.emplace(doc.spaces[i].id, p); !fresh)
      throw Error({}, p, "duplicate space id '" + doc.spaces[i].id + "' (also " + it->second + ")");
  }
  seen.clear();
  auto node = [&](const std::string& id, const std::string& p) {
    if (id.empty()) throw Error({}, p, "must not be empty");
    if (id == kTimelineId) throw Error({}, p, "'timeline' is reserved for the document's timeline");
    if (const auto [it, fresh] = seen.emplace(id, p); !fresh)
      throw Error({}, p, "duplicate id '" + id + "' (also " + it->second + ")");
  };
  for (std::size_t i = 0; i < doc.tfs.size(); ++i)
    node(doc.tfs[i].id, member_path(index_path("tfs", i), "id"));
  for (std::size_t i = 0; i < doc.ensembles.size(); ++i)
    node(doc.ensembles[i].id, member_path(index_path("ensembles", i), "id"));
}

const Space& space_at(const Document& doc, const std::string& id, const std::string& path) {
  const Space* s = doc.find_space(id);
  if (s == nullptr) throw Error({}, path, "unknown space '" + id + "'");
  return *s;
}

// Point lists sorted by x (equal x allowed: a step), channels in [0, 1].
template <typename Point, typename Channels>
void check_points(const std::vector<Point>& points, const std::string& path, Channels channels) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string p = index_path(path, i);
    check_finite(points[i].x, index_path(p, 0));
    if (i > 0 && points[i].x < points[i - 1].x)
      throw Error({}, index_path(p, 0),
                  "must be ≥ the previous point's x (" + num(points[i - 1].x) + ")");
    const auto ch = channels(points[i]);
    for (std::size_t c = 0; c < ch.size(); ++c) check_unit(ch[c], index_path(p, c + 1));
  }
}

void check_body(const Curve1D& c, const Space&, const std::string& path) {
  check_points(c.colour, member_path(path, "colour"), [](const ColourPoint& p) {
    return std::array<float, 3>{p.r, p.g, p.b};
  });
  check_points(c.opacity, member_path(path, "opacity"),
               [](const OpacityPoint& p) { return std::array<float, 1>{p.a}; });
}

void check_widget(const Widget& w, int dims, const std::string& path) {
  for (int i = 0; i < 3; ++i) {
    const std::string c = index_path(member_path(path, "centre"), i);
    const std::string h = index_path(member_path(path, "half"), i);
    if (i < dims) {
      check_finite(w.centre[i], c);
      check_finite(w.half[i], h);
      if (!(w.half[i] > 0)) throw Error({}, h, "must be > 0");
    } else {
      // Unused axes hold fixed values, so the JSON (which omits them) round-trips.
      if (w.centre[i] != 0) throw Error({}, c, "must be 0: the space has " + axes_word(dims));
      if (w.half[i] != 1) throw Error({}, h, "must be 1: the space has " + axes_word(dims));
    }
  }
  const std::string colour = member_path(path, "colour");
  check_unit(w.colour.r, index_path(colour, 0));
  check_unit(w.colour.g, index_path(colour, 1));
  check_unit(w.colour.b, index_path(colour, 2));
  check_unit(w.colour.a, member_path(path, "opacity"));
  check_unit(w.softness, member_path(path, "softness"));
}

void check_body(const WidgetSet& ws, const Space& s, const std::string& path) {
  const std::string list = member_path(path, "widgets");
  for (std::size_t i = 0; i < ws.widgets.size(); ++i)
    check_widget(ws.widgets[i], s.dims(), index_path(list, i));
}

void check_body(const SampledTF& t, const Space& s, const std::string& path) {
  std::size_t n = 1;
  std::string shape;
  for (const auto& a : s.axes) {
    n *= static_cast<std::size_t>(a.bins);
    shape += (shape.empty() ? "" : "×") + std::to_string(a.bins);
  }
  const std::string values = member_path(path, "values");
  if (t.values.size() != n)
    throw Error({}, values,
                "expected " + std::to_string(n) + " RGBA entries (" + std::to_string(4 * n) +
                    " numbers) for the space's " + shape + " bins, got " +
                    std::to_string(t.values.size()));
  for (std::size_t i = 0; i < n; ++i) {
    const Rgba& v = t.values[i];
    const float ch[] = {v.r, v.g, v.b, v.a};
    for (std::size_t c = 0; c < 4; ++c) check_unit(ch[c], index_path(values, 4 * i + c));
  }
}

void check_tf(const Document& doc, const TransferFunction& tf, const std::string& path) {
  const std::string sp = member_path(path, "space");
  const Space& s = space_at(doc, tf.space, sp);
  if (std::holds_alternative<Curve1D>(tf.body) && s.dims() != 1)
    throw Error({}, sp, "a curve needs a 1D space; '" + s.id + "' has " + axes_word(s.dims()));
  if (std::holds_alternative<WidgetSet>(tf.body) && s.dims() < 2)
    throw Error({}, sp, "widgets need a 2D or 3D space; '" + s.id + "' has " + axes_word(s.dims()));
  std::visit([&](const auto& body) { check_body(body, s, path); }, tf.body);
}

// The space of a TF or ensemble, or nullptr when `ref` names neither.
const Space* node_space(const Document& doc, const std::string& ref) {
  if (const TransferFunction* tf = doc.find_tf(ref)) return doc.find_space(tf->space);
  if (const Ensemble* e = doc.find_ensemble(ref)) return doc.find_space(e->space);
  return nullptr;
}

// A node can be combined into a space when its axes are a subset (extrusion) or a
// superset (reduction) of the space's, by quantity (METHODS.md §7).
void check_ref(const Document& doc, const std::string& ref, const Space& into,
               const std::string& path) {
  if (doc.find_tf(ref) == nullptr && doc.find_ensemble(ref) == nullptr)
    throw Error({}, path, "unknown TF or ensemble '" + ref + "'");
  const Space* from = node_space(doc, ref);
  if (from == nullptr) return;  // that node's own check reports its space
  std::set<Quantity> a, b;
  for (const auto& x : from->axes) a.insert(x.quantity);
  for (const auto& x : into.axes) b.insert(x.quantity);
  const bool subset = std::includes(b.begin(), b.end(), a.begin(), a.end());
  const bool superset = std::includes(a.begin(), a.end(), b.begin(), b.end());
  if (!subset && !superset)
    throw Error({}, path, "cannot combine space " + from->kind() + " into " + into.kind());
}

void check_ensembles(const Document& doc) {
  for (std::size_t i = 0; i < doc.ensembles.size(); ++i)
    space_at(doc, doc.ensembles[i].space, member_path(index_path("ensembles", i), "space"));
  for (std::size_t i = 0; i < doc.ensembles.size(); ++i) {
    const Ensemble& e = doc.ensembles[i];
    const std::string path = index_path("ensembles", i);
    const Space& s = *doc.find_space(e.space);
    const std::string members = member_path(path, "members");
    if (e.members.empty()) throw Error({}, members, "must have at least 1 member");
    for (std::size_t m = 0; m < e.members.size(); ++m) {
      const std::string p = index_path(members, m);
      check_ref(doc, e.members[m].ref, s, member_path(p, "ref"));
      check_finite(e.members[m].weight, member_path(p, "weight"));
      if (!(e.members[m].weight >= 0)) throw Error({}, member_path(p, "weight"), "must be ≥ 0");
    }
  }
}

// Depth-first search over ensemble → ensemble references; `stack` holds the indices on
// the current path, `done` the ensembles already known to reach no cycle.
void find_cycle(const Document& doc, std::size_t e, std::vector<std::size_t>& stack,
                std::vector<bool>& done) {
  stack.push_back(e);
  const auto& members = doc.ensembles[e].members;
  for (std::size_t m = 0; m < members.size(); ++m) {
    std::size_t next = doc.ensembles.size();
    for (std::size_t k = 0; k < doc.ensembles.size(); ++k)
      if (doc.ensembles[k].id == members[m].ref) next = k;
    if (next == doc.ensembles.size() || done[next]) continue;
    const auto on_stack = std::find(stack.begin(), stack.end(), next);
    if (on_stack != stack.end()) {
      std::string cycle;
      for (auto it = on_stack; it != stack.end(); ++it) cycle += doc.ensembles[*it].id + " → ";
      cycle += doc.ensembles[next].id;
      throw Error(
          {}, member_path(index_path(member_path(index_path("ensembles", e), "members"), m), "ref"),
          "cycle " + cycle);
    }
    find_cycle(doc, next, stack, done);
  }
  stack.pop_back();
  done[e] = true;
}

void check_timeline(const Document& doc, const Timeline& t) {
  const Space& s = space_at(doc, t.space, "timeline.space");
  if (t.keys.empty()) throw Error({}, "timeline.keys", "must have at least 1 key");
  for (std::size_t i = 0; i < t.keys.size(); ++i) {
    const std::string p = index_path("timeline.keys", i);
    check_finite(t.keys[i].time, member_path(p, "time"));
    if (i > 0 && !(t.keys[i].time > t.keys[i - 1].time))
      throw Error({}, member_path(p, "time"),
                  "must be > the previous key's time (" + num(t.keys[i - 1].time) + ")");
    check_ref(doc, t.keys[i].ref, s, member_path(p, "ref"));
    if (t.keys[i].range_map) t.keys[i].range_map->validate(member_path(p, "range_map"));
  }
  const std::size_t want = t.keys.size() - 1;
  if (t.curves.size() != want)
    throw Error({}, "timeline.curves",
                "expected " + std::to_string(want) + (want == 1 ? " curve" : " curves") +
                    " (one between each pair of keys), got " + std::to_string(t.curves.size()));
  for (std::size_t i = 0; i < t.curves.size(); ++i) {
    t.curves[i].validate(index_path("timeline.curves", i));
  }
}

void check_output(const Document& doc) {
  if (doc.output.empty()) {
    if (!doc.tfs.empty()) throw Error({}, "output", "must name a TF, an ensemble or \"timeline\"");
    return;
  }
  if (doc.output == kTimelineId) {
    if (!doc.timeline)
      throw Error({}, "output", "is \"timeline\" but the document has no timeline");
    return;
  }
  if (doc.find_tf(doc.output) == nullptr && doc.find_ensemble(doc.output) == nullptr)
    throw Error({}, "output", "unknown TF or ensemble '" + doc.output + "'");
}

}  // namespace

void validate(const Document& doc) {
  check_ids(doc);
  for (std::size_t i = 0; i < doc.spaces.size(); ++i)
    check_space(doc.spaces[i], index_path("spaces", i));
  for (std::size_t i = 0; i < doc.tfs.size(); ++i) check_tf(doc, doc.tfs[i], index_path("tfs", i));
  check_ensembles(doc);
  std::vector<std::size_t> stack;
  std::vector<bool> done(doc.ensembles.size(), false);
  for (std::size_t e = 0; e < doc.ensembles.size(); ++e)
    if (!done[e]) find_cycle(doc, e, stack, done);
  if (doc.timeline) check_timeline(doc, *doc.timeline);
  if (doc.range_map) doc.range_map->validate("range_map");
  check_output(doc);
}

}  // namespace volsig::tf
