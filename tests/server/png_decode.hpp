// SPDX-License-Identifier: MIT
#pragma once
// Decodes the PNG frames POST /api/render answers (libpng's simplified API), for tests
// that compare pictures pixel by pixel.
#include <cstdint>
#include <string>
#include <vector>

namespace volsig::test {

struct DecodedImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width × height × 4, rows top to bottom
};

// Throws std::runtime_error when the bytes are not a PNG libpng reads.
DecodedImage decode_png(const std::string& bytes);
// True when every pixel equals the first.
bool uniform(const DecodedImage& image);
// How many pixels differ between two images of one size.
std::size_t differing_pixels(const DecodedImage& a, const DecodedImage& b);

}  // namespace volsig::test
