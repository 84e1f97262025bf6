// SPDX-License-Identifier: MIT
#pragma once
// The largest peak resident memory of any rank, for a distributed run's report. A
// collective: every rank calls it.
#include <sys/resource.h>

#include <cstdint>
#include <vector>

#include "dist/diy_layer.hpp"

namespace volsig::dist::detail {

inline std::uint64_t largest_peak_memory() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::vector<double> peak{static_cast<double>(usage.ru_maxrss) * 1024.0};  // ru_maxrss: KiB
  layer::all_max(peak);
  return static_cast<std::uint64_t>(peak[0]);
}

}  // namespace volsig::dist::detail
