// SPDX-License-Identifier: MIT
// JSON Patches for common edits (tf/document.hpp, docs/TF_FORMAT.md "Edits and history"):
// each is one RFC 6902 operation whose path is the member's place in the document's
// current layout (/tfs/2/widgets/0/centre). Ids that name nothing are volsig::Error here,
// before a patch exists; whether the edit leaves a valid document is Editor::apply's
// question.
#include <algorithm>

#include "document_json.hpp"
#include "volsig/error.hpp"
#include "volsig/tf/document.hpp"

namespace volsig::tf::patch {

namespace {

using detail::json;

std::string one_op(const char* op, const std::string& path, json value) {
  return json::array({json{{"op", op}, {"path", path}, {"value", std::move(value)}}}).dump();
}

std::size_t tf_index(const Document& doc, std::string_view id) {
  for (std::size_t i = 0; i < doc.tfs.size(); ++i)
    if (doc.tfs[i].id == id) return i;
  throw Error({}, {}, "unknown TF '" + std::string(id) + "'");
}

std::size_t ensemble_index(const Document& doc, std::string_view id) {
  for (std::size_t i = 0; i < doc.ensembles.size(); ++i)
    if (doc.ensembles[i].id == id) return i;
  throw Error({}, {}, "unknown ensemble '" + std::string(id) + "'");
}

template <typename Body>
const Body& body_of(const Document& doc, std::size_t tf, const char* what) {
  const auto* b = std::get_if<Body>(&doc.tfs[tf].body);
  if (b == nullptr) throw Error({}, {}, "TF '" + doc.tfs[tf].id + "' is not " + what);
  return *b;
}

void check_index(std::size_t index, std::size_t size, const std::string& what) {
  if (index >= size)
    throw Error({}, {},
                what + " " + std::to_string(index) + " does not exist (there are " +
                    std::to_string(size) + ")");
}

int dims_of(const Document& doc, std::size_t tf) {
  const Space* s = doc.find_space(doc.tfs[tf].space);
  if (s == nullptr) throw Error({}, {}, "unknown space '" + doc.tfs[tf].space + "'");
  return std::clamp(s->dims(), 1, 3);
}

std::string tf_path(std::size_t tf, const std::string& rest) {
  return "/tfs/" + std::to_string(tf) + "/" + rest;
}

std::string member_path(const Document& doc, std::string_view ensemble, std::size_t member,
                        const char* key) {
  const std::size_t e = ensemble_index(doc, ensemble);
  check_index(member, doc.ensembles[e].members.size(), "member");
  return "/ensembles/" + std::to_string(e) + "/members/" + std::to_string(member) + "/" + key;
}

}  // namespace

std::string set_weight(const Document& doc, std::string_view ensemble, std::size_t member,
                       double weight) {
  return one_op("replace", member_path(doc, ensemble, member, "weight"), weight);
}

std::string set_operator(const Document& doc, std::string_view ensemble, std::size_t member,
                         Operator op) {
  return one_op("replace", member_path(doc, ensemble, member, "op"), operator_name(op));
}

std::string add_widget(const Document& doc, std::string_view tf, const Widget& w) {
  const std::size_t i = tf_index(doc, tf);
  body_of<WidgetSet>(doc, i, "a widget TF");
  return one_op("add", tf_path(i, "widgets/-"), detail::widget_to_json(w, dims_of(doc, i)));
}

std::string remove_widget(const Document& doc, std::string_view tf, std::size_t index) {
  const std::size_t i = tf_index(doc, tf);
  check_index(index, body_of<WidgetSet>(doc, i, "a widget TF").widgets.size(), "widget");
  return json::array(
             {json{{"op", "remove"}, {"path", tf_path(i, "widgets/" + std::to_string(index))}}})
      .dump();
}

std::string move_widget(const Document& doc, std::string_view tf, std::size_t index,
                        const std::array<double, 3>& centre) {
  const std::size_t i = tf_index(doc, tf);
  check_index(index, body_of<WidgetSet>(doc, i, "a widget TF").widgets.size(), "widget");
  json c = json::array();
  for (int k = 0; k < dims_of(doc, i); ++k) c.push_back(centre[k]);
  return one_op("replace", tf_path(i, "widgets/" + std::to_string(index) + "/centre"),
                std::move(c));
}

// Inserted after the points with x ≤ p.x, so the list stays sorted.
std::string add_opacity_point(const Document& doc, std::string_view tf, OpacityPoint p) {
  const std::size_t i = tf_index(doc, tf);
  const auto& pts = body_of<Curve1D>(doc, i, "a curve").opacity;
  const auto at = std::upper_bound(pts.begin(), pts.end(), p.x,
                                   [](double x, const OpacityPoint& q) { return x < q.x; });
  return one_op("add", tf_path(i, "opacity/" + std::to_string(at - pts.begin())),
                json::array({p.x, detail::float_to_json(p.a)}));
}

std::string move_opacity_point(const Document& doc, std::string_view tf, std::size_t index,
                               OpacityPoint p) {
  const std::size_t i = tf_index(doc, tf);
  check_index(index, body_of<Curve1D>(doc, i, "a curve").opacity.size(), "opacity point");
  return one_op("replace", tf_path(i, "opacity/" + std::to_string(index)),
                json::array({p.x, detail::float_to_json(p.a)}));
}

std::string add_colour_point(const Document& doc, std::string_view tf, ColourPoint p) {
  const std::size_t i = tf_index(doc, tf);
  const auto& pts = body_of<Curve1D>(doc, i, "a curve").colour;
  const auto at = std::upper_bound(pts.begin(), pts.end(), p.x,
                                   [](double x, const ColourPoint& q) { return x < q.x; });
  return one_op("add", tf_path(i, "colour/" + std::to_string(at - pts.begin())),
                json::array({p.x, detail::float_to_json(p.r), detail::float_to_json(p.g),
                             detail::float_to_json(p.b)}));
}

std::string set_output(const Document& doc, std::string_view node) {
  const bool known = doc.find_tf(node) != nullptr || doc.find_ensemble(node) != nullptr ||
                     (node == kTimelineId && doc.timeline.has_value());
  if (!known) throw Error({}, {}, "unknown node '" + std::string(node) + "'");
  return one_op("replace", "/output", std::string(node));
}

}  // namespace volsig::tf::patch
