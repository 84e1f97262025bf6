// SPDX-License-Identifier: MIT
// Viridis: matplotlib's endpoints and midpoint, clamping, and its defining property, a
// relative luminance that rises from dark to light.
#include <cmath>

#include "picture/picture_test_util.hpp"
#include "support/test_support.hpp"
#include "volsig/picture.hpp"

namespace volsig::picture {
namespace {

using testing_util::luminance;
using testing_util::same;

TEST(Colormap, MatchesMatplotlibAtKnownPoints) {
  EXPECT_TRUE(same(viridis(0.0), Rgb8{68, 1, 84}));     // #440154
  EXPECT_TRUE(same(viridis(1.0), Rgb8{253, 231, 37}));  // #fde725
  EXPECT_TRUE(same(viridis(0.5), Rgb8{33, 145, 140}));  // #21918c
}

TEST(Colormap, Clamps) {
  EXPECT_TRUE(same(viridis(-3.0), viridis(0.0)));
  EXPECT_TRUE(same(viridis(std::nan("")), viridis(0.0)));
  EXPECT_TRUE(same(viridis(7.0), viridis(1.0)));
}

TEST(Colormap, LuminanceIncreases) {
  std::vector<double> lum;
  for (int i = 0; i < 256; ++i) lum.push_back(luminance(viridis((i + 0.5) / 256.0)));
  // The published table's luminance rises strictly; rounding to 8 bits can flatten a step
  // or dip it by less than one channel level, never more, and never over two steps.
  for (int i = 0; i + 1 < 256; ++i) EXPECT_GT(lum[i + 1], lum[i] - 5e-4) << i;
  for (int i = 0; i + 2 < 256; ++i) EXPECT_GT(lum[i + 2], lum[i]) << i;
  EXPECT_LT(lum.front(), 0.02);
  EXPECT_GT(lum.back(), 0.75);
}

}  // namespace
}  // namespace volsig::picture
