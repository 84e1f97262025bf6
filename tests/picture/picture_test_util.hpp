// SPDX-License-Identifier: MIT
#pragma once
// Colour helpers shared by the picture tests.
#include <cmath>
#include <cstdint>

#include "volsig/picture.hpp"

namespace volsig::picture::testing_util {

inline bool same(Rgb8 a, Rgb8 b) { return a.r == b.r && a.g == b.g && a.b == b.b; }

// WCAG relative luminance of an sRGB colour.
inline double luminance(Rgb8 c) {
  const auto lin = [](std::uint8_t v) {
    const double s = v / 255.0;
    return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
  };
  return 0.2126 * lin(c.r) + 0.7152 * lin(c.g) + 0.0722 * lin(c.b);
}

}  // namespace volsig::picture::testing_util
