// SPDX-License-Identifier: MIT
#pragma once
// Baking a document node into an RGBA lookup table (METHODS.md §7): the table, the bake
// request (size, time, reduction histograms, range map) and the cache that re-bakes only
// what an edit changed.
#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "volsig/histogram.hpp"
#include "volsig/tf/model.hpp"

namespace volsig::tf {

// An RGBA float table over 1–3 axes: entry i of an axis (min, max, n) is centred at
// min + (i + ½)(max − min)/n, like a histogram bin (so reductions line up with counts).
struct Table {
  std::vector<SpaceAxis> axes;  // bins = table entries per axis
  std::vector<Rgba> rgba;       // x fastest
  int size(int axis) const { return axis < static_cast<int>(axes.size()) ? axes[axis].bins : 1; }
  const Rgba& at(int i, int j = 0, int k = 0) const;
  Rgba& at(int i, int j = 0, int k = 0);
  // Multilinear between entry centres, clamped at the ends (coordinates in data units).
  Rgba lookup(double x, double y = 0, double z = 0) const;
};
// A zero table; throws volsig::Error when a size is < 1 or the table would exceed 2^28
// entries.
Table make_table(std::vector<SpaceAxis> axes);

struct BakeRequest {
  std::string node;              // empty: document.output
  std::vector<int> size;         // entries per axis of the node's space; empty: its bins
  std::optional<double> time;    // for the timeline (default: the first key's time)
  // Histogram counts per space id, for members that must be reduced. Each must have the
  // space's axes (quantity order, bins, ranges); otherwise volsig::Error.
  std::map<std::string, hist::Histogram> histograms;
  bool apply_range_map = true;   // compose the range map, so the table is over raw values
};
Table bake(const Document& doc, const BakeRequest& request);

namespace detail {
struct BakeStore;  // src/tf/bake_cache.hpp
}  // namespace detail

// Tables of nodes already baked, keyed by everything a node's table depends on (its own
// definition and those of the nodes it refers to, the size, the time, the range map, the
// reduction histograms). bake() with a cache reuses every unchanged member's table.
// The key is the content itself: each node's canonical JSON (as serialise_document writes
// it) with its space and, recursively, its members', the coordinates the node is
// evaluated at (which carry the size, the range map and, in a timeline, the time), and a
// digest of the histograms its reductions use. So an edit misses only for the edited node
// and the ensembles above it, and undo finds the earlier tables again, bit for bit.
// Least recently used tables are dropped beyond `capacity`. Safe to share between threads.
class BakeCache {
 public:
  static constexpr std::size_t kDefaultCapacity = 64;  // tables
  explicit BakeCache(std::size_t capacity = kDefaultCapacity);
  ~BakeCache();
  BakeCache(BakeCache&&) noexcept;             // the moved-from cache holds nothing and
  BakeCache& operator=(BakeCache&&) noexcept;  // caches nothing

  std::size_t hits() const;    // node tables found since construction or clear()
  std::size_t misses() const;  // node tables baked
  void clear();                // drops the tables and zeroes the counts
  std::size_t size() const;    // tables held
  std::size_t capacity() const;

 private:
  friend Table bake(const Document& doc, const BakeRequest& request, BakeCache* cache);
  std::unique_ptr<detail::BakeStore> store_;
};
// As bake(doc, request), reusing and filling `cache` (nullptr: no cache). The table is
// bit-identical to the uncached one.
Table bake(const Document& doc, const BakeRequest& request, BakeCache* cache);

// The spaces whose histograms baking `node` needs (reductions), in document order.
std::vector<std::string> reduction_spaces(const Document& doc, std::string_view node);

}  // namespace volsig::tf
