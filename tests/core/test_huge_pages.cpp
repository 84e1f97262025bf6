// SPDX-License-Identifier: MIT
// resize_on_huge_pages: the same array as std::vector::resize, and the kernel told to back
// it with huge pages (the VM_HUGEPAGE flag, "hg" in /proc/self/smaps, which madvise sets
// whether or not huge pages are free at the moment).
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "volsig/huge_pages.hpp"

namespace volsig::test {
namespace {

// The VmFlags of the mapping that holds `address`; empty when none is found.
std::string vm_flags_at(const void* address) {
  const auto a = reinterpret_cast<std::uintptr_t>(address);
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    std::uintptr_t lo = 0, hi = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> lo >> dash >> hi && dash == '-') {
      inside = lo <= a && a < hi;
      continue;
    }
    if (inside && line.rfind("VmFlags:", 0) == 0) return line;
  }
  return {};
}

constexpr std::size_t kFloats = std::size_t{16} << 20;  // 64 MiB

TEST(HugePages, ResizeGivesWhatVectorResizeGives) {
  std::vector<float> v;
  resize_on_huge_pages(v, kFloats);
  ASSERT_EQ(v.size(), kFloats);
  for (std::size_t i = 0; i < kFloats; i += 4099) ASSERT_EQ(v[i], 0.0f) << i;
  EXPECT_EQ(v.back(), 0.0f);

  // Growing keeps what was there and zeroes the rest; shrinking keeps the front.
  std::vector<float> w(1000);
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = static_cast<float>(i + 1);
  resize_on_huge_pages(w, kFloats);
  ASSERT_EQ(w.size(), kFloats);
  for (std::size_t i = 0; i < 1000; ++i) ASSERT_EQ(w[i], static_cast<float>(i + 1)) << i;
  for (std::size_t i = 1000; i < kFloats; i += 4099) ASSERT_EQ(w[i], 0.0f) << i;
  resize_on_huge_pages(w, 10);
  ASSERT_EQ(w.size(), 10u);
  EXPECT_EQ(w[9], 10.0f);

  std::vector<float> small;  // below the minimum: a plain resize
  resize_on_huge_pages(small, 100);
  EXPECT_EQ(small, std::vector<float>(100, 0.0f));
}

TEST(HugePages, ALargeArrayIsMarkedForHugePages) {
  if (!std::filesystem::exists("/sys/kernel/mm/transparent_hugepage/enabled"))
    GTEST_SKIP() << "this kernel has no transparent huge pages";
  std::vector<float> v;
  resize_on_huge_pages(v, kFloats);
  // The first 2 MiB boundary inside the array: the advised part begins there.
  const auto start = reinterpret_cast<std::uintptr_t>(v.data());
  const std::uintptr_t aligned = (start + (std::uintptr_t{2} << 20) - 1) & ~((std::uintptr_t{2} << 20) - 1);
  const std::string flags = vm_flags_at(reinterpret_cast<const void*>(aligned));
  ASSERT_FALSE(flags.empty()) << "no mapping found for the array";
  EXPECT_NE(flags.find(" hg"), std::string::npos) << flags;

  // A plain resize is not marked: the test can tell the two apart.
  std::vector<float> plain;
  plain.resize(kFloats);
  const auto p = reinterpret_cast<std::uintptr_t>(plain.data());
  const std::uintptr_t pa = (p + (std::uintptr_t{2} << 20) - 1) & ~((std::uintptr_t{2} << 20) - 1);
  EXPECT_EQ(vm_flags_at(reinterpret_cast<const void*>(pa)).find(" hg"), std::string::npos);
}

}  // namespace
}  // namespace volsig::test
