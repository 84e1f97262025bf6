// SPDX-License-Identifier: MIT
#include "volsig/scalars.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace volsig {

namespace {
struct TypeEntry {
  ScalarType type;
  std::string_view name;
  std::size_t size;
};
constexpr std::array<TypeEntry, 10> kTypes{{
    {ScalarType::u8, "uint8", 1},   {ScalarType::i8, "int8", 1},
    {ScalarType::u16, "uint16", 2}, {ScalarType::i16, "int16", 2},
    {ScalarType::u32, "uint32", 4}, {ScalarType::i32, "int32", 4},
    {ScalarType::u64, "uint64", 8}, {ScalarType::i64, "int64", 8},
    {ScalarType::f32, "float32", 4}, {ScalarType::f64, "float64", 8},
}};
static_assert(kTypes.size() == static_cast<std::size_t>(ScalarType::f64) + 1,
              "every ScalarType needs one entry in kTypes");

struct Alias {
  std::string_view alias;
  ScalarType type;
};
// Names used by NRRD, VTK, MetaImage and C for the same types.
constexpr std::array<Alias, 33> kAliases{{
    {"u8", ScalarType::u8},       {"uchar", ScalarType::u8},
    {"unsigned_char", ScalarType::u8}, {"uint8_t", ScalarType::u8},
    {"i8", ScalarType::i8},       {"char", ScalarType::i8},
    {"signed_char", ScalarType::i8},   {"int8_t", ScalarType::i8},
    {"u16", ScalarType::u16},     {"ushort", ScalarType::u16},
    {"unsigned_short", ScalarType::u16}, {"uint16_t", ScalarType::u16},
    {"i16", ScalarType::i16},     {"short", ScalarType::i16},
    {"int16_t", ScalarType::i16}, {"u32", ScalarType::u32},
    {"uint", ScalarType::u32},    {"unsigned_int", ScalarType::u32},
    {"uint32_t", ScalarType::u32}, {"i32", ScalarType::i32},
    {"int", ScalarType::i32},     {"int32_t", ScalarType::i32},
    {"u64", ScalarType::u64},     {"uint64_t", ScalarType::u64},
    {"i64", ScalarType::i64},     {"int64_t", ScalarType::i64},
    {"f32", ScalarType::f32},     {"float", ScalarType::f32},
    {"float32_t", ScalarType::f32}, {"f64", ScalarType::f64},
    {"double", ScalarType::f64},  {"float64_t", ScalarType::f64},
    {"long", ScalarType::i64},
}};
}  // namespace

std::string_view scalar_type_name(ScalarType t) { return kTypes[static_cast<int>(t)].name; }
std::size_t scalar_type_size(ScalarType t) { return kTypes[static_cast<int>(t)].size; }

std::optional<ScalarType> parse_scalar_type(std::string_view name) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const auto& e : kTypes)
    if (e.name == lower) return e.type;
  for (const auto& a : kAliases)
    if (a.alias == lower) return a.type;
  return std::nullopt;
}

ScalarStats compute_stats(std::span<const float> values) {
  // Fixed blocks reduced in index order: the result does not depend on the thread count.
  constexpr std::size_t kBlock = 1 << 16;
  const std::size_t blocks = (values.size() + kBlock - 1) / kBlock;
  struct Partial {
    double min = INFINITY, max = -INFINITY, sum = 0;
    std::size_t finite = 0, nonfinite = 0;
  };
  std::vector<Partial> parts(blocks);
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    Partial p;
    const std::size_t end = std::min(values.size(), (b + 1) * kBlock);
    for (std::size_t i = b * kBlock; i < end; ++i) {
      const float v = values[i];
      if (std::isfinite(v)) {
        p.min = std::min(p.min, double(v));
        p.max = std::max(p.max, double(v));
        p.sum += v;
        ++p.finite;
      } else {
        ++p.nonfinite;
      }
    }
    parts[b] = p;
  });
  ScalarStats s;
  double sum = 0, mn = INFINITY, mx = -INFINITY;
  for (const auto& p : parts) {
    mn = std::min(mn, p.min);
    mx = std::max(mx, p.max);
    sum += p.sum;
    s.finite += p.finite;
    s.nonfinite += p.nonfinite;
  }
  if (s.finite > 0) {
    s.min = mn;
    s.max = mx;
    s.mean = sum / static_cast<double>(s.finite);
  }
  return s;
}

void update_stats(ScalarField& field) {
  field.stats = compute_stats(field.values);
  if (field.original_type == ScalarType::f32) field.original = field.stats;
}

}  // namespace volsig
