// SPDX-License-Identifier: MIT
// volsig::Image (image.hpp): row-major layout (pixel (x, y) at y·width + x), the fill
// constructor, bounds checks on every access and the pixel-count check, for both pixel
// types in use.
#include <gtest/gtest.h>

#include <string>

#include "volsig/error.hpp"
#include "volsig/image.hpp"

namespace volsig {
namespace {

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "image");
    return e.detail();
  }
  ADD_FAILURE() << "no volsig::Error";
  return {};
}

TEST(Image, FillAndRowMajorLayout) {
  Rgb8Image img(4, 3, Rgb8{1, 2, 3});
  ASSERT_EQ(img.pixels.size(), 12u);
  for (const Rgb8& p : img.pixels) EXPECT_EQ(p, (Rgb8{1, 2, 3}));
  img.set(3, 1, Rgb8{9, 8, 7});
  EXPECT_EQ(img.pixels[1 * 4 + 3], (Rgb8{9, 8, 7}));
  EXPECT_EQ(img.get(3, 1), (Rgb8{9, 8, 7}));
  img.at(0, 2).g = 200;
  EXPECT_EQ(img.pixels[2 * 4].g, 200);

  RgbaFloatImage f(2, 5);  // default pixel: transparent black
  for (const RgbaFloat& p : f.pixels) EXPECT_EQ(p, (RgbaFloat{0, 0, 0, 0}));
  f.at(1, 4)[3] = 0.5f;
  EXPECT_EQ(f.pixels[4 * 2 + 1][3], 0.5f);
  EXPECT_EQ(f.pixel_count(), 10u);
}

TEST(Image, AccessOutsideThrows) {
  const Rgb8Image img(4, 3);
  for (auto [x, y] : {std::pair{4, 0}, std::pair{0, 3}, std::pair{-1, 0}, std::pair{0, -1}})
    EXPECT_EQ(error_of([&] { (void)img.get(x, y); }),
              "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") is outside the 4x3 image");
  RgbaFloatImage f(2, 2);
  EXPECT_THROW(f.set(2, 1, RgbaFloat{}), Error);
  EXPECT_THROW((void)f.at(1, 2), Error);
}

TEST(Image, SizesAndPixelCountAreChecked) {
  EXPECT_EQ(error_of([] { Rgb8Image(0, 3); }), "image size must be positive, got 0x3");
  EXPECT_THROW(RgbaFloatImage(3, -1), Error);
  const RgbaFloatImage empty;  // default: 0 × 0 and consistent
  EXPECT_NO_THROW(empty.check());
  // Assembled by hand with too few pixels: every access refuses it.
  RgbaFloatImage short_of_pixels(3, 2);
  short_of_pixels.pixels.pop_back();
  EXPECT_EQ(error_of([&] { short_of_pixels.check(); }), "the image holds 5 pixels, not 3x2");
  EXPECT_THROW((void)short_of_pixels.get(0, 0), Error);
  Rgb8Image negative;
  negative.width = -2;
  EXPECT_THROW(negative.check(), Error);
}

}  // namespace
}  // namespace volsig
