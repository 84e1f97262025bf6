// SPDX-License-Identifier: MIT
// The dry run in a child (docs/FORMATS.md, "Readers that crash"): a crash, a loop and a
// reader that asks for more memory than a read may fill are each an Error naming the
// file, and a dry run that stays within its limits passes, whatever the parent holds.
#include <gtest/gtest.h>

#include <csignal>
#include <memory>

#include "io/isolated.hpp"
#include "support/test_support.hpp"
#include "volsig/error.hpp"

namespace volsig::test {
namespace {

using io::detail::dry_run_isolated;

std::string error_of(const std::function<void(const io::detail::Progress&)>& dry_run, std::uint64_t memory) {
  try {
    dry_run_isolated("damaged.bin", "field", 0, memory, dry_run);
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

// Allocates and touches `bytes` (through a volatile pointer: an allocation nothing reads
// may be left out by the compiler).
void touch(std::uint64_t bytes) {
  const auto block = std::make_unique<char[]>(bytes);
  volatile char* p = block.get();
  for (std::uint64_t i = 0; i < bytes; i += 4096) p[i] = 1;
}

TEST(DryRunIsolated, ACrashIsAnErrorNamingTheFile) {
  const std::string e = error_of([](const auto&) { std::raise(SIGSEGV); }, 0);
  EXPECT_NE(e.find("damaged.bin"), std::string::npos) << e;
  EXPECT_NE(e.find("crashed"), std::string::npos) << e;
}

TEST(DryRunIsolated, MemoryBeyondTheLimitIsAnErrorAndWithinItPasses) {
  if (kSanitized) GTEST_SKIP() << "the sanitizers' shadow memory leaves the child uncapped (isolated.cpp)";
  constexpr std::uint64_t kLimit = std::uint64_t{1} << 30;
  // What a reader that trusts a damaged length does: four times the limit, touched.
  const std::string e = error_of(
      [](const auto&) { touch(4 * kLimit); },
      kLimit);
  EXPECT_NE(e.find("damaged.bin"), std::string::npos) << e;
  EXPECT_NE(e.find("1024 MiB"), std::string::npos) << e;
  EXPECT_EQ(error_of([](const auto&) { touch(1 << 20); }, kLimit), "");
}

TEST(DryRunIsolated, WhatTheParentHoldsDoesNotCountAgainstTheLimit) {
  if (kSanitized) GTEST_SKIP() << "the sanitizers' shadow memory leaves the child uncapped (isolated.cpp)";
  // A server holding a dataset larger than the limit still opens a small file.
  constexpr std::uint64_t kLimit = std::uint64_t{256} << 20;
  const auto held = std::make_unique<char[]>(4 * kLimit);
  volatile char* p = held.get();
  for (std::uint64_t i = 0; i < 4 * kLimit; i += 4096) p[i] = 1;
  EXPECT_EQ(error_of([](const auto&) { touch(16 << 20); }, kLimit), "");
  EXPECT_NE(error_of([](const auto&) { touch(4 * kLimit); }, kLimit), "");
}

TEST(DryRunIsolated, ALimitOfAnyAmountIsNoCap) {
  // io::read resolves the limit once and passes it on; "no limit" (UINT64_MAX) plus what
  // the parent holds must not wrap to a cap the child already exceeds.
  EXPECT_EQ(error_of([](const auto&) { touch(16 << 20); }, UINT64_MAX), "");
}

}  // namespace
}  // namespace volsig::test
