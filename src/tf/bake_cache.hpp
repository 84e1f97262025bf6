// SPDX-License-Identifier: MIT
#pragma once
// Private to src/tf/: the store behind BakeCache (tf/bake.hpp) and the content keys that
// bake.cpp looks node tables up by.
#include <list>
#include <map>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "volsig/tf/bake.hpp"

namespace volsig::tf {

namespace detail {

// Tables by key, least recently used last; each key is stored once (the map's), the list
// points at it.
struct BakeStore {
  explicit BakeStore(std::size_t cap) : capacity(cap) {}
  // Copies the table of `key` into `out` and makes it the most recently used; counts a
  // hit or a miss.
  bool find(const std::string& key, std::vector<Rgba>& out);
  // Stores a table just baked, dropping the least recently used beyond the capacity.
  void insert(std::string key, const std::vector<Rgba>& values);

  struct Entry {
    std::vector<Rgba> values;
    std::list<const std::string*>::iterator use;
  };
  const std::size_t capacity;
  mutable std::mutex mutex;
  std::unordered_map<std::string, Entry> entries;
  std::list<const std::string*> use;  // most recently used first
  std::size_t hits = 0, misses = 0;
};

// The keys of one bake's nodes (tf/bake.hpp, BakeCache): a node's closure (its space's,
// its own and, recursively, its members' canonical JSON, with a digest of the histogram
// of every member it reduces) and the coordinates it is evaluated at. Closures and
// digests are computed once per bake.
class BakeKeys {
 public:
  BakeKeys(const Document& doc, const BakeRequest& request) : doc_(doc), request_(request) {}
  // coords: one list per axis of the node's space, in its order.
  std::string key(const std::string& node, const std::vector<std::vector<double>>& coords);

 private:
  const std::string& closure(const std::string& node);
  void describe(const std::string& node, std::vector<std::string>& seen, std::string& out);
  const std::string& digest(const std::string& space);

  const Document& doc_;
  const BakeRequest& request_;
  std::map<std::string, std::string> closures_, digests_;
};

}  // namespace detail

}  // namespace volsig::tf
