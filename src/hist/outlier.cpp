// SPDX-License-Identifier: MIT
// Statistical outlier filter (METHODS.md §4, decision: standard deviation, not variance).
// μ and s are the mean and the population standard deviation (divide by N, numpy's
// np.std default) of f' over the finite samples, from exact sums (exact_sum.hpp), so μ, s
// and the mask depend on the samples alone, not on threads or blocks. Non-finite samples
// are left unmarked: histograms already count them as non-finite.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "exact_sum.hpp"
#include "volsig/error.hpp"
#include "volsig/histogram.hpp"

namespace volsig::hist {

namespace {

constexpr std::size_t kBlock = 1 << 16;

constexpr std::array<OutlierFilterInfo, 1> kFilters{{
    {"gradmag-sigma",
     "drops samples whose |grad f| lies more than n standard deviations from its mean"},
}};

struct Moments {
  detail::ExactSum sum;  // Σ x, then Σ (x − μ)² in the second pass
  std::uint64_t count = 0;
  double min = INFINITY, max = -INFINITY;
};

// Runs `body(i, m)` over every finite sample in fixed blocks and merges the blocks. The sums
// are exact, so μ and s do not depend on the thread count, the blocks or how the samples
// are spread over processes (the distributed histograms reach the same μ and s).
template <class Body>
Moments reduce_blocks(std::span<const float> x, Body body) {
  const std::size_t blocks = (x.size() + kBlock - 1) / kBlock;
  std::vector<Moments> parts(blocks);
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    Moments m;
    const std::size_t end = std::min(x.size(), (b + 1) * kBlock);
    for (std::size_t i = b * kBlock; i < end; ++i)
      if (std::isfinite(x[i])) body(double(x[i]), m);
    parts[b] = m;
  });
  Moments all;
  for (const auto& m : parts) {
    all.sum.merge(m.sum);
    all.count += m.count;
    all.min = std::min(all.min, m.min);
    all.max = std::max(all.max, m.max);
  }
  return all;
}

}  // namespace

std::span<const OutlierFilterInfo> outlier_filter_registry() { return kFilters; }

OutlierMask outlier_mask(std::span<const float> gradmag, double n_sigma) {
  if (!(std::isfinite(n_sigma) && n_sigma > 0))
    throw Error("", "outlier", "n (standard deviations) must be a positive number");
  OutlierMask out;
  out.excluded.assign(gradmag.size(), 0);
  const Moments first = reduce_blocks(gradmag, [](double v, Moments& m) {
    m.sum.add(v);
    ++m.count;
    m.min = std::min(m.min, v);
    m.max = std::max(m.max, v);
  });
  if (first.count == 0) return out;
  const double mu = first.sum.value() / static_cast<double>(first.count);
  const Moments second = reduce_blocks(gradmag, [mu](double v, Moments& m) {
    m.sum.add((v - mu) * (v - mu));
    ++m.count;
  });
  out.mean = mu;
  out.stddev = std::sqrt(second.sum.value() / static_cast<double>(second.count));
  // All values equal: nothing is an outlier, whatever rounding did to μ.
  if (first.min == first.max) return out;

  const double limit = n_sigma * out.stddev;
  const std::size_t blocks = (gradmag.size() + kBlock - 1) / kBlock;
  std::vector<std::uint64_t> dropped(blocks, 0);
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    const std::size_t end = std::min(gradmag.size(), (b + 1) * kBlock);
    for (std::size_t i = b * kBlock; i < end; ++i) {
      const float v = gradmag[i];
      if (std::isfinite(v) && std::abs(double(v) - mu) > limit) {
        out.excluded[i] = 1;
        ++dropped[b];
      }
    }
  });
  for (const auto d : dropped) out.dropped += d;
  return out;
}

}  // namespace volsig::hist
