// SPDX-License-Identifier: MIT
// The session's cache: least recently used dropped first within the byte budget, one
// computation per key even when threads ask together, failures not cached.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "channel_cache.hpp"
#include "volsig/error.hpp"

namespace volsig::session {
namespace {

ChannelCache::Made made_int(int v, std::uint64_t bytes) { return {std::make_shared<const int>(v), bytes}; }

TEST(ChannelCache, DropsTheLeastRecentlyUsedFirst) {
  ChannelCache c(100);
  c.get<int>("a", [] { return made_int(1, 40); });
  c.get<int>("b", [] { return made_int(2, 40); });
  ASSERT_NE(c.find("a"), nullptr);  // a is now the most recent
  c.get<int>("c", [] { return made_int(3, 40); });  // 120 > 100: b goes, not a
  EXPECT_NE(c.find("a"), nullptr);
  EXPECT_EQ(c.find("b"), nullptr);
  EXPECT_NE(c.find("c"), nullptr);
  const CacheStats s = c.stats();
  EXPECT_EQ(s.used, 80u);
  EXPECT_EQ(s.entries, 2u);
  EXPECT_EQ(s.evictions, 1u);
  EXPECT_LE(s.used, s.budget);
}

TEST(ChannelCache, AnEntryLargerThanTheBudgetIsHandedOutNotKept) {
  ChannelCache c(10);
  auto v = c.get<int>("big", [] { return made_int(7, 11); });
  EXPECT_EQ(*v, 7);
  EXPECT_EQ(c.find("big"), nullptr);
  EXPECT_EQ(c.stats().used, 0u);
}

TEST(ChannelCache, EvictedEntriesStayValidForTheirUsers) {
  ChannelCache c(50);
  auto a = c.get<int>("a", [] { return made_int(11, 40); });
  c.get<int>("b", [] { return made_int(12, 40); });  // evicts a
  EXPECT_EQ(c.find("a"), nullptr);
  EXPECT_EQ(*a, 11);
}

TEST(ChannelCache, ComputesEachKeyOnceForConcurrentCallers) {
  ChannelCache c(1000);
  std::atomic<int> computed{0};
  std::vector<std::thread> threads;
  std::vector<int> seen(8, 0);
  for (int t = 0; t < 8; ++t)
    threads.emplace_back([&, t] {
      seen[static_cast<std::size_t>(t)] = *c.get<int>("k", [&] {
        ++computed;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        return made_int(42, 8);
      });
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(computed.load(), 1);
  for (int v : seen) EXPECT_EQ(v, 42);
  EXPECT_EQ(c.stats().misses, 1u);
}

TEST(ChannelCache, FailuresReachTheCallerAndAreNotCached) {
  ChannelCache c(1000);
  EXPECT_THROW(c.get<int>("k", []() -> ChannelCache::Made { throw Error("", "f", "bad"); }), Error);
  EXPECT_EQ(c.find("k"), nullptr);
  EXPECT_EQ(*c.get<int>("k", [] { return made_int(5, 8); }), 5);
}

}  // namespace
}  // namespace volsig::session
