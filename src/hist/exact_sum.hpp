// SPDX-License-Identifier: MIT
#pragma once
// The exact sum of doubles: terms are added, as integers, into one bucket per binary
// exponent (a double is m · 2^(e − 1075) with m < 2^53: a 128-bit bucket takes 2^74 of them
// before it could overflow), and the buckets are folded, when asked, into a fixed-point
// accumulator wide enough for any sum of doubles (Kulisch's long accumulator) in 32-bit
// digits. The sum does not depend on the order of its terms, so threads, blocks and ranks
// may add their parts in any order and round once: the outlier filter's mean and deviation
// (METHODS.md §4) are the same for any thread count, block size and number of ranks.
#include <array>
#include <cstdint>
#include <vector>

namespace volsig::hist::detail {

// GCC's and clang's 128-bit integers (__extension__: not ISO C++, said once here).
__extension__ typedef __int128 Int128;
__extension__ typedef unsigned __int128 UInt128;

class ExactSum {
 public:
  static constexpr int kDigits = 72;  // bit 0 of digit 0 is 2^-1138: every double, with headroom

  ExactSum();
  void add(double v);  // v finite
  void merge(const ExactSum& o);
  // The sum rounded to a double: a function of the exact sum alone (its canonical digits
  // added from the top), within a few units in the last place of it.
  double value() const;

  // The canonical digits (every digit in [0, 2^32) but the top, which carries the sign), as
  // 64-bit words that ranks can add with wrap-around, and a sum made of such added digits.
  std::vector<std::uint64_t> digits() const;
  static ExactSum from_digits(const std::vector<std::uint64_t>& digits);

 private:
  void fold();       // the buckets into the digits
  void normalise();  // carries: every digit but the top into [0, 2^32)
  std::vector<Int128> bucket_;  // Σ ±m per biased exponent e (2048)
  std::array<std::int64_t, kDigits> digit_{};
};

}  // namespace volsig::hist::detail
