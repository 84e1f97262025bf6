// SPDX-License-Identifier: MIT
// Finding the nodes of a TF document by id (docs/TF_FORMAT.md). Documents are small (tens
// of nodes), so a linear search keeps the model a plain value without an index to update.
#include <algorithm>
#include <string>

#include "volsig/error.hpp"
#include "volsig/tf/model.hpp"

namespace volsig::tf {

namespace {
template <class T>
const T* find_by_id(const std::vector<T>& items, std::string_view id) {
  const auto it = std::find_if(items.begin(), items.end(), [&](const T& t) { return t.id == id; });
  return it == items.end() ? nullptr : &*it;
}
}  // namespace

const Space* Document::find_space(std::string_view id) const { return find_by_id(spaces, id); }
const TransferFunction* Document::find_tf(std::string_view id) const {
  return find_by_id(tfs, id);
}
const Ensemble* Document::find_ensemble(std::string_view id) const {
  return find_by_id(ensembles, id);
}

const Space& Document::space_of(std::string_view node) const {
  std::string space_id;
  if (const TransferFunction* tf = find_tf(node)) {
    space_id = tf->space;
  } else if (const Ensemble* e = find_ensemble(node)) {
    space_id = e->space;
  } else if (node == kTimelineId && timeline) {
    space_id = timeline->space;
  } else {
    throw Error("", std::string(node), "no TF, ensemble or timeline has this id");
  }
  if (const Space* s = find_space(space_id)) return *s;
  throw Error("", std::string(node), "its space '" + space_id + "' is not in the document");
}

}  // namespace volsig::tf
