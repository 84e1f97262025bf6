// SPDX-License-Identifier: MIT
#include "frame_encoding.hpp"

#include <turbojpeg.h>

#include <cstring>
#include <memory>

#include "volsig/error.hpp"

namespace volsig::server::detail {

std::vector<std::uint8_t> encode_jpeg(const Rgb8Image& img, int quality) {
  if (img.width <= 0 || img.height <= 0) throw Error("", "image", "cannot encode an empty image");
  const std::unique_ptr<void, int (*)(tjhandle)> handle(tjInitCompress(), tjDestroy);
  if (!handle) throw Error("", "image", "cannot start the JPEG encoder");
  unsigned char* out = nullptr;
  unsigned long size = 0;
  // 4:2:0 chroma: what browsers decode fastest, and colour edges of a volume rendering
  // survive it at quality 85.
  const int rc = tjCompress2(handle.get(), reinterpret_cast<const unsigned char*>(img.pixels.data()),
                             img.width, 0, img.height, TJPF_RGB, &out, &size, TJSAMP_420, quality,
                             TJFLAG_FASTDCT);
  if (rc != 0) {
    const std::string why = tjGetErrorStr2(handle.get());
    if (out != nullptr) tjFree(out);
    throw Error("", "image", "JPEG encoding failed: " + why);
  }
  std::vector<std::uint8_t> bytes(out, out + size);
  tjFree(out);
  return bytes;
}

std::string binary_message(const std::string& header_json, const void* payload, std::size_t bytes) {
  std::string header = header_json;
  // 4 bytes of length + header ≡ 0 (mod 8): Float64Array views need 8-byte alignment.
  while ((4 + header.size()) % 8 != 0) header.push_back(' ');
  std::string out(4 + header.size() + bytes, '\0');
  const auto n = static_cast<std::uint32_t>(header.size());
  const unsigned char len[4] = {static_cast<unsigned char>(n & 0xff), static_cast<unsigned char>((n >> 8) & 0xff),
                                static_cast<unsigned char>((n >> 16) & 0xff), static_cast<unsigned char>(n >> 24)};
  std::memcpy(out.data(), len, 4);
  std::memcpy(out.data() + 4, header.data(), header.size());
  if (bytes != 0) std::memcpy(out.data() + 4 + header.size(), payload, bytes);
  return out;
}

}  // namespace volsig::server::detail
