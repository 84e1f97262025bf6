// SPDX-License-Identifier: MIT
#pragma once
// The session's cache of derived data (docs/SESSION.md): entries keyed by a string that
// names everything they depend on, held within a byte budget, the least recently used
// dropped first. An entry in use stays alive with its users (shared_ptr) after eviction;
// the cache only stops counting it. Each key is computed once even when several threads
// ask for it at the same time: the others wait for the first.
#include <cstdint>
#include <functional>
#include <future>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

namespace volsig::session {

struct CacheStats {
  std::uint64_t budget = 0, used = 0;
  std::size_t entries = 0;
  std::uint64_t hits = 0, misses = 0, evictions = 0;
};

class ChannelCache {
 public:
  explicit ChannelCache(std::uint64_t budget) : budget_(budget) {}

  struct Made {
    std::shared_ptr<const void> value;
    std::uint64_t bytes = 0;
  };
  // The entry under `key`, made by `make` when absent. An exception from `make` reaches
  // every thread waiting for that key; volsig::Cancelled there makes the waiters (which
  // were not cancelled themselves) compute it again.
  std::shared_ptr<const void> get(const std::string& key, const std::function<Made()>& make);
  // The entry under `key` if it is cached (counts as a use), else null.
  std::shared_ptr<const void> find(const std::string& key);
  // Stores an entry made alongside another (f'' computes ∇f too).
  void put(const std::string& key, Made made);

  template <class T>
  std::shared_ptr<const T> get(const std::string& key, const std::function<Made()>& make) {
    return std::static_pointer_cast<const T>(get(key, make));
  }
  template <class T>
  std::shared_ptr<const T> find(const std::string& key) {
    return std::static_pointer_cast<const T>(find(key));
  }

  CacheStats stats() const;
  void clear();

 private:
  struct Entry {
    std::shared_ptr<const void> value;
    std::uint64_t bytes = 0;
    std::list<std::string>::iterator lru;
  };
  void insert_locked(const std::string& key, Made made);
  void evict_locked(const std::string& keep);

  mutable std::mutex mutex_;
  std::uint64_t budget_, used_ = 0;
  std::uint64_t hits_ = 0, misses_ = 0, evictions_ = 0;
  std::list<std::string> lru_;  // most recently used first
  std::unordered_map<std::string, Entry> entries_;
  std::unordered_map<std::string, std::shared_future<Made>> in_flight_;
};

}  // namespace volsig::session
