// SPDX-License-Identifier: MIT
// The bake cache (tf/bake.hpp): content keys of document nodes and a bounded
// least-recently-used store of their tables.
#include "bake_cache.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <utility>

#include "document_json.hpp"

namespace volsig::tf {

// --- the store ------------------------------------------------------------------------------

bool detail::BakeStore::find(const std::string& key, std::vector<Rgba>& out) {
  const std::lock_guard<std::mutex> lock(mutex);
  const auto it = entries.find(key);
  if (it == entries.end()) {
    ++misses;
    return false;
  }
  ++hits;
  use.splice(use.begin(), use, it->second.use);
  out = it->second.values;
  return true;
}

void detail::BakeStore::insert(std::string key, const std::vector<Rgba>& values) {
  if (capacity == 0) return;
  const std::lock_guard<std::mutex> lock(mutex);
  const auto [it, added] = entries.try_emplace(std::move(key));
  if (added) {
    use.push_front(&it->first);
    it->second.use = use.begin();
  } else {  // baked meanwhile by another thread sharing this cache: the same table
    use.splice(use.begin(), use, it->second.use);
  }
  it->second.values = values;
  while (entries.size() > capacity) {
    entries.erase(*use.back());
    use.pop_back();
  }
}

BakeCache::BakeCache(std::size_t capacity) : store_(std::make_unique<detail::BakeStore>(capacity)) {}
BakeCache::~BakeCache() = default;
BakeCache::BakeCache(BakeCache&&) noexcept = default;
BakeCache& BakeCache::operator=(BakeCache&&) noexcept = default;

std::size_t BakeCache::hits() const {
  if (!store_) return 0;
  const std::lock_guard<std::mutex> lock(store_->mutex);
  return store_->hits;
}
std::size_t BakeCache::misses() const {
  if (!store_) return 0;
  const std::lock_guard<std::mutex> lock(store_->mutex);
  return store_->misses;
}
std::size_t BakeCache::size() const {
  if (!store_) return 0;
  const std::lock_guard<std::mutex> lock(store_->mutex);
  return store_->entries.size();
}
std::size_t BakeCache::capacity() const { return store_ ? store_->capacity : 0; }
void BakeCache::clear() {
  if (!store_) return;
  const std::lock_guard<std::mutex> lock(store_->mutex);
  store_->use.clear();
  store_->entries.clear();
  store_->hits = store_->misses = 0;
}

// --- keys -----------------------------------------------------------------------------------

namespace detail {

namespace {

template <class T>
void append_bytes(std::string& out, const T& v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

// splitmix64's finaliser: every input bit reaches every output bit.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

const Space* space_of_node(const Document& doc, const std::string& node) {
  if (const TransferFunction* tf = doc.find_tf(node)) return doc.find_space(tf->space);
  if (const Ensemble* e = doc.find_ensemble(node)) return doc.find_space(e->space);
  return nullptr;
}

// Whether a member over `member` is reduced inside an ensemble over `parent` (bake.cpp:
// some axis of the member's space is not one of the parent's).
bool reduced(const Space& member, const Space& parent) {
  for (const SpaceAxis& a : member.axes) {
    const bool found = std::any_of(parent.axes.begin(), parent.axes.end(),
                                   [&](const SpaceAxis& p) { return p.quantity == a.quantity; });
    if (!found) return true;
  }
  return false;
}

}  // namespace

std::string BakeKeys::key(const std::string& node, const std::vector<std::vector<double>>& coords) {
  std::string out = closure(node);
  out.push_back('\0');
  for (const auto& axis : coords) {
    append_bytes(out, static_cast<std::uint64_t>(axis.size()));
    for (const double c : axis) append_bytes(out, c);
  }
  return out;
}

const std::string& BakeKeys::closure(const std::string& node) {
  const auto it = closures_.find(node);
  if (it != closures_.end()) return it->second;
  std::string out;
  std::vector<std::string> seen;
  describe(node, seen, out);
  return closures_.emplace(node, std::move(out)).first->second;
}

// Depth first; a node met again (shared, or a cycle, which bake() rejects before storing
// anything) is written as a reference, so the text is finite and determined by the
// definitions alone.
void BakeKeys::describe(const std::string& node, std::vector<std::string>& seen, std::string& out) {
  if (std::find(seen.begin(), seen.end(), node) != seen.end()) {
    out += "@" + node + "\n";
    return;
  }
  seen.push_back(node);
  const Space* s = space_of_node(doc_, node);
  out += s != nullptr ? space_to_json(*s).dump() : "no space";
  out += "\n";
  if (const TransferFunction* tf = doc_.find_tf(node)) {
    out += tf_to_json(doc_, *tf).dump() + "\n";
  } else if (const Ensemble* e = doc_.find_ensemble(node)) {
    out += ensemble_to_json(*e).dump() + "\n";
    for (const Member& m : e->members) {
      const Space* ms = space_of_node(doc_, m.ref);
      if (s != nullptr && ms != nullptr && reduced(*ms, *s)) out += "histogram " + digest(ms->id) + "\n";
      describe(m.ref, seen, out);
    }
  } else {
    out += "no node " + node + "\n";
  }
}

// The histogram's axes exactly and its counts by two independent 64-bit hashes (the
// counts can be millions; the axes and the total are checked by bake() anyway).
const std::string& BakeKeys::digest(const std::string& space) {
  const auto it = digests_.find(space);
  if (it != digests_.end()) return it->second;
  std::string out;
  const auto h = request_.histograms.find(space);
  if (h == request_.histograms.end()) {
    out = "none";
  } else {
    for (const hist::Axis& a : h->second.axes) {
      out += quantity_name(a.quantity);
      append_bytes(out, a.bins);
      append_bytes(out, a.min);
      append_bytes(out, a.max);
    }
    std::uint64_t fnv = 0xcbf29ce484222325ULL, chain = 0;
    for (const std::uint64_t c : h->second.counts) {
      fnv = (fnv ^ c) * 0x100000001b3ULL;
      chain = mix(chain ^ c);
    }
    append_bytes(out, static_cast<std::uint64_t>(h->second.counts.size()));
    append_bytes(out, fnv);
    append_bytes(out, chain);
  }
  return digests_.emplace(space, std::move(out)).first->second;
}

}  // namespace detail

}  // namespace volsig::tf
