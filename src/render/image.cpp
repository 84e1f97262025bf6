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

// C + (1 − A)·background for channel c of pixel p.
float over(const RgbaFloat& p, int c, const std::array<float, 3>& bg) {
  return p[static_cast<std::size_t>(c)] + (1.0f - p[3]) * bg[static_cast<std::size_t>(c)];
}

}  // namespace

Rgb8Image to_picture(const RgbaFloatImage& img, std::array<float, 3> background) {
  img.check();
  Rgb8Image out;
  out.width = img.width;
  out.height = img.height;
  out.pixels.resize(img.pixels.size());
  const auto byte = [&](const RgbaFloat& p, int c) {
    const float v = std::clamp(over(p, c, background), 0.0f, 1.0f);
    return static_cast<std::uint8_t>(std::lround(v * 255.0f));
  };
  for (std::size_t i = 0; i < img.pixels.size(); ++i) {
    const RgbaFloat& p = img.pixels[i];
    out.pixels[i] = Rgb8{byte(p, 0), byte(p, 1), byte(p, 2)};
  }
  return out;
}

double rmse(const RgbaFloatImage& a, const RgbaFloatImage& b, std::array<float, 3> background) {
  a.check();
  b.check();
  if (a.width != b.width || a.height != b.height)
    throw Error("", "image",
                "sizes differ: " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                    " and " + std::to_string(b.width) + "x" + std::to_string(b.height));
  const std::size_t n = a.pixels.size();
  if (n == 0) return 0;
  double sum = 0;
  for (std::size_t p = 0; p < n; ++p)
    for (int c = 0; c < 3; ++c) {
      const double d = double(over(a.pixels[p], c, background)) - double(over(b.pixels[p], c, background));
      sum += d * d;
    }
  return std::sqrt(sum / static_cast<double>(3 * n));
}

}  // namespace volsig::render
