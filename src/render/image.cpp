// SPDX-License-Identifier: MIT
// Rendered images (render.hpp): premultiplied colour and opacity per pixel, composited
// over a background (METHODS.md §8: what remains transparent, 1 − A, shows it).
#include <algorithm>
#include <cmath>
#include <string>

#include "volsig/error.hpp"
#include "volsig/render.hpp"

namespace volsig::render {

namespace {

void check_size(const Image& img, const char* what) {
  if (img.width < 0 || img.height < 0 ||
      img.rgba.size() != 4 * static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height))
    throw Error("", what,
                "the image holds " + std::to_string(img.rgba.size()) + " floats, not 4 × " +
                    std::to_string(img.width) + " × " + std::to_string(img.height));
}

// C + (1 − A)·background for channel c of pixel p.
float over(const Image& img, std::size_t p, int c, const std::array<float, 3>& bg) {
  return img.rgba[4 * p + static_cast<std::size_t>(c)] + (1.0f - img.rgba[4 * p + 3]) * bg[static_cast<std::size_t>(c)];
}

}  // namespace

std::array<float, 4> Image::at(int x, int y) const {
  if (x < 0 || y < 0 || x >= width || y >= height)
    throw Error("", "pixel",
                "(" + std::to_string(x) + ", " + std::to_string(y) + ") is outside the " +
                    std::to_string(width) + "x" + std::to_string(height) + " image");
  check_size(*this, "image");
  const std::size_t i = 4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
  return {rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]};
}

picture::Image to_picture(const Image& img, std::array<float, 3> background) {
  check_size(img, "image");
  picture::Image out;
  out.width = img.width;
  out.height = img.height;
  const std::size_t n = static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height);
  out.rgb.resize(3 * n);
  for (std::size_t p = 0; p < n; ++p)
    for (int c = 0; c < 3; ++c) {
      const float v = std::clamp(over(img, p, c, background), 0.0f, 1.0f);
      out.rgb[3 * p + static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(std::lround(v * 255.0f));
    }
  return out;
}

double rmse(const Image& a, const Image& b, std::array<float, 3> background) {
  check_size(a, "image");
  check_size(b, "image");
  if (a.width != b.width || a.height != b.height)
    throw Error("", "image",
                "sizes differ: " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                    " and " + std::to_string(b.width) + "x" + std::to_string(b.height));
  const std::size_t n = static_cast<std::size_t>(a.width) * static_cast<std::size_t>(a.height);
  if (n == 0) return 0;
  double sum = 0;
  for (std::size_t p = 0; p < n; ++p)
    for (int c = 0; c < 3; ++c) {
      const double d = double(over(a, p, c, background)) - double(over(b, p, c, background));
      sum += d * d;
    }
  return std::sqrt(sum / static_cast<double>(3 * n));
}

}  // namespace volsig::render
