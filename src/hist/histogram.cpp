// SPDX-License-Identifier: MIT
// Histogram accumulation (METHODS.md §5). Samples are split into contiguous chunks; each
// chunk counts into its own local array (uint32: a chunk is shorter than 2^31 samples) and
// the arrays are added bin by bin in chunk order. Counts are integers, so the result is
// exact and the same for any thread count. When local arrays would not fit the memory
// budget (large 3D histograms, sparse anyway), the chunks add into the shared array with
// relaxed atomic increments instead: also exact.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <numeric>
#include <utility>

#include "binning.hpp"
#include "volsig/error.hpp"
#include "volsig/histogram.hpp"

namespace volsig::hist {

namespace {

constexpr std::size_t kMinChunk = 1 << 16;             // samples: below this, threads don't pay
constexpr std::size_t kMaxChunk = std::size_t{1} << 31;  // keeps uint32 local counts safe
constexpr std::size_t kLocalBudgetBytes = std::size_t{256} << 20;  // all local arrays together

struct Tally {
  std::uint64_t out_of_range = 0, nonfinite = 0, excluded = 0;
};

// The per-sample classification for D axes, resolved once per call.
template <int D>
struct Classifier {
  std::array<detail::Binning, D> axes;
  std::array<const float*, D> cols;
  std::array<std::size_t, D> stride;
  const std::uint8_t* mask;  // may be null

  // Flat bin index, or -1 after counting the sample's category in t.
  std::ptrdiff_t operator()(std::size_t i, Tally& t) const {
    if (mask != nullptr && mask[i] != 0) {
      ++t.excluded;
      return -1;
    }
    std::array<float, D> v;
    bool finite = true;
    for (int a = 0; a < D; ++a) {
      v[a] = cols[a][i];
      finite = finite && std::isfinite(v[a]);
    }
    if (!finite) {
      ++t.nonfinite;
      return -1;
    }
    std::ptrdiff_t flat = 0;
    for (int a = 0; a < D; ++a) {
      const int b = axes[a](v[a]);
      if (b < 0) {
        ++t.out_of_range;
        return -1;
      }
      flat += static_cast<std::ptrdiff_t>(b) * static_cast<std::ptrdiff_t>(stride[a]);
    }
    return flat;
  }
};

template <int D>
Classifier<D> make_classifier(const std::vector<Axis>& axes,
                              const std::vector<std::span<const float>>& data,
                              std::span<const std::uint8_t> excluded) {
  const auto binnings = [&]<std::size_t... I>(std::index_sequence<I...>) {
    return std::array<detail::Binning, D>{detail::Binning(axes[I])...};
  }(std::make_index_sequence<D>{});
  Classifier<D> c{.axes = binnings, .cols = {}, .stride = {},
                  .mask = excluded.empty() ? nullptr : excluded.data()};
  std::size_t stride = 1;
  for (int a = 0; a < D; ++a) {
    c.cols[a] = data[a].data();
    c.stride[a] = stride;
    stride *= static_cast<std::size_t>(axes[a].bins);
  }
  return c;
}

// Contiguous chunks of the samples, fixed by n and the arena's concurrency (never by the
// scheduling), each short enough for uint32 counts.
struct Chunks {
  std::size_t n, count, len;
  explicit Chunks(std::size_t samples) : n(samples) {
    const auto threads = static_cast<std::size_t>(std::max(1, tbb::this_task_arena::max_concurrency()));
    count = std::max(std::clamp<std::size_t>(n / kMinChunk, 1, threads), (n + kMaxChunk - 1) / kMaxChunk);
    len = (n + count - 1) / count;
  }
  std::size_t begin(std::size_t k) const { return std::min(n, k * len); }
  std::size_t end(std::size_t k) const { return std::min(n, (k + 1) * len); }
};

// Each chunk into its own uint32 array, then the arrays added bin block by bin block, in
// chunk order within each bin.
template <int D>
void count_local(const Classifier<D>& classify, const Chunks& ch, std::vector<Tally>& tallies,
                 std::vector<std::uint64_t>& counts) {
  const std::size_t nbins = counts.size();
  std::vector<std::vector<std::uint32_t>> local(ch.count);
  tbb::parallel_for(std::size_t{0}, ch.count, [&](std::size_t k) {
    local[k].assign(nbins, 0);
    std::uint32_t* c = local[k].data();
    for (std::size_t i = ch.begin(k); i < ch.end(k); ++i)
      if (const auto f = classify(i, tallies[k]); f >= 0) ++c[f];
  });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nbins, 4096), [&](const auto& r) {
    for (std::size_t k = 0; k < ch.count; ++k) {
      const std::uint32_t* c = local[k].data();
      for (std::size_t b = r.begin(); b != r.end(); ++b) counts[b] += c[b];
    }
  });
}

// All chunks into the one result array with relaxed atomic increments (large, sparse 3D
// histograms, where per-chunk copies would not fit the memory budget).
template <int D>
void count_shared(const Classifier<D>& classify, const Chunks& ch, std::vector<Tally>& tallies,
                  std::vector<std::uint64_t>& counts) {
  tbb::parallel_for(std::size_t{0}, ch.count, [&](std::size_t k) {
    for (std::size_t i = ch.begin(k); i < ch.end(k); ++i)
      if (const auto f = classify(i, tallies[k]); f >= 0)
        std::atomic_ref<std::uint64_t>(counts[static_cast<std::size_t>(f)])
            .fetch_add(1, std::memory_order_relaxed);
  });
}

template <int D>
void accumulate(const Classifier<D>& classify, std::size_t n, Histogram& h) {
  const Chunks ch(n);
  std::vector<Tally> tallies(ch.count);
  if (ch.count == 1) {  // small input: one pass straight into the result
    for (std::size_t i = 0; i < n; ++i)
      if (const auto f = classify(i, tallies[0]); f >= 0) ++h.counts[static_cast<std::size_t>(f)];
  } else if (ch.count * h.counts.size() * sizeof(std::uint32_t) <= kLocalBudgetBytes) {
    count_local(classify, ch, tallies, h.counts);
  } else {
    count_shared(classify, ch, tallies, h.counts);
  }
  for (const auto& t : tallies) {
    h.out_of_range += t.out_of_range;
    h.nonfinite += t.nonfinite;
    h.excluded += t.excluded;
  }
  h.samples = n - h.out_of_range - h.nonfinite - h.excluded;
}

void validate(const std::vector<Axis>& axes, const std::vector<std::span<const float>>& data,
              std::span<const std::uint8_t> excluded) {
  if (axes.empty() || axes.size() > 3)
    throw Error("", "histogram", "needs 1 to 3 axes, got " + std::to_string(axes.size()));
  if (data.size() != axes.size())
    throw Error("", "histogram", "one data array per axis is needed");
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const Axis& ax = axes[a];
    if (ax.bins < 1 || ax.bins > kMaxBins)
      throw Error("", quantity_name(ax.quantity), "bins must be in 1.." + std::to_string(kMaxBins));
    if (!(std::isfinite(ax.min) && std::isfinite(ax.max) && ax.min < ax.max))
      throw Error("", quantity_name(ax.quantity), "axis range needs finite min < max");
    if (data[a].size() != data[0].size())
      throw Error("", quantity_name(ax.quantity), "data arrays differ in length");
  }
  if (!excluded.empty() && excluded.size() != data[0].size())
    throw Error("", "histogram", "exclusion mask length differs from the data's");
}

// The overflow and underflow rows (Histogram::overflow): a second pass, taken only when
// something was out of range. Chunks count into their own rows, added in chunk order.
void edge_rows(const std::vector<Axis>& axes, const std::vector<std::span<const float>>& data,
               std::span<const std::uint8_t> excluded, Histogram& h) {
  const std::size_t last = axes.size() - 1, n = data[0].size();
  std::size_t row = 1;
  for (std::size_t a = 0; a < last; ++a) row *= static_cast<std::size_t>(axes[a].bins);
  std::vector<detail::Binning> bin;
  for (const auto& a : axes) bin.emplace_back(a);
  const Chunks ch(n);
  std::vector<std::vector<std::uint64_t>> parts(ch.count);
  tbb::parallel_for(std::size_t{0}, ch.count, [&](std::size_t k) {
    std::vector<std::uint64_t>& p = parts[k];
    for (std::size_t i = ch.begin(k); i < ch.end(k); ++i) {
      if (!excluded.empty() && excluded[i] != 0) continue;
      const float v = data[last][i];
      if (!std::isfinite(v) || (v >= axes[last].min && v <= axes[last].max)) continue;
      std::size_t flat = 0, stride = 1;
      bool inside = true;
      for (std::size_t a = 0; a < last && inside; ++a) {
        const float x = data[a][i];
        const int b = std::isfinite(x) ? bin[a](x) : -1;
        inside = b >= 0;
        flat += static_cast<std::size_t>(b) * stride;
        stride *= static_cast<std::size_t>(axes[a].bins);
      }
      if (!inside) continue;
      if (p.empty()) p.assign(2 * row, 0);
      ++p[(v > axes[last].max ? 0 : row) + flat];
    }
  });
  std::vector<std::uint64_t> sum;
  for (const auto& p : parts) {
    if (p.empty()) continue;
    if (sum.empty()) sum.assign(2 * row, 0);
    for (std::size_t b = 0; b < 2 * row; ++b) sum[b] += p[b];
  }
  if (sum.empty()) return;
  const auto any = [&](std::size_t from) {
    return std::any_of(sum.begin() + static_cast<std::ptrdiff_t>(from),
                       sum.begin() + static_cast<std::ptrdiff_t>(from + row),
                       [](std::uint64_t c) { return c != 0; });
  };
  if (any(0)) h.overflow.assign(sum.begin(), sum.begin() + static_cast<std::ptrdiff_t>(row));
  if (any(row)) h.underflow.assign(sum.begin() + static_cast<std::ptrdiff_t>(row), sum.end());
}

}  // namespace

Histogram histogram(const std::vector<Axis>& axes, const std::vector<std::span<const float>>& data,
                    std::span<const std::uint8_t> excluded) {
  validate(axes, data, excluded);
  Histogram h;
  h.axes = axes;
  std::size_t nbins = 1;
  for (const auto& a : axes) nbins *= static_cast<std::size_t>(a.bins);
  h.counts.assign(nbins, 0);
  const std::size_t n = data[0].size();
  switch (axes.size()) {
    case 1: accumulate(make_classifier<1>(axes, data, excluded), n, h); break;
    case 2: accumulate(make_classifier<2>(axes, data, excluded), n, h); break;
    default: accumulate(make_classifier<3>(axes, data, excluded), n, h); break;
  }
  if (h.out_of_range > 0) edge_rows(axes, data, excluded, h);
  return h;
}

std::uint64_t Histogram::at(int x, int y, int z) const {
  const int nx = axes.empty() ? 0 : axes[0].bins;
  const int ny = axes.size() > 1 ? axes[1].bins : 1;
  const int nz = axes.size() > 2 ? axes[2].bins : 1;
  if (x < 0 || x >= nx || y < 0 || y >= ny || z < 0 || z >= nz)
    throw Error("", "histogram", "bin (" + std::to_string(x) + ", " + std::to_string(y) + ", " +
                                     std::to_string(z) + ") is outside the histogram");
  return counts[static_cast<std::size_t>(x) +
                static_cast<std::size_t>(nx) *
                    (static_cast<std::size_t>(y) + static_cast<std::size_t>(ny) * static_cast<std::size_t>(z))];
}

std::uint64_t Histogram::max_count() const {
  return counts.empty() ? 0 : *std::max_element(counts.begin(), counts.end());
}

std::uint64_t Histogram::total() const {
  return std::accumulate(counts.begin(), counts.end(), std::uint64_t{0});
}
std::uint64_t Histogram::overflow_total() const {
  return std::accumulate(overflow.begin(), overflow.end(), std::uint64_t{0});
}
std::uint64_t Histogram::underflow_total() const {
  return std::accumulate(underflow.begin(), underflow.end(), std::uint64_t{0});
}

}  // namespace volsig::hist
