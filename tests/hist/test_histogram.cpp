// SPDX-License-Identifier: MIT
// Histograms (METHODS.md §5) against numpy bin for bin, the closed last bin, out-of-range,
// non-finite and excluded counts, and independence of the thread count.
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/histogram.hpp"

namespace volsig::hist {
namespace {

namespace fs = std::filesystem;

void write_f32(const fs::path& p, const std::vector<float>& v) {
  std::ofstream(p, std::ios::binary)
      .write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * 4));
}

std::string exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// numpy's counts for the same float32 data, cast to float64, over our axes' exact ranges
// (so both sides use the same float64 edges), flattened x fastest like Histogram::counts.
std::vector<std::uint64_t> numpy_counts(const std::vector<Axis>& axes,
                                        const std::vector<std::vector<float>>& cols) {
  volsig::test::TempDir dir;
  std::vector<std::string> args;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const auto f = dir / ("c" + std::to_string(a) + ".f32");
    write_f32(f, cols[a]);
    args.insert(args.end(), {f.string(), std::to_string(axes[a].bins), exact(axes[a].min),
                             exact(axes[a].max)});
  }
  const auto r = volsig::test::run_python(R"(
import numpy as np, sys
a = sys.argv[1:]
cols, bins, ranges = [], [], []
for i in range(0, len(a), 4):
    cols.append(np.fromfile(a[i], dtype=np.float32).astype(np.float64))
    bins.append(int(a[i + 1])); ranges.append((float(a[i + 2]), float(a[i + 3])))
if len(cols) == 1:
    h, _ = np.histogram(cols[0], bins=bins[0], range=ranges[0])
elif len(cols) == 2:
    h, _, _ = np.histogram2d(cols[0], cols[1], bins=bins, range=ranges)
else:
    h, _ = np.histogramdd(np.stack(cols, axis=1), bins=bins, range=ranges)
print(*np.asarray(h, dtype=np.int64).transpose().ravel())
)",
                                          args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::uint64_t> out;
  std::istringstream in(r.out);
  for (std::uint64_t c; in >> c;) out.push_back(c);
  return out;
}

std::vector<std::span<const float>> spans(const std::vector<std::vector<float>>& cols) {
  return {cols.begin(), cols.end()};
}

void expect_invariant(const Histogram& h, std::size_t n) {
  EXPECT_EQ(h.samples + h.out_of_range + h.nonfinite + h.excluded, n);
  EXPECT_EQ(h.total(), h.samples);
}

TEST(Histogram, OneDMatchesNumpyBinForBin) {
  std::mt19937 rng(1);
  std::normal_distribution<float> gauss(0.3f, 2.0f);
  std::vector<float> v(200001);
  for (auto& x : v) x = gauss(rng);
  // 8-bit data over [0, 255] puts samples exactly on bin edges; with 155, 201 or 215 bins
  // the scaled first guess (v − min)·bins/(max − min) lands one bin off for some of them,
  // which only the correction against numpy's linspace edges settles.
  std::vector<float> q(100000);
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = static_cast<float>(i % 256);
  for (const auto& [data, bins] : std::vector<std::pair<std::vector<float>*, int>>{
           {&v, 256}, {&v, 1}, {&v, 1000}, {&q, 100}, {&q, 255}, {&q, 7}, {&q, 155}, {&q, 201},
           {&q, 215}}) {
    const Axis a = make_axis(Quantity::value, bins, {}, *data);
    const Histogram h = histogram({a}, {*data});
    EXPECT_EQ(h.counts, numpy_counts({a}, {*data})) << bins << " bins";
    EXPECT_EQ(h.out_of_range, 0u);
    expect_invariant(h, data->size());
  }
}

TEST(Histogram, TwoDMatchesNumpyBinForBin) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(-1.0f, 3.0f);
  std::vector<std::vector<float>> cols(2, std::vector<float>(300000));
  for (std::size_t i = 0; i < cols[0].size(); ++i) {
    cols[0][i] = u(rng);
    cols[1][i] = std::round(u(rng) * 64.0f) / 64.0f;  // on edges of a 256-bin axis over [-1, 3]
    if (i % 2 == 0) cols[0][i] = static_cast<float>(i % 256);  // 8-bit values, as above
  }
  for (const auto& [nx, ny] : std::vector<std::pair<int, int>>{{256, 256}, {512, 512}, {215, 256}}) {
    const std::vector<Axis> axes{make_axis(Quantity::value, nx, parse_range("0:255", "r"), cols[0]),
                                 make_axis(Quantity::gradmag, ny, parse_range("-0.5:2.5", "r"), cols[1])};
    const Histogram h = histogram(axes, spans(cols));
    EXPECT_EQ(h.counts, numpy_counts(axes, cols)) << nx << "x" << ny;
    EXPECT_GT(h.out_of_range, 0u);  // the given y range cuts samples off
    expect_invariant(h, cols[0].size());
  }
}

TEST(Histogram, ThreeDMatchesNumpyWithOutOfRange) {
  std::mt19937 rng(3);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::vector<std::vector<float>> cols(3, std::vector<float>(100000));
  for (auto& c : cols)
    for (auto& x : c) x = g(rng);
  const std::vector<Axis> axes{Axis{.quantity = Quantity::value, .bins = 16, .min = -2, .max = 2},
                               Axis{.quantity = Quantity::gradmag, .bins = 8, .min = -1, .max = 3},
                               Axis{.quantity = Quantity::d2, .bins = 4, .min = -1.5, .max = 1.5}};
  const Histogram h = histogram(axes, spans(cols));
  EXPECT_EQ(h.counts, numpy_counts(axes, cols));
  expect_invariant(h, 100000);
  EXPECT_EQ(h.at(3, 2, 1), h.counts[3 + 16 * (2 + 8 * 1)]);
}

TEST(Histogram, MaxFallsInLastBin) {
  const std::vector<float> v{0.0f, 0.5f, 1.0f, 1.0f};
  const Histogram h = histogram({Axis{.quantity = Quantity::value, .bins = 2, .min = 0, .max = 1}}, {v});
  EXPECT_EQ(h.counts, (std::vector<std::uint64_t>{1, 3}));
  const Axis a = make_axis(Quantity::value, 5, {}, v);
  EXPECT_EQ(histogram({a}, {v}).at(4), 2u);
}

TEST(Histogram, OutsideGivenRangeCountedNotClamped) {
  const std::vector<float> v{-0.1f, 0.2f, 1.0000001f, 0.7f, 5.0f};
  const Histogram h = histogram({Axis{.quantity = Quantity::value, .bins = 2, .min = 0, .max = 1}}, {v});
  EXPECT_EQ(h.counts, (std::vector<std::uint64_t>{1, 1}));
  EXPECT_EQ(h.out_of_range, 3u);
  expect_invariant(h, v.size());
}

TEST(Histogram, NonfiniteAndExcludedCounted) {
  const float nan = std::nanf(""), inf = INFINITY;
  const std::vector<std::vector<float>> cols{{0.1f, inf, 0.5f, 0.9f, nan, 0.2f, 2.0f},
                                             {0.1f, 0.5f, nan, 0.9f, 0.3f, 0.2f, 0.5f}};
  const std::vector<std::uint8_t> mask{0, 0, 0, 0, 1, 1, 0};
  const std::vector<Axis> axes{Axis{.quantity = Quantity::value, .bins = 2},
                               Axis{.quantity = Quantity::gradmag, .bins = 2}};
  const Histogram h = histogram(axes, spans(cols), mask);
  EXPECT_EQ(h.nonfinite, 2u);     // samples 1 and 2 (sample 4 is masked first)
  EXPECT_EQ(h.excluded, 2u);      // samples 4 and 5
  EXPECT_EQ(h.out_of_range, 1u);  // sample 6
  EXPECT_EQ(h.samples, 2u);
  EXPECT_EQ(h.at(0, 0), 1u);
  EXPECT_EQ(h.at(1, 1), 1u);
  expect_invariant(h, 7);
}

TEST(Histogram, IndependentOfThreadCount) {
  std::mt19937 rng(4);
  std::normal_distribution<float> g(0.0f, 1.0f);
  const std::size_t n = 3'000'000;
  std::vector<std::vector<float>> cols(3, std::vector<float>(n));
  std::vector<std::uint8_t> mask(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (auto& c : cols) c[i] = g(rng);
    mask[i] = (i % 97 == 0);
    if (i % 1001 == 0) cols[1][i] = std::nanf("");
  }
  const std::vector<Axis> axes{make_axis(Quantity::value, 512, {}, cols[0]),
                               Axis{.quantity = Quantity::gradmag, .bins = 512, .min = -2, .max = 2}};
  const auto run2 = [&] { return histogram(axes, {cols[0], cols[1]}, mask); };
  Histogram one;
  {
    tbb::global_control serial(tbb::global_control::max_allowed_parallelism, 1);
    one = run2();
  }
  Histogram many = run2();
  // Eight threads (raising TBB's worker limit, which is the core count): more chunks than
  // this machine may have cores.
  tbb::global_control allow(tbb::global_control::max_allowed_parallelism, 8);
  tbb::task_arena wide(8);
  Histogram eight;
  wide.execute([&] { eight = run2(); });
  for (const Histogram* h : {&many, &eight}) {
    EXPECT_EQ(h->counts, one.counts);
    EXPECT_EQ(h->out_of_range, one.out_of_range);
    EXPECT_EQ(h->nonfinite, one.nonfinite);
    EXPECT_EQ(h->excluded, one.excluded);
  }
  expect_invariant(one, n);
  // A large 3D histogram takes the shared-array path (local copies would not fit the
  // memory budget with eight chunks): still exact and identical.
  const std::vector<Axis> big{Axis{.quantity = Quantity::value, .bins = 1024, .min = -3, .max = 3},
                              Axis{.quantity = Quantity::gradmag, .bins = 1024, .min = -3, .max = 3},
                              Axis{.quantity = Quantity::d2, .bins = 16, .min = -3, .max = 3}};
  const std::vector<std::span<const float>> c3{cols[0], cols[1], cols[2]};
  Histogram b1, b8;
  {
    tbb::global_control serial(tbb::global_control::max_allowed_parallelism, 1);
    b1 = histogram(big, c3, mask);
  }
  wide.execute([&] { b8 = histogram(big, c3, mask); });
  EXPECT_TRUE(b1.counts == b8.counts);
  EXPECT_EQ(b1.out_of_range, b8.out_of_range);
  expect_invariant(b8, n);
}

TEST(Histogram, RejectsBadInput) {
  const std::vector<float> v{0, 1}, w{0};
  const Axis a{.quantity = Quantity::value, .bins = 4};
  EXPECT_THROW(histogram({}, {}), Error);
  EXPECT_THROW(histogram({a, a, a, a}, {v, v, v, v}), Error);
  EXPECT_THROW(histogram({a, a}, {v}), Error);
  EXPECT_THROW(histogram({a, a}, {v, w}), Error);
  EXPECT_THROW(histogram({a}, {v}, std::vector<std::uint8_t>{0}), Error);
  EXPECT_THROW(histogram({Axis{.quantity = Quantity::value, .bins = 0}}, {v}), Error);
  EXPECT_THROW(histogram({Axis{.quantity = Quantity::value, .bins = 2, .min = 1, .max = 1}}, {v}), Error);
  const Histogram h = histogram({a}, {v});
  EXPECT_THROW(h.at(4), Error);
  EXPECT_THROW(h.at(0, 1), Error);
  EXPECT_EQ(h.max_count(), 1u);
}

TEST(Histogram, EmptyInputGivesEmptyCounts) {
  const std::vector<float> v;
  const Histogram h = histogram({Axis{.quantity = Quantity::value, .bins = 3}}, {v});
  EXPECT_EQ(h.counts, (std::vector<std::uint64_t>{0, 0, 0}));
  EXPECT_EQ(h.max_count(), 0u);
  expect_invariant(h, 0);
}

}  // namespace
}  // namespace volsig::hist
