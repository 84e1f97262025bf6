// SPDX-License-Identifier: MIT
// Axis ranges (METHODS.md §5): parsing with exact error messages, automatic ranges that
// ignore NaN/Inf and excluded samples, percentiles against numpy.percentile, the bin rule.
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/histogram.hpp"

namespace volsig::hist {
namespace {

using Kind = RangeSpec::Kind;

TEST(Range, ParsesAutoGivenAndPercentile) {
  EXPECT_EQ(parse_range("", "--range").kind, Kind::automatic);
  EXPECT_EQ(parse_range("auto", "--range").kind, Kind::automatic);
  const RangeSpec g = parse_range("-1.5:2e3", "--range");
  EXPECT_EQ(g.kind, Kind::given);
  EXPECT_EQ(g.a, -1.5);
  EXPECT_EQ(g.b, 2000.0);
  const RangeSpec p = parse_range("p1:p99.5", "--range");
  EXPECT_EQ(p.kind, Kind::percentile);
  EXPECT_EQ(p.a, 1.0);
  EXPECT_EQ(p.b, 99.5);
  EXPECT_EQ(parse_range("p0:p100", "--range").b, 100.0);
}

TEST(Range, RejectsBadTextWithExactMessage) {
  for (const std::string bad : {"5:1", "1:1", "a:b", "1:", ":2", "1:2:3", "nan:1", "0:inf", "p1:99",
                                "p-1:p50", "p1:p101", "p50:p50", "12", "1e400:2"}) {
    try {
      parse_range(bad, "--value-range");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), "--value-range");
      EXPECT_EQ(e.detail().rfind("expected a:b, pLO:pHI, exact or auto, got '" + bad + "'", 0), 0u) << e.what();
    }
  }
  try {
    parse_range("5:1", "--r");
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "--r: expected a:b, pLO:pHI, exact or auto, got '5:1' (the lower bound must be less than the upper)");
  }
}

TEST(Range, AutomaticIgnoresNonfiniteAndExcluded) {
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<float> v{3, std::nanf(""), -2, inf, 7, -inf, 100};
  const std::vector<std::uint8_t> mask{0, 0, 0, 0, 0, 0, 1};
  const Axis a = make_axis(Quantity::value, 10, {}, v, mask);
  EXPECT_EQ(a.min, -2);
  EXPECT_EQ(a.max, 7);
  EXPECT_EQ(make_axis(Quantity::value, 10, {}, v).max, 100);
  EXPECT_EQ(a.quantity, Quantity::value);
  EXPECT_EQ(a.bins, 10);
}

TEST(Range, DegenerateRangeWidened) {
  const std::vector<float> v(50, 3.0f);
  const Axis a = make_axis(Quantity::value, 4, {}, v);
  EXPECT_EQ(a.min, 2.5);
  EXPECT_EQ(a.max, 3.5);
  EXPECT_GE(a.bin(3.0), 0);
  const Axis p = make_axis(Quantity::value, 4, parse_range("p10:p90", "r"), v);
  EXPECT_EQ(p.min, 2.5);
  EXPECT_EQ(p.max, 3.5);
  const Axis none = make_axis(Quantity::value, 4, {}, std::vector<float>{std::nanf("")});
  EXPECT_EQ(none.min, -0.5);
  EXPECT_EQ(none.max, 0.5);
}

TEST(Range, GivenRangeAsIsAndValidated) {
  const std::vector<float> v{0, 1000};
  const Axis a = make_axis(Quantity::gradmag, 8, parse_range("0.25:0.75", "r"), v);
  EXPECT_EQ(a.min, 0.25);
  EXPECT_EQ(a.max, 0.75);
  EXPECT_THROW(make_axis(Quantity::value, 8, {.kind = Kind::given, .a = 2, .b = 1}, v), Error);
  EXPECT_THROW(make_axis(Quantity::value, 8, {.kind = Kind::percentile, .a = -5, .b = 50}, v), Error);
}

TEST(Range, BinsValidated) {
  const std::vector<float> v{0, 1};
  EXPECT_THROW(make_axis(Quantity::value, 0, {}, v), Error);
  EXPECT_THROW(make_axis(Quantity::value, kMaxBins + 1, {}, v), Error);
  EXPECT_EQ(make_axis(Quantity::value, 1, {}, v).bins, 1);
  EXPECT_EQ(make_axis(Quantity::value, kMaxBins, {}, v).bins, kMaxBins);
  EXPECT_THROW(make_axis(Quantity::value, 4, {}, v, std::vector<std::uint8_t>{0}), Error);
}

TEST(Range, BinRuleClosedLastBin) {
  const Axis a{.quantity = Quantity::value, .bins = 4, .min = 0, .max = 1};
  EXPECT_EQ(a.bin(0.0), 0);
  EXPECT_EQ(a.bin(0.2499), 0);
  EXPECT_EQ(a.bin(0.25), 1);  // left edges belong to their bin
  EXPECT_EQ(a.bin(0.75), 3);
  EXPECT_EQ(a.bin(1.0), 3);   // max falls in the last bin
  EXPECT_EQ(a.bin(-1e-12), -1);
  EXPECT_EQ(a.bin(1.0 + 1e-12), -1);
  EXPECT_EQ(a.bin(std::nan("")), -1);
  EXPECT_EQ(a.bin(INFINITY), -1);
  EXPECT_DOUBLE_EQ(a.centre(0), 0.125);
  EXPECT_DOUBLE_EQ(a.centre(3), 0.875);
}

// Exact order statistics with numpy's default ("linear") interpolation.
TEST(Range, PercentilesMatchNumpy) {
  volsig::test::TempDir dir;
  std::mt19937 rng(7);
  std::lognormal_distribution<float> dist(0.0f, 1.5f);
  for (const std::size_t n : {1u, 2u, 1000u, 1001u, 100003u}) {
    std::vector<float> v(n);
    for (auto& x : v) x = std::round(dist(rng) * 8.0f) / 8.0f;  // many ties
    const auto file = dir / "p.f32";
    std::ofstream(file, std::ios::binary)
        .write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(n * 4));
    // Pairs with numbers that print exactly, so both sides see the same percentiles.
    const std::vector<std::pair<double, double>> pairs{
        {1, 99}, {0, 100}, {12.5, 87.25}, {50, 50.125}, {2.75, 3.0625}};
    std::string qs;
    for (const auto& [lo, hi] : pairs) qs += std::to_string(lo) + " " + std::to_string(hi) + " ";
    const auto r = volsig::test::run_python(
        "import numpy as np, sys\n"
        "d = np.fromfile(sys.argv[1], dtype=np.float32).astype(np.float64)\n"
        "q = [float(x) for x in sys.argv[2].split()]\n"
        "print(*[repr(float(x)) for x in np.percentile(d, q)])\n",
        {file.string(), qs});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::istringstream in(r.out);
    for (const auto& [lo, hi] : pairs) {
      double want_lo = 0, want_hi = 0;
      in >> want_lo >> want_hi;
      const Axis a = make_axis(Quantity::value, 16, {.kind = Kind::percentile, .a = lo, .b = hi}, v);
      if (want_lo == want_hi) {  // widened: a band of equal values
        EXPECT_DOUBLE_EQ(a.min, want_lo - 0.5);
        EXPECT_DOUBLE_EQ(a.max, want_hi + 0.5);
      } else {
        EXPECT_EQ(a.min, want_lo) << "n=" << n << " p" << lo;
        EXPECT_EQ(a.max, want_hi) << "n=" << n << " p" << hi;
      }
    }
  }
}

}  // namespace
}  // namespace volsig::hist
