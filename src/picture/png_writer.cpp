// SPDX-License-Identifier: MIT
// PNG output through libpng, RGB8 (write_png) or RGBA8 (write_png_rgba), written to a temporary beside the target and renamed
// into place only when complete (volsig::AtomicFile): a failed write leaves no file.
//
// libpng reports errors by calling our error function, which must not return: it records
// the message and longjmps back to the setjmp in encode(). C++ objects with destructors
// must not live between setjmp and longjmp, so encode() is a plain C-style function with
// only trivial locals; the C++ side (paths, errors, AtomicFile) stays in write_pixels().
#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "volsig/atomic_file.hpp"
#include "volsig/error.hpp"
#include "volsig/picture.hpp"

namespace volsig::picture {

namespace {

struct PngErrors {
  char message[256];
};

void on_error(png_structp png, png_const_charp msg) {
  auto* errors = static_cast<PngErrors*>(png_get_error_ptr(png));
  std::snprintf(errors->message, sizeof errors->message, "%s", msg != nullptr ? msg : "libpng error");
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}  // library code never prints

// 8-bit pixels, rows top to bottom, `channels` bytes per pixel (3: RGB, 4: RGBA).
struct Pixels {
  int width, height, channels;
  const std::uint8_t* data;
};

// Encodes the pixels into an open file; false with errors->message set on failure.
bool encode(std::FILE* file, const Pixels* img, PngErrors* errors) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, errors, on_error, on_warning);
  if (png == nullptr) {
    std::snprintf(errors->message, sizeof errors->message, "cannot create the libpng writer");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    std::snprintf(errors->message, sizeof errors->message, "cannot create the libpng info");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(img->width), static_cast<png_uint_32>(img->height),
               8, img->channels == 4 ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const std::size_t stride = static_cast<std::size_t>(img->channels) * static_cast<std::size_t>(img->width);
  for (int y = 0; y < img->height; ++y)
    png_write_row(png, img->data + static_cast<std::size_t>(y) * stride);
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

void write_pixels(const Pixels& px, std::size_t bytes, const std::filesystem::path& path) {
  const std::string name = path.string();
  if (px.width <= 0 || px.height <= 0 ||
      bytes != static_cast<std::size_t>(px.channels) * static_cast<std::size_t>(px.width) *
                   static_cast<std::size_t>(px.height))
    throw Error(name, "", "image is empty or its pixel buffer does not match its size");
  AtomicFile out(path);
  std::FILE* file = std::fopen(out.temporary().c_str(), "wb");
  if (file == nullptr) throw Error(name, "", std::string("cannot open for writing: ") + std::strerror(errno));
  PngErrors errors{};
  const bool ok = encode(file, &px, &errors);
  const bool closed = std::fclose(file) == 0;
  if (!ok) throw Error(name, "", std::string("PNG write failed: ") + errors.message);
  if (!closed) throw Error(name, "", std::string("cannot finish writing: ") + std::strerror(errno));
  out.commit();
}

// Encodes into memory: open_memstream (POSIX) gives encode() a FILE* over a growing buffer.
std::vector<std::uint8_t> encode_pixels(const Pixels& px, std::size_t bytes) {
  if (px.width <= 0 || px.height <= 0 ||
      bytes != static_cast<std::size_t>(px.channels) * static_cast<std::size_t>(px.width) *
                   static_cast<std::size_t>(px.height))
    throw Error("", "image", "image is empty or its pixel buffer does not match its size");
  char* buffer = nullptr;
  std::size_t size = 0;
  std::FILE* file = open_memstream(&buffer, &size);
  if (file == nullptr) throw Error("", "image", std::string("cannot open a memory stream: ") + std::strerror(errno));
  PngErrors errors{};
  const bool ok = encode(file, &px, &errors);
  const bool closed = std::fclose(file) == 0;
  std::vector<std::uint8_t> out;
  if (ok && closed) out.assign(buffer, buffer + size);
  std::free(buffer);
  if (!ok) throw Error("", "image", std::string("PNG encoding failed: ") + errors.message);
  if (!closed) throw Error("", "image", "PNG encoding failed: out of memory");
  return out;
}

}  // namespace

std::vector<std::uint8_t> encode_png(const Rgb8Image& img) {
  return encode_pixels({img.width, img.height, 3, reinterpret_cast<const std::uint8_t*>(img.pixels.data())},
                       3 * img.pixels.size());
}

std::vector<std::uint8_t> encode_png_rgba(int width, int height, const std::vector<std::uint8_t>& rgba) {
  return encode_pixels({width, height, 4, rgba.data()}, rgba.size());
}

void write_png(const Rgb8Image& img, const std::filesystem::path& path) {
  // Rgb8 is three packed bytes (image.hpp), so the pixels are libpng's RGB rows.
  write_pixels({img.width, img.height, 3, reinterpret_cast<const std::uint8_t*>(img.pixels.data())},
               3 * img.pixels.size(), path);
}

void write_png_rgba(int width, int height, const std::vector<std::uint8_t>& rgba,
                    const std::filesystem::path& path) {
  write_pixels({width, height, 4, rgba.data()}, rgba.size(), path);
}

}  // namespace volsig::picture
