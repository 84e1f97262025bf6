// SPDX-License-Identifier: MIT
#include "server/png_decode.hpp"

#include <png.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace volsig::test {

DecodedImage decode_png(const std::string& bytes) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size()))
    throw std::runtime_error(std::string("not a PNG: ") + image.message);
  image.format = PNG_FORMAT_RGBA;
  DecodedImage out;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  out.rgba.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.rgba.data(), 0, nullptr)) {
    const std::string message = image.message;
    png_image_free(&image);
    throw std::runtime_error("PNG decode failed: " + message);
  }
  return out;
}

bool uniform(const DecodedImage& image) {
  for (std::size_t i = 4; i + 4 <= image.rgba.size(); i += 4)
    if (!std::equal(image.rgba.begin(), image.rgba.begin() + 4, image.rgba.begin() + i))
      return false;
  return true;
}

std::size_t differing_pixels(const DecodedImage& a, const DecodedImage& b) {
  if (a.width != b.width || a.height != b.height)
    throw std::runtime_error("images of different sizes");
  std::size_t n = 0;
  for (std::size_t i = 0; i + 4 <= a.rgba.size(); i += 4)
    if (!std::equal(a.rgba.begin() + i, a.rgba.begin() + i + 4, b.rgba.begin() + i)) ++n;
  return n;
}

}  // namespace volsig::test
