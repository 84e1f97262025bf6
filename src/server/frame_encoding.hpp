// SPDX-License-Identifier: MIT
#pragma once
// Rendered frames as the bytes the page shows: JPEG (libjpeg-turbo) while the user drags,
// PNG (libpng) when the view is still (docs/SERVER.md).
#include <cstdint>
#include <string>
#include <vector>

#include "volsig/image.hpp"

namespace volsig::server::detail {

std::vector<std::uint8_t> encode_jpeg(const Rgb8Image& img, int quality = 85);

// The binary message of docs/SERVER.md: uint32 header length, the JSON header
// space-padded so that the payload starts at an offset ≡ 0 (mod 8), then the payload.
std::string binary_message(const std::string& header_json, const void* payload, std::size_t bytes);

}  // namespace volsig::server::detail
