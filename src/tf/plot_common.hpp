// SPDX-License-Identifier: MIT
#pragma once
// Private to plot_tf.cpp and plot_timeline.cpp: the drawing steps both pictures share
// (checkerboard compositing, rectangles, number labels).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "volsig/picture.hpp"
#include "volsig/tf/picture.hpp"

namespace volsig::tf::detail {

inline constexpr Rgb8 kWhite{255, 255, 255};
inline constexpr Rgb8 kInk{0, 0, 0};
inline constexpr Rgb8 kFrame{128, 128, 128};

// Colour × opacity over the checkerboard (tf/picture.hpp): (col, row) from the top-left
// of the area the checkerboard fills.
inline Rgb8 over_checker(const Rgba& c, int col, int row) {
  const double grey =
      (col / kCheckerSize + row / kCheckerSize) % 2 == 0 ? kCheckerLight : kCheckerDark;
  const double a = std::clamp(static_cast<double>(c.a), 0.0, 1.0);
  const auto ch = [&](float v) {
    const double x = a * std::clamp(static_cast<double>(v), 0.0, 1.0) + (1 - a) * grey;
    return static_cast<std::uint8_t>(std::lround(255.0 * x));
  };
  return {ch(c.r), ch(c.g), ch(c.b)};
}

inline void fill_rect(Rgb8Image& img, int x0, int y0, int w, int h, Rgb8 c) {
  for (int y = std::max(0, y0); y < std::min(img.height, y0 + h); ++y)
    for (int x = std::max(0, x0); x < std::min(img.width, x0 + w); ++x) img.set(x, y, c);
}

// A 1-pixel frame just outside the rectangle (as the histogram pictures draw theirs).
inline void frame_rect(Rgb8Image& img, int x0, int y0, int w, int h, Rgb8 c) {
  fill_rect(img, x0 - 1, y0 - 1, w + 2, 1, c);
  fill_rect(img, x0 - 1, y0 + h, w + 2, 1, c);
  fill_rect(img, x0 - 1, y0, 1, h, c);
  fill_rect(img, x0 + w, y0, 1, h, c);
}

inline std::string format_value(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// Centre of pixel column c of n spanning [lo, hi] (tf/picture.hpp, PlotGeometry).
// The value axis under a plot: min at the left, max at the right, the quantity's name
// centred below them (`gap` pixels lower), starting at row y.
inline void draw_value_axis_labels(Rgb8Image& img, int x, int y, int width, double min,
                                   double max, const std::string& name, int ts, int gap) {
  const int th = picture::text_height(ts);
  const std::string lo = format_value(min), hi = format_value(max);
  picture::draw_text(img, x, y, lo, kInk, ts);
  picture::draw_text(img, x + width - picture::text_width(hi, ts), y, hi, kInk, ts);
  picture::draw_text(img, x + (width - picture::text_width(name, ts)) / 2, y + th + gap, name, kInk, ts);
}

inline double pixel_centre(int c, int n, double lo, double hi) {
  return lo + (c + 0.5) * (hi - lo) / n;
}

}  // namespace volsig::tf::detail
