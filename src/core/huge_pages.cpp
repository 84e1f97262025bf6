// SPDX-License-Identifier: MIT
#include "volsig/huge_pages.hpp"

#include <sys/mman.h>

#include <cstdint>

namespace volsig {

void advise_huge_pages(void* data, std::size_t bytes) {
  if (data == nullptr || bytes < kHugePageMinimumBytes) return;
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const auto start = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t first = (start + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t last = (start + bytes) & ~(kHuge - 1);
  // EINVAL where THP is not built in: a hint, ignored.
  if (last > first) ::madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
}

}  // namespace volsig
