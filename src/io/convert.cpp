// SPDX-License-Identifier: MIT
#include "io/convert.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "volsig/error.hpp"
#include "volsig/huge_pages.hpp"
#include "volsig/read_cancel.hpp"

namespace volsig::io::detail {

void orthonormalise(std::array<double, 9>& m) {
  auto column = [&m](int c) { return std::array<double, 3>{m[static_cast<std::size_t>(c)], m[static_cast<std::size_t>(3 + c)], m[static_cast<std::size_t>(6 + c)]}; };
  auto dot = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  };
  auto unit = [&dot](std::array<double, 3> a) {
    const double n = std::sqrt(dot(a, a));
    if (n > 0)
      for (double& v : a) v /= n;
    return a;
  };
  const std::array<double, 3> x = unit(column(0));
  std::array<double, 3> y = column(1);
  const double xy = dot(x, y);
  for (int r = 0; r < 3; ++r) y[static_cast<std::size_t>(r)] -= xy * x[static_cast<std::size_t>(r)];
  y = unit(y);
  std::array<double, 3> z{x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
  if (dot(z, column(2)) < 0)
    for (double& v : z) v = -v;  // a left-handed frame stays left-handed
  for (int r = 0; r < 3; ++r) {
    m[static_cast<std::size_t>(3 * r)] = x[static_cast<std::size_t>(r)];
    m[static_cast<std::size_t>(3 * r + 1)] = y[static_cast<std::size_t>(r)];
    m[static_cast<std::size_t>(3 * r + 2)] = z[static_cast<std::size_t>(r)];
  }
}

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

namespace {

// "32 GiB": what a sample count takes as floats, for the messages below.
std::string float_bytes(std::uint64_t samples) {
  const double bytes = static_cast<double>(samples) * sizeof(float);
  static const char* const units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  double v = bytes;
  int u = 0;
  while (v >= 1024 && u < 6) {
    v /= 1024;
    ++u;
  }
  char buf[48];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.3g %s", v, units[u]);
  return buf;
}

std::string over_limit(std::uint64_t count_or_zero, std::uint64_t max_samples) {
  const std::string claim =
      count_or_zero == 0 ? std::string("more than ") + float_bytes(max_samples)
                         : float_bytes(count_or_zero);
  return " (" + claim + " as floats), more than the limit of " + std::to_string(max_samples) +
         " samples (" + float_bytes(max_samples) +
         "; --max-memory sets it, by default the available memory): refused before allocating";
}

}  // namespace

void check_sample_count(std::uint64_t count, std::uint64_t max_samples, const std::string& file,
                        const std::string& field) {
  if (count == 0) throw Error(file, field, "expected at least one sample, got 0");
  if (count > max_samples)
    throw Error(file, field, "claims " + std::to_string(count) + " samples" + over_limit(count, max_samples));
}

std::uint64_t checked_product(std::int64_t a, std::int64_t b, std::int64_t c,
                              std::uint64_t max_samples, const std::string& file,
                              const std::string& field) {
  for (std::int64_t d : {a, b, c})
    if (d < 1)
      throw Error(file, field, "expected sizes ≥ 1, got " + std::to_string(a) + " " +
                                   std::to_string(b) + " " + std::to_string(c));
  // Divisions, not products, so that no size can overflow 64 bits whatever the limit.
  const auto ua = static_cast<std::uint64_t>(a), ub = static_cast<std::uint64_t>(b),
             uc = static_cast<std::uint64_t>(c);
  const bool over = ua > max_samples || ub > max_samples / ua || uc > max_samples / (ua * ub);
  if (over) {
    // The product is shown when it fits in 64 bits.
    const bool fits = ub <= UINT64_MAX / ua && uc <= UINT64_MAX / (ua * ub);
    throw Error(file, field,
                "sizes " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) +
                    " make " + (fits ? std::to_string(ua * ub * uc) : std::string("over 2^64")) +
                    " samples" + over_limit(fits ? ua * ub * uc : 0, max_samples));
  }
  return ua * ub * uc;
}

namespace {

template <typename T>
T load(const unsigned char* p, bool swap) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  if (swap && sizeof(T) > 1) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    std::reverse(b, b + sizeof(T));
    std::memcpy(&v, b, sizeof(T));
  }
  return v;
}

struct Accumulator {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  double sum = 0;
  std::size_t finite = 0, nonfinite = 0;
};

template <typename T>
void convert_typed(const unsigned char* src, std::size_t n, bool swap, float* out,
                   Accumulator& acc) {
  for (std::size_t i = 0; i < n; ++i) {
    const T v = load<T>(src + i * sizeof(T), swap);
    const double d = static_cast<double>(v);
    out[i] = static_cast<float>(v);
    if (std::isfinite(d)) {
      acc.min = std::min(acc.min, d);
      acc.max = std::max(acc.max, d);
      acc.sum += d;
      ++acc.finite;
    } else {
      ++acc.nonfinite;
    }
  }
}

void convert_any(const void* data, ScalarType type, std::size_t n, bool swap, float* out,
                 Accumulator& acc) {
  const auto* src = static_cast<const unsigned char*>(data);
  switch (type) {
    case ScalarType::u8: return convert_typed<std::uint8_t>(src, n, swap, out, acc);
    case ScalarType::i8: return convert_typed<std::int8_t>(src, n, swap, out, acc);
    case ScalarType::u16: return convert_typed<std::uint16_t>(src, n, swap, out, acc);
    case ScalarType::i16: return convert_typed<std::int16_t>(src, n, swap, out, acc);
    case ScalarType::u32: return convert_typed<std::uint32_t>(src, n, swap, out, acc);
    case ScalarType::i32: return convert_typed<std::int32_t>(src, n, swap, out, acc);
    case ScalarType::u64: return convert_typed<std::uint64_t>(src, n, swap, out, acc);
    case ScalarType::i64: return convert_typed<std::int64_t>(src, n, swap, out, acc);
    case ScalarType::f32: return convert_typed<float>(src, n, swap, out, acc);
    case ScalarType::f64: return convert_typed<double>(src, n, swap, out, acc);
  }
}

// The running state of a streaming conversion is kept in a ScalarStats: min/max as is,
// `mean` holding the running sum until finish_field divides it.
void merge(ScalarStats& s, const Accumulator& a) {
  if (a.finite > 0) {
    s.min = s.finite ? std::min(s.min, a.min) : a.min;
    s.max = s.finite ? std::max(s.max, a.max) : a.max;
    s.mean = (s.finite ? s.mean : 0.0) + a.sum;
  }
  s.finite += a.finite;
  s.nonfinite += a.nonfinite;
}

}  // namespace

void convert_chunk(const void* data, ScalarType type, std::size_t count, bool swap_bytes,
                   float* out, ScalarStats& original_accumulator) {
  Accumulator acc;
  convert_any(data, type, count, swap_bytes, out, acc);
  merge(original_accumulator, acc);
}

void finish_field(ScalarField& field, const ScalarStats& original) {
  field.original = original;
  if (original.finite > 0)
    field.original.mean = original.mean / static_cast<double>(original.finite);
  else
    field.original.mean = field.original.min = field.original.max =
        std::numeric_limits<double>::quiet_NaN();
  field.stats = compute_stats(field.values);
}

void finish_float_field(ScalarField& field) {
  field.stats = compute_stats(field.values);
  field.original = field.stats;
}

void convert_to_field(const void* data, ScalarType type, std::size_t count, bool swap_bytes,
                      ScalarField& field) {
  resize_on_huge_pages(field.values.own(), count);
  field.original_type = type;
  ScalarStats acc;
  // In blocks, so that a cancelled read stops within one (docs/PYTHON.md, Ctrl+C); a block
  // is large enough that the parallel conversion inside it stays efficient.
  constexpr std::size_t kBlock = std::size_t{1} << 25;
  const auto* bytes = static_cast<const unsigned char*>(data);
  float* out = field.values.own().data();
  for (std::size_t done = 0; done < count; done += kBlock) {
    check_read_cancelled();
    const std::size_t n = std::min(kBlock, count - done);
    convert_chunk(bytes + done * scalar_type_size(type), type, n, swap_bytes, out + done, acc);
  }
  finish_field(field, acc);
}

}  // namespace volsig::io::detail
