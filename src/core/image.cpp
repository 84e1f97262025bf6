// SPDX-License-Identifier: MIT
// The error paths of volsig::Image (image.hpp): one wording for every pixel type.
#include "volsig/image.hpp"

#include <string>

#include "volsig/error.hpp"

namespace volsig::detail {

namespace {
std::string size_text(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }
}  // namespace

void throw_image_size(int width, int height) {
  throw Error("", "image", "image size must be positive, got " + size_text(width, height));
}

void throw_outside_image(int x, int y, int width, int height) {
  throw Error("", "image",
              "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") is outside the " +
                  size_text(width, height) + " image");
}

void throw_pixel_count(std::size_t count, int width, int height) {
  throw Error("", "image",
              "the image holds " + std::to_string(count) + " pixels, not " + size_text(width, height));
}

}  // namespace volsig::detail
