// SPDX-License-Identifier: MIT
// Rendered images (render.hpp) and the tile loop (sampling.hpp): compositing over a
// background, RMSE, the progressive fill, which must reproduce an affine image exactly,
// and cancellation between tiles.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "render/sampling.hpp"
#include "volsig/error.hpp"
#include "volsig/render.hpp"

namespace volsig::render {
namespace {

RgbaFloatImage two_pixels() {
  RgbaFloatImage img(2, 1);
  // Premultiplied: a half-transparent red, and an over-bright opaque pixel.
  img.pixels = {{0.5f, 0.0f, 0.1f, 0.5f}, {1.2f, 0.3f, 0.0f, 1.0f}};
  return img;
}

TEST(RenderImage, ToPictureCompositesOverTheBackground) {
  const std::array<float, 3> bg{0.2f, 0.4f, 1.0f};
  const Rgb8Image p = to_picture(two_pixels(), bg);
  ASSERT_EQ(p.width, 2);
  ASSERT_EQ(p.height, 1);
  // C + (1 − A)·background, clamped to [0, 1], × 255 rounded.
  const auto expect = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
  EXPECT_EQ(p.get(0, 0).r, expect(0.5 + 0.5 * 0.2));
  EXPECT_EQ(p.get(0, 0).g, expect(0.0 + 0.5 * 0.4));
  EXPECT_EQ(p.get(0, 0).b, expect(0.1 + 0.5 * 1.0));
  EXPECT_EQ(p.get(1, 0).r, 255);  // 1.2 clamped
  EXPECT_EQ(p.get(1, 0).g, expect(0.3));
  EXPECT_EQ(p.get(1, 0).b, 0);    // opaque: no background
}

TEST(RenderImage, RmseAndAt) {
  RgbaFloatImage a = two_pixels(), b = two_pixels();
  EXPECT_EQ(rmse(a, b), 0.0);
  b.pixels[0][1] += 0.3f;  // one channel of one pixel
  EXPECT_NEAR(rmse(a, b), std::sqrt(0.09 / 6), 1e-7);
  // Opacity changes show through the background only.
  RgbaFloatImage c = two_pixels();
  c.pixels[0][3] = 0.0f;
  EXPECT_EQ(rmse(a, c), 0.0);
  EXPECT_NEAR(rmse(a, c, {1, 1, 1}), std::sqrt(3 * 0.25 / 6), 1e-7);
  EXPECT_EQ(a.at(1, 0)[3], 1.0f);
  EXPECT_THROW(a.at(2, 0), volsig::Error);
  EXPECT_THROW(a.at(0, -1), volsig::Error);
  const RgbaFloatImage small(1, 1);
  EXPECT_THROW(rmse(a, small), volsig::Error);
  RgbaFloatImage short_of_pixels = two_pixels();
  short_of_pixels.pixels.pop_back();
  EXPECT_THROW(rmse(short_of_pixels, short_of_pixels), volsig::Error);
  EXPECT_THROW(to_picture(short_of_pixels), volsig::Error);
}

// An affine image is reproduced exactly by the bilinear fill, for every subsample and
// image sizes that are not multiples of it (the last row and column are traced).
TEST(RenderTiles, ProgressiveFillIsExactOnAffineImages) {
  const auto f = [](int x, int y) {
    return std::array<float, 4>{0.01f * x, 0.02f * y, 0.5f + 0.003f * x - 0.002f * y, 1.0f};
  };
  for (int n : {1, 2, 4, 8}) {
    RenderOptions o;
    o.camera.width = 37, o.camera.height = 21, o.subsample = n, o.tile = 5;
    std::atomic<int> calls{0};
    RgbaFloatImage img;
    detail::for_each_tile(o, img, [&](int x, int y) {
      ++calls;
      return f(x, y);
    });
    // Traced: every n-th column and row plus the last ones, each exactly once.
    const auto traced = [n](int size) {
      int c = 0;
      for (int i = 0; i < size; ++i) c += (i % n == 0 || i == size - 1) ? 1 : 0;
      return c;
    };
    EXPECT_EQ(calls.load(), traced(37) * traced(21)) << "subsample " << n;
    ASSERT_EQ(img.width, 37);
    ASSERT_EQ(img.height, 21);
    double worst = 0;
    for (int y = 0; y < 21; ++y)
      for (int x = 0; x < 37; ++x)
        for (int k = 0; k < 4; ++k) worst = std::max(worst, double(std::abs(img.at(x, y)[k] - f(x, y)[k])));
    EXPECT_LT(worst, 1e-6) << "subsample " << n;
  }
}

TEST(RenderTiles, RejectsBadOptions) {
  const auto bad = [](auto change) {
    RenderOptions o;
    change(o);
    RgbaFloatImage img;
    EXPECT_THROW(detail::for_each_tile(o, img, [](int, int) { return std::array<float, 4>{}; }),
                 volsig::Error);
  };
  bad([](RenderOptions& o) { o.subsample = 3; });
  bad([](RenderOptions& o) { o.tile = 0; });
  bad([](RenderOptions& o) { o.threads = -1; });
  bad([](RenderOptions& o) { o.step = 0; });
  bad([](RenderOptions& o) { o.reference_step = -1; });
  bad([](RenderOptions& o) { o.termination = 0; });
  bad([](RenderOptions& o) { o.lighting.shininess = std::nan(""); });
}

// One thread and one-pixel tiles: the loop is sequential, so a flag set by the k-th call
// stops it after exactly k calls.
TEST(RenderTiles, CancelSkipsTheRemainingTiles) {
  RenderOptions o;
  o.camera.width = 12, o.camera.height = 9, o.tile = 1, o.threads = 1;
  std::atomic<bool> cancel{false};
  o.cancel = &cancel;
  for (const int k : {1, 5, 40}) {
    cancel = false;
    int calls = 0;
    RgbaFloatImage img;
    EXPECT_THROW(detail::for_each_tile(o, img, [&](int, int) {
                   if (++calls == k) cancel = true;
                   return std::array<float, 4>{};
                 }),
                 Cancelled);
    EXPECT_EQ(calls, k);
  }
  // Set before the loop: no pixel is traced.
  int calls = 0;
  RgbaFloatImage img;
  EXPECT_THROW(detail::for_each_tile(o, img, [&](int, int) {
                 ++calls;
                 return std::array<float, 4>{};
               }),
               Cancelled);
  EXPECT_EQ(calls, 0);
  // Never set, or set after the last tile: the whole image, no exception.
  cancel = false;
  calls = 0;
  EXPECT_NO_THROW(detail::for_each_tile(o, img, [&](int, int) {
    if (++calls == 12 * 9) cancel = true;
    return std::array<float, 4>{};
  }));
  EXPECT_EQ(calls, 12 * 9);
}

}  // namespace
}  // namespace volsig::render
