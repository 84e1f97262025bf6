// SPDX-License-Identifier: MIT
#pragma once
// volsig::Image<Pixel>: the one image type of volsig, width × height pixels stored row by
// row, rows top to bottom, x to the right. Two pixel types are used:
// - Rgb8Image (Image<Rgb8>): 8-bit sRGB bytes; histogram pictures, TF plots, PNG files
//   (picture.hpp, tf/picture.hpp, render::to_picture).
// - RgbaFloatImage (Image<RgbaFloat>): premultiplied colour Σ (1 − A)·α'·c and accumulated
//   opacity A per pixel, the ray casters' output (render.hpp, METHODS.md §8).
// Pixel access outside the image, or on an image whose pixel vector does not hold
// width × height pixels, throws volsig::Error (field "image"): a drawing bug fails
// loudly instead of writing past the buffer. Hot loops index `pixels` directly.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace volsig {

struct Rgb8 {
  std::uint8_t r, g, b;
  friend bool operator==(const Rgb8&, const Rgb8&) = default;
};
static_assert(sizeof(Rgb8) == 3,
              "Rgb8 pixels must be packed bytes: an Rgb8Image's pixels are the RGB rows libpng writes");

// Premultiplied red, green, blue and opacity, each in [0, 1].
using RgbaFloat = std::array<float, 4>;

namespace detail {
// The error paths of Image (src/core/image.cpp), out of line so the header stays light.
[[noreturn]] void throw_image_size(int width, int height);
[[noreturn]] void throw_outside_image(int x, int y, int width, int height);
[[noreturn]] void throw_pixel_count(std::size_t count, int width, int height);
}  // namespace detail

template <typename Pixel>
struct Image {
  int width = 0, height = 0;
  std::vector<Pixel> pixels;  // width × height, row y at [y·width, (y + 1)·width)

  Image() = default;
  // width × height pixels of one colour; throws on a size ≤ 0.
  Image(int w, int h, const Pixel& fill = Pixel{}) : width(w), height(h) {
    if (w <= 0 || h <= 0) detail::throw_image_size(w, h);
    pixels.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), fill);
  }

  // width × height (0 for negative sizes, which check() refuses).
  std::size_t pixel_count() const {
    return width < 0 || height < 0 ? 0
                                   : static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
  // Throws unless the sizes are ≥ 0 and `pixels` holds width × height pixels (for images
  // assembled by hand, before they are read or written).
  void check() const {
    if (width < 0 || height < 0) detail::throw_image_size(width, height);
    if (pixels.size() != pixel_count()) detail::throw_pixel_count(pixels.size(), width, height);
  }

  Pixel& at(int x, int y) { return pixels[index(x, y)]; }
  const Pixel& at(int x, int y) const { return pixels[index(x, y)]; }
  Pixel get(int x, int y) const { return at(x, y); }
  void set(int x, int y, const Pixel& p) { at(x, y) = p; }

 private:
  std::size_t index(int x, int y) const {
    if (x < 0 || y < 0 || x >= width || y >= height) detail::throw_outside_image(x, y, width, height);
    check();
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
  }
};

using Rgb8Image = Image<Rgb8>;
using RgbaFloatImage = Image<RgbaFloat>;

}  // namespace volsig
