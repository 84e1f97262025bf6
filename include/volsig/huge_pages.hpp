// SPDX-License-Identifier: MIT
#pragma once
// Large arrays on transparent huge pages. A fresh 64 MiB array costs 16,384 page faults
// of 4 KiB when it is first written (zeroed by std::vector::resize): on this machine's
// virtual CPUs that was most of grid_derivatives at 256³ (0.7 s of page faults and
// zeroing for its four arrays, the stencils themselves 30 ms). Asking the kernel for
// 2 MiB pages (madvise MADV_HUGEPAGE) before the first write makes it 512 times fewer
// faults (docs/PERFORMANCE.md, "From the file to the answer: large arrays"). Where the kernel has no huge pages to
// give, or THP is off, the array is the same, on 4 KiB pages.
#include <cstddef>
#include <type_traits>
#include <vector>

namespace volsig {

// Arrays smaller than this gain nothing (a huge page is 2 MiB).
inline constexpr std::size_t kHugePageMinimumBytes = std::size_t{4} << 20;

// Asks for huge pages over the 2 MiB-aligned part of [data, data + bytes): a hint, so
// it never fails (it does nothing below kHugePageMinimumBytes).
void advise_huge_pages(void* data, std::size_t bytes);

// v.resize(n), with the storage on huge pages when it is newly allocated and large: the
// new elements are value-initialised (zero) and the old ones kept, as resize does.
template <class T>
void resize_on_huge_pages(std::vector<T>& v, std::size_t n) {
  static_assert(std::is_trivially_copyable_v<T>, "for arrays of plain numbers");
  if (n > v.capacity() && n * sizeof(T) >= kHugePageMinimumBytes) {
    // reserve() moves the elements into storage that nothing has touched yet; the advice
    // must come before the first write to it.
    v.reserve(n);
    advise_huge_pages(v.data(), n * sizeof(T));
  }
  v.resize(n);
}

}  // namespace volsig
