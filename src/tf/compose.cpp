// SPDX-License-Identifier: MIT
// Documents from documents: merging with id renaming, ensembles and timelines of the
// inputs' outputs (tf combine, tf keyframe).
#include <algorithm>

#include "volsig/error.hpp"
#include "volsig/tf/compose.hpp"

namespace volsig::tf {

namespace {

bool node_id_taken(const Document& d, const std::string& id) {
  return id == kTimelineId || d.find_tf(id) || d.find_ensemble(id);
}

// "ramp", "ramp-2", "ramp-3", … : the first that `taken` refuses.
template <class Taken>
std::string fresh_id(const std::string& base, Taken taken) {
  if (!taken(base)) return base;
  for (int n = 2;; ++n) {
    std::string id = base + "-" + std::to_string(n);
    if (!taken(id)) return id;
  }
}

const std::string& mapped(const std::vector<std::pair<std::string, std::string>>& map,
                          const std::string& id) {
  for (const auto& [from, to] : map)
    if (from == id) return to;
  return id;  // unresolved refs stay as they are; validate() reports them
}

}  // namespace

std::string merge(Document& into, const Document& from, const std::string& file) {
  if (from.output.empty()) throw Error(file, "output", "the document has no output to use");
  if (from.output == kTimelineId)
    throw Error(file, "output", "a timeline cannot be combined or key-framed; use a TF or an ensemble");

  std::vector<std::pair<std::string, std::string>> spaces, nodes;
  for (const Space& s : from.spaces) {
    const auto same = std::find_if(into.spaces.begin(), into.spaces.end(),
                                   [&](const Space& t) { return t.axes == s.axes; });
    if (same != into.spaces.end()) {
      spaces.emplace_back(s.id, same->id);
      continue;
    }
    Space copy = s;
    copy.id = fresh_id(s.id, [&](const std::string& id) { return into.find_space(id) != nullptr; });
    spaces.emplace_back(s.id, copy.id);
    into.spaces.push_back(std::move(copy));
  }
  // Node ids first, so that members referring to later nodes are renamed too.
  std::vector<std::string> claimed;
  const auto taken = [&](const std::string& id) {
    return node_id_taken(into, id) || std::find(claimed.begin(), claimed.end(), id) != claimed.end();
  };
  for (const TransferFunction& t : from.tfs) {
    nodes.emplace_back(t.id, fresh_id(t.id, taken));
    claimed.push_back(nodes.back().second);
  }
  for (const Ensemble& e : from.ensembles) {
    nodes.emplace_back(e.id, fresh_id(e.id, taken));
    claimed.push_back(nodes.back().second);
  }
  for (TransferFunction t : from.tfs) {
    t.id = mapped(nodes, t.id);
    t.space = mapped(spaces, t.space);
    into.tfs.push_back(std::move(t));
  }
  for (Ensemble e : from.ensembles) {
    e.id = mapped(nodes, e.id);
    e.space = mapped(spaces, e.space);
    for (Member& m : e.members) m.ref = mapped(nodes, m.ref);
    into.ensembles.push_back(std::move(e));
  }
  return mapped(nodes, from.output);
}

namespace {

const Space& find_space_by_id_or_kind(const Document& d, const std::string& name) {
  for (const Space& s : d.spaces)
    if (s.id == name) return s;
  for (const Space& s : d.spaces)
    if (s.kind() == name) return s;
  std::string known;
  for (const Space& s : d.spaces) known += (known.empty() ? "" : ", ") + s.id;
  throw Error("", "tf/combine/space", "no space '" + name + "' among the inputs' spaces (" + known + ")");
}

}  // namespace

Document combine_documents(const std::vector<Document>& inputs, const std::vector<Operator>& ops,
                           const std::vector<double>& weights, const std::string& space) {
  if (inputs.size() < 2) throw Error("", "inputs", "an ensemble needs at least two documents");
  if (!(ops.size() == 1 || ops.size() == inputs.size() - 1))
    throw Error("", "tf/combine/ops", "expected one operator, or one per input after the first (" +
                                std::to_string(inputs.size() - 1) + ")");
  if (!weights.empty() && weights.size() != inputs.size())
    throw Error("", "tf/combine/weights", "expected " + std::to_string(inputs.size()) + " weights, got " +
                                     std::to_string(weights.size()));
  Document out;
  std::vector<std::string> refs;
  for (const Document& d : inputs) refs.push_back(merge(out, d));
  Ensemble e;
  e.id = fresh_id("ensemble", [&](const std::string& id) { return node_id_taken(out, id); });
  e.space = space.empty() ? out.space_of(refs[0]).id : find_space_by_id_or_kind(out, space).id;
  for (std::size_t i = 0; i < refs.size(); ++i) {
    Member m{.ref = refs[i], .weight = weights.empty() ? 1.0 : weights[i]};
    if (i > 0) m.op = ops.size() == 1 ? ops[0] : ops[i - 1];
    e.members.push_back(std::move(m));
  }
  e.name = "ensemble of " + std::to_string(refs.size()) + " TFs";
  out.output = e.id;
  out.name = e.name;
  out.ensembles.push_back(std::move(e));
  out.range_map = inputs[0].range_map;
  validate(out);
  return out;
}

Document keyframe_documents(const std::vector<std::pair<double, Document>>& keys,
                            const std::vector<TransitionCurve>& curves) {
  if (keys.empty()) throw Error("", "tf/keyframe/keys", "a timeline needs at least one key");
  const std::size_t intervals = keys.size() - 1;
  if (intervals > 0 && !(curves.size() == 1 || curves.size() == intervals))
    throw Error("", "tf/keyframe/curves", "expected one curve, or one per interval (" + std::to_string(intervals) + ")");
  Document out;
  Timeline tl;
  for (const auto& [time, doc] : keys)
    tl.keys.push_back({.time = time, .ref = merge(out, doc), .range_map = doc.range_map});
  for (std::size_t i = 0; i < intervals; ++i) tl.curves.push_back(curves.size() == 1 ? curves[0] : curves[i]);
  tl.space = out.space_of(tl.keys[0].ref).id;
  out.timeline = std::move(tl);
  out.output = kTimelineId;
  out.name = "timeline of " + std::to_string(keys.size()) + " keys";
  validate(out);
  return out;
}

}  // namespace volsig::tf
