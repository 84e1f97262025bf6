// SPDX-License-Identifier: MIT
// The exact sum (src/hist/exact_sum.hpp) against Python's math.fsum (Shewchuk's correctly
// rounded sum, a peer that shares no code): sets with heavy cancellation, wide exponent
// ranges and subnormals; the same bits in any order, split and merged in any way, and
// through the digits the ranks exchange.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <random>

#include "hist/exact_sum.hpp"
#include "support/test_support.hpp"

namespace volsig::test {
namespace {

using hist::detail::ExactSum;

std::vector<double> terms(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> v;
  for (int i = 0; i < 3000; ++i) v.push_back(u(rng) * std::ldexp(1.0, static_cast<int>(rng() % 200) - 100));
  // Cancellation: large terms and their negatives around small ones.
  for (int i = 0; i < 200; ++i) {
    const double big = u(rng) * 1e300;
    v.push_back(big);
    v.push_back(1e-300 * u(rng));
    v.push_back(-big);
  }
  v.push_back(4.9406564584124654e-324);  // the smallest subnormal
  v.push_back(-2.2250738585072009e-308);
  v.push_back(1.7976931348623157e308);
  v.push_back(-1.7976931348623157e308);
  return v;
}

double ulp_distance(double a, double b) {
  if (a == b) return 0;
  return std::abs(static_cast<double>(std::bit_cast<std::int64_t>(a) - std::bit_cast<std::int64_t>(b)));
}

TEST(ExactSum, AgreesWithPythonsFsumToAUnitInTheLastPlace) {
  TempDir dir;
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const std::vector<double> v = terms(seed);
    std::string text;
    char buf[40];
    for (const double x : v) {
      std::snprintf(buf, sizeof buf, "%a\n", x);
      text += buf;
    }
    write_text(dir / "terms.txt", text);
    const RunResult py = run_python(
        "import math, sys\n"
        "v = [float.fromhex(l) for l in open(sys.argv[1]) if l.strip()]\n"
        "print(math.fsum(v).hex())\n",
        {(dir / "terms.txt").string()});
    ASSERT_EQ(py.exit_code, 0) << py.err;
    const double reference = std::stod(py.out);  // C++ reads the hexadecimal form exactly
    ExactSum s;
    for (const double x : v) s.add(x);
    EXPECT_LE(ulp_distance(s.value(), reference), 1.0) << s.value() << " against " << reference;
  }
}

TEST(ExactSum, TheSameBitsInAnyOrderAndAnySplit) {
  std::vector<double> v = terms(7);
  ExactSum whole;
  for (const double x : v) whole.add(x);
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    std::shuffle(v.begin(), v.end(), rng);
    // Three parts, merged in another order, one of them through its digits.
    ExactSum a, b, c;
    for (std::size_t i = 0; i < v.size(); ++i) (i % 3 == 0 ? a : i % 3 == 1 ? b : c).add(v[i]);
    ExactSum merged = ExactSum::from_digits(c.digits());
    merged.merge(a);
    merged.merge(b);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(merged.value()), std::bit_cast<std::uint64_t>(whole.value()));
    // Digits added as the ranks add them (64-bit words with wrap-around).
    std::vector<std::uint64_t> d = a.digits();
    const std::vector<std::uint64_t> db = b.digits(), dc = c.digits();
    for (std::size_t i = 0; i < d.size(); ++i) d[i] += db[i] + dc[i];
    EXPECT_EQ(std::bit_cast<std::uint64_t>(ExactSum::from_digits(d).value()),
              std::bit_cast<std::uint64_t>(whole.value()));
  }
}

TEST(ExactSum, SmallCasesAreExact) {
  ExactSum s;
  EXPECT_EQ(s.value(), 0.0);
  s.add(1e16);
  s.add(1.0);
  s.add(-1e16);
  EXPECT_EQ(s.value(), 1.0);  // a plain double sum gives 0
  ExactSum t;
  t.add(-0.5);
  t.add(0.25);
  EXPECT_EQ(t.value(), -0.25);
}

}  // namespace
}  // namespace volsig::test
