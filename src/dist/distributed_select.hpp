// SPDX-License-Identifier: MIT
#pragma once
// Exact order statistics of samples spread over the ranks, for percentile axis ranges:
// a radix selection on the float's ordered bits, the top 16 bits counted in one pass and
// all-reduced, then the low 16 bits within the chosen top value in a second pass. Two
// passes and two all-reduces of 2^16 counts per order statistic, whatever the ranks hold;
// the result is the very sample value that sorting everything would put at rank k.
#include <bit>
#include <cstdint>
#include <utility>
#include <vector>

#include "dist/diy_layer.hpp"
#include "hist/order_statistics.hpp"

namespace volsig::dist {

struct SelectTraffic {
  int all_reduces = 0;
  std::uint64_t bytes = 0;
};

namespace detail {

// Monotone in the float's value (−0 just below +0).
inline std::uint32_t ordered_bits(float v) {
  const auto b = std::bit_cast<std::uint32_t>(v);
  return (b & 0x80000000u) != 0 ? ~b : b | 0x80000000u;
}
inline float from_ordered_bits(std::uint32_t u) {
  return std::bit_cast<float>((u & 0x80000000u) != 0 ? u & 0x7fffffffu : ~u);
}

// The digit of `counts` that holds the k-th value (0-based), and k within that digit.
inline std::pair<std::uint32_t, std::uint64_t> digit_holding(const std::vector<std::uint64_t>& counts,
                                                            std::uint64_t k) {
  std::uint32_t d = 0;
  while (d + 1 < counts.size() && k >= counts[d]) k -= counts[d++];
  return {d, k};
}

}  // namespace detail

// `each(visit)` calls visit(v) for every finite sample of this rank (and may be called
// several times). Returns the k-th smallest over all ranks, for each k of `ks`.
template <class Each>
std::vector<float> distributed_select(Each&& each, const std::vector<std::uint64_t>& ks, SelectTraffic& traffic) {
  constexpr std::size_t kDigits = std::size_t{1} << 16;
  std::vector<std::uint64_t> high(kDigits, 0);
  each([&](float v) { ++high[detail::ordered_bits(v) >> 16]; });
  layer::all_sum(high);
  ++traffic.all_reduces;
  traffic.bytes += kDigits * sizeof(std::uint64_t);
  std::vector<float> out;
  for (const std::uint64_t k : ks) {
    const auto [top, rest] = detail::digit_holding(high, k);
    std::vector<std::uint64_t> low(kDigits, 0);
    each([&, top = top](float v) {
      const std::uint32_t u = detail::ordered_bits(v);
      if ((u >> 16) == top) ++low[u & 0xffffu];
    });
    layer::all_sum(low);
    ++traffic.all_reduces;
    traffic.bytes += kDigits * sizeof(std::uint64_t);
    const auto [bottom, unused] = detail::digit_holding(low, rest);
    out.push_back(detail::from_ordered_bits((top << 16) | bottom));
  }
  return out;
}

// The percentile pair [p_lo, p_hi] of range.cpp's rule (numpy's linear percentile) over
// every rank's finite samples; {0, 0} when there are none (widened to a unit range later,
// as the serial rule does).
template <class Each>
std::pair<double, double> distributed_percentiles(Each&& each, double p_lo, double p_hi, SelectTraffic& traffic) {
  std::vector<std::uint64_t> n{0};
  each([&](float) { ++n[0]; });
  layer::all_sum(n);
  ++traffic.all_reduces;
  traffic.bytes += sizeof(std::uint64_t);
  if (n[0] == 0) return {0, 0};
  const auto lo = hist::detail::percentile_position(p_lo, n[0]);
  const auto hi = hist::detail::percentile_position(p_hi, n[0]);
  const auto next = [&](std::uint64_t k) { return k + 1 < n[0] ? k + 1 : k; };
  const std::vector<float> x = distributed_select(each, {lo.k, next(lo.k), hi.k, next(hi.k)}, traffic);
  return {hist::detail::lerp_numpy(x[0], x[1], lo.weight), hist::detail::lerp_numpy(x[2], x[3], hi.weight)};
}

}  // namespace volsig::dist
