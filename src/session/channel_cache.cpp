// SPDX-License-Identifier: MIT
#include "channel_cache.hpp"

#include "volsig/error.hpp"

namespace volsig::session {

std::shared_ptr<const void> ChannelCache::find(const std::string& key) {
  std::lock_guard lock(mutex_);
  auto it = entries_.find(key);
  if (it == entries_.end()) return nullptr;
  lru_.splice(lru_.begin(), lru_, it->second.lru);
  ++hits_;
  return it->second.value;
}

std::shared_ptr<const void> ChannelCache::get(const std::string& key, const std::function<Made()>& make) {
  for (;;) {
    std::shared_future<Made> waiting;
    std::promise<Made> promise;
    {
      std::lock_guard lock(mutex_);
      if (auto it = entries_.find(key); it != entries_.end()) {
        lru_.splice(lru_.begin(), lru_, it->second.lru);
        ++hits_;
        return it->second.value;
      }
      if (auto it = in_flight_.find(key); it != in_flight_.end()) {
        waiting = it->second;
      } else {
        ++misses_;
        in_flight_.emplace(key, promise.get_future().share());
      }
    }
    if (waiting.valid()) {
      try {
        return waiting.get().value;
      } catch (const Cancelled&) {
        continue;  // the thread computing it was cancelled, not this one: compute it here
      }
    }
    try {
      Made made = make();
      std::shared_ptr<const void> value = made.value;
      {
        std::lock_guard lock(mutex_);
        insert_locked(key, made);
        promise.set_value(std::move(made));
        in_flight_.erase(key);
      }
      return value;
    } catch (...) {
      std::lock_guard lock(mutex_);
      promise.set_exception(std::current_exception());
      in_flight_.erase(key);
      throw;
    }
  }
}

void ChannelCache::put(const std::string& key, Made made) {
  std::lock_guard lock(mutex_);
  insert_locked(key, std::move(made));
}

void ChannelCache::insert_locked(const std::string& key, Made made) {
  if (auto it = entries_.find(key); it != entries_.end()) {
    used_ -= it->second.bytes;
    lru_.erase(it->second.lru);
    entries_.erase(it);
  }
  // An entry larger than the whole budget is handed out but not kept.
  if (made.bytes > budget_) {
    ++evictions_;
    return;
  }
  lru_.push_front(key);
  entries_.emplace(key, Entry{std::move(made.value), made.bytes, lru_.begin()});
  used_ += made.bytes;
  evict_locked(key);
}

void ChannelCache::evict_locked(const std::string& keep) {
  while (used_ > budget_ && !lru_.empty()) {
    const std::string& oldest = lru_.back();
    if (oldest == keep) break;
    auto it = entries_.find(oldest);
    used_ -= it->second.bytes;
    entries_.erase(it);
    lru_.pop_back();
    ++evictions_;
  }
}

CacheStats ChannelCache::stats() const {
  std::lock_guard lock(mutex_);
  return {budget_, used_, entries_.size(), hits_, misses_, evictions_};
}

void ChannelCache::clear() {
  std::lock_guard lock(mutex_);
  entries_.clear();
  lru_.clear();
  used_ = 0;
}

}  // namespace volsig::session
