// SPDX-License-Identifier: MIT
#include <tbb/global_control.h>

#include <cmath>
#include <limits>
#include <random>

#include "support/test_support.hpp"
#include "volsig/scalars.hpp"

namespace volsig {
namespace {

TEST(ScalarTypes, NamesAndAliasesOfEveryFormat) {
  EXPECT_EQ(parse_scalar_type("uchar"), ScalarType::u8);        // NRRD
  EXPECT_EQ(parse_scalar_type("unsigned_char"), ScalarType::u8);  // VTK legacy
  EXPECT_EQ(parse_scalar_type("short"), ScalarType::i16);
  EXPECT_EQ(parse_scalar_type("uint16_t"), ScalarType::u16);
  EXPECT_EQ(parse_scalar_type("Float32"), ScalarType::f32);      // VTK XML
  EXPECT_EQ(parse_scalar_type("double"), ScalarType::f64);
  EXPECT_EQ(parse_scalar_type("int8"), ScalarType::i8);
  EXPECT_FALSE(parse_scalar_type("float16"));
  EXPECT_FALSE(parse_scalar_type(""));
  for (auto t : {ScalarType::u8, ScalarType::i8, ScalarType::u16, ScalarType::i16,
                 ScalarType::u32, ScalarType::i32, ScalarType::u64, ScalarType::i64,
                 ScalarType::f32, ScalarType::f64}) {
    EXPECT_EQ(parse_scalar_type(scalar_type_name(t)), t) << scalar_type_name(t);
  }
  EXPECT_EQ(scalar_type_size(ScalarType::i16), 2u);
  EXPECT_EQ(scalar_type_size(ScalarType::f64), 8u);
}

TEST(ScalarStats, NonFiniteValuesAreCountedAndExcluded) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<float> v{2, nan, -1, inf, 5, -inf};
  const ScalarStats s = compute_stats(v);
  EXPECT_EQ(s.finite, 3u);
  EXPECT_EQ(s.nonfinite, 3u);
  EXPECT_EQ(s.min, -1);
  EXPECT_EQ(s.max, 5);
  EXPECT_DOUBLE_EQ(s.mean, 2);
}

TEST(ScalarStats, AllNonFiniteGivesNaNRange) {
  const std::vector<float> v(10, std::numeric_limits<float>::quiet_NaN());
  const ScalarStats s = compute_stats(v);
  EXPECT_EQ(s.finite, 0u);
  EXPECT_TRUE(std::isnan(s.min));
  EXPECT_TRUE(std::isnan(s.mean));
}

TEST(ScalarStats, IndependentOfThreadCountAndMatchesASerialSum) {
  std::mt19937 rng(7);
  std::normal_distribution<float> d(3.0f, 10.0f);
  std::vector<float> v(1'000'003);
  for (float& x : v) x = d(rng);
  ScalarStats one;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = compute_stats(v);
  }
  const ScalarStats many = compute_stats(v);
  EXPECT_EQ(one.mean, many.mean);  // bitwise: the block reduction order is fixed
  long double sum = 0;
  float mn = v[0], mx = v[0];
  for (float x : v) {
    sum += x;
    mn = std::min(mn, x);
    mx = std::max(mx, x);
  }
  EXPECT_NEAR(many.mean, double(sum / v.size()), 1e-9);
  EXPECT_EQ(many.min, mn);
  EXPECT_EQ(many.max, mx);
}

}  // namespace
}  // namespace volsig
