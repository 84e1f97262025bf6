// SPDX-License-Identifier: MIT
// The exact sum of doubles (exact_sum.hpp).
#include "exact_sum.hpp"

#include <bit>
#include <cmath>
#include <string>

#include "volsig/error.hpp"

namespace volsig::hist::detail {

namespace {

constexpr int kOffset = 1138;  // 2^-1138 is bit 0: below the smallest subnormal's 2^-1074
constexpr std::int64_t kBase = std::int64_t{1} << 32;
constexpr int kExponents = 2048;

}  // namespace

ExactSum::ExactSum() : bucket_(kExponents, 0) {}

void ExactSum::add(double v) {
  const auto bits = std::bit_cast<std::uint64_t>(v);
  int e = static_cast<int>((bits >> 52) & 0x7ff);
  auto m = static_cast<Int128>(bits & ((std::uint64_t{1} << 52) - 1));
  if (e != 0) m |= static_cast<Int128>(1) << 52;  // normal: the hidden bit
  else e = 1;                                        // subnormal: 2^-1074 per unit as well
  bucket_[static_cast<std::size_t>(e)] += (bits >> 63) != 0 ? -m : m;
}

void ExactSum::fold() {
  for (int e = 0; e < kExponents; ++e) {
    Int128 b = bucket_[static_cast<std::size_t>(e)];
    if (b == 0) continue;
    bucket_[static_cast<std::size_t>(e)] = 0;
    // b · 2^(e − 1075): in two 64-bit halves, each shifted into three 32-bit digits.
    const std::int64_t sign = b < 0 ? -1 : 1;
    const UInt128 mag = static_cast<UInt128>(b < 0 ? -b : b);
    for (int half = 0; half < 2; ++half) {
      const auto part = static_cast<std::uint64_t>(mag >> (64 * half));
      if (part == 0) continue;
      const int p = e - 1075 + kOffset + 64 * half;
      const UInt128 shifted = static_cast<UInt128>(part) << (p % 32);
      const int at = p / 32;
      for (int d = 0; d < 4 && at + d < kDigits; ++d)
        digit_[at + d] += sign * static_cast<std::int64_t>((shifted >> (32 * d)) & 0xffffffffu);
    }
    normalise();
  }
}

void ExactSum::normalise() {
  for (int i = 0; i + 1 < kDigits; ++i) {
    const std::int64_t carry = digit_[i] >> 32;  // floor division by 2^32 (arithmetic shift)
    digit_[i] -= carry * kBase;
    digit_[i + 1] += carry;
  }
}

void ExactSum::merge(const ExactSum& o) {
  for (int e = 0; e < kExponents; ++e) bucket_[static_cast<std::size_t>(e)] += o.bucket_[static_cast<std::size_t>(e)];
  for (int i = 0; i < kDigits; ++i) digit_[i] += o.digit_[i];
  normalise();
}

double ExactSum::value() const {
  ExactSum c = *this;
  c.fold();
  // A negative sum's canonical digits are its two's complement (a top digit of −1 over
  // digits near 2^32): the magnitude's digits instead, so that the terms added below all
  // have one sign and fall by 2^32 each (no cancellation).
  const bool negative = c.digit_[kDigits - 1] < 0;
  if (negative) {
    for (auto& d : c.digit_) d = -d;
    c.normalise();
  }
  double sum = 0;
  for (int i = kDigits - 1; i >= 0; --i)
    if (c.digit_[i] != 0) sum += std::ldexp(static_cast<double>(c.digit_[i]), 32 * i - kOffset);
  return negative ? -sum : sum;
}

std::vector<std::uint64_t> ExactSum::digits() const {
  ExactSum c = *this;
  c.fold();
  std::vector<std::uint64_t> out(kDigits);
  for (int i = 0; i < kDigits; ++i) out[static_cast<std::size_t>(i)] = static_cast<std::uint64_t>(c.digit_[i]);
  return out;
}

ExactSum ExactSum::from_digits(const std::vector<std::uint64_t>& digits) {
  if (digits.size() != static_cast<std::size_t>(kDigits))
    throw Error("", "sum", "expected " + std::to_string(kDigits) + " digits, got " + std::to_string(digits.size()));
  ExactSum s;
  for (int i = 0; i < kDigits; ++i) s.digit_[i] = static_cast<std::int64_t>(digits[static_cast<std::size_t>(i)]);
  s.normalise();
  return s;
}

}  // namespace volsig::hist::detail
