// SPDX-License-Identifier: MIT
#pragma once
// Histograms as pictures a person can read (issue 3): log(1 + count) through a perceptual
// colour map (viridis), axis names and value ranges printed with a built-in bitmap font,
// optional curves for 1D histograms; and raw counts as NRRD or CSV for other tools.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "volsig/histogram.hpp"

namespace volsig::picture {

struct Rgb8 {
  std::uint8_t r, g, b;
};
// Viridis, sampled at t ∈ [0, 1] (clamped).
Rgb8 viridis(double t);

// An RGB8 image, rows top to bottom.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // 3 bytes per pixel
  void set(int x, int y, Rgb8 c);
  Rgb8 get(int x, int y) const;
};
// Draws text with the built-in 5×7 font (ASCII 32–126), scale × pixels per font pixel.
void draw_text(Image& img, int x, int y, const std::string& text, Rgb8 colour, int scale = 1);
int text_width(const std::string& text, int scale = 1);

struct HistogramPictureOptions {
  bool log_counts = true;  // log(1 + count); false: linear
  std::string title;       // printed above the plot
  int scale = 1;           // histogram bins → pixels (2D), for small bin counts
};
// 2D histograms: the bins as an image (x to the right, y upwards), axes labelled with names
// and ranges, a colour bar. 1D histograms: a bar plot (log or linear counts).
Image render_histogram(const hist::Histogram& h, const HistogramPictureOptions& options = {});

// Writes atomically (PNG through libpng).
void write_png(const Image& img, const std::filesystem::path& path);
// Raw counts: CSV (one row per y bin, x across; 3D: blocks per z) or NRRD (uint64, with
// axis min/max and labels) by extension.
void write_counts(const hist::Histogram& h, const std::filesystem::path& path);

}  // namespace volsig::picture
