// SPDX-License-Identifier: MIT
// The RGB8 image: pixel access with bounds checks (a drawing bug should fail loudly, not
// write past the buffer).
#include <string>

#include "volsig/error.hpp"
#include "volsig/picture.hpp"

namespace volsig::picture {

namespace {

std::size_t offset(const Image& img, int x, int y) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height)
    throw Error("", "image", "pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                                 ") is outside the " + std::to_string(img.width) + "x" +
                                 std::to_string(img.height) + " image");
  const std::size_t i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) +
                             static_cast<std::size_t>(x));
  if (i + 3 > img.rgb.size()) throw Error("", "image", "pixel buffer is smaller than the image");
  return i;
}

}  // namespace

void Image::set(int x, int y, Rgb8 c) {
  const std::size_t i = offset(*this, x, y);
  rgb[i] = c.r;
  rgb[i + 1] = c.g;
  rgb[i + 2] = c.b;
}

Rgb8 Image::get(int x, int y) const {
  const std::size_t i = offset(*this, x, y);
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

Image make_image(int width, int height, Rgb8 fill) {
  if (width <= 0 || height <= 0)
    throw Error("", "image", "image size must be positive, got " + std::to_string(width) + "x" +
                                 std::to_string(height));
  Image img{.width = width, .height = height, .rgb = {}};
  img.rgb.resize(3 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  for (std::size_t i = 0; i < img.rgb.size(); i += 3) {
    img.rgb[i] = fill.r;
    img.rgb[i + 1] = fill.g;
    img.rgb[i + 2] = fill.b;
  }
  return img;
}

}  // namespace volsig::picture
