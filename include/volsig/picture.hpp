// SPDX-License-Identifier: MIT
#pragma once
// Histograms as pictures a person can read: log(1 + count) through a perceptual
// colour map (viridis), axis names and value ranges printed with a built-in bitmap font,
// optional curves for 1D histograms; and raw counts as NRRD or CSV for other tools.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "volsig/histogram.hpp"
#include "volsig/image.hpp"

namespace volsig::picture {

// Viridis, sampled at t ∈ [0, 1] (clamped).
Rgb8 viridis(double t);

// Pictures are Rgb8Images (image.hpp): 8-bit sRGB, rows top to bottom.
// Draws text with the built-in 5×7 font (ASCII 32–126), scale × pixels per font pixel.
void draw_text(Rgb8Image& img, int x, int y, const std::string& text, Rgb8 colour, int scale = 1);
int text_width(const std::string& text, int scale = 1);
int text_height(int scale = 1);  // 7 font pixels

struct HistogramPictureOptions {
  bool log_counts = true;  // log(1 + count); false: linear
  std::string title;       // printed above the plot
  int scale = 1;           // histogram bins → pixels (2D), for small bin counts; raised
                           // where needed so the plot's longer side is ≥ 128 pixels
  // 2D only: polylines in the axes' units drawn over the plot (clipped to it), each with
  // its label at its highest point (e.g. detected arcs, numbered).
  struct Curve {
    std::vector<std::pair<double, double>> points;
    Rgb8 colour{255, 255, 255};
    std::string label;
  };
  std::vector<Curve> curves;
};
// 2D histograms: one pixel (× scale) per bin, x to the right, y upwards, on white margins
// with axis names and ranges and a colour bar. Empty bins are black; bins with counts go
// through viridis, so even a single count is visibly different from none. 1D histograms:
// a bar plot (log or linear counts) with a line through the bar tops. 3D histograms: the
// projection onto the first two axes (summed over the third), said in the title.
Rgb8Image render_histogram(const hist::Histogram& h, const HistogramPictureOptions& options = {});

// Writes atomically (PNG through libpng).
void write_png(const Rgb8Image& img, const std::filesystem::path& path);
// The same PNG bytes in memory (for the designer's server): RGB8, or RGBA8 pixels as
// write_png_rgba takes them. volsig::Error (field "image") on an empty image.
std::vector<std::uint8_t> encode_png(const Rgb8Image& img);
std::vector<std::uint8_t> encode_png_rgba(int width, int height, const std::vector<std::uint8_t>& rgba);
// RGBA8 pixels (4 bytes each, not premultiplied), rows top to bottom, written atomically
// as an RGBA PNG (TF tables, tf/picture.hpp). Throws volsig::Error when rgba does not hold
// width × height pixels.
void write_png_rgba(int width, int height, const std::vector<std::uint8_t>& rgba,
                    const std::filesystem::path& path);
// Raw counts: CSV (one row per y bin, x across; 3D: blocks per z) or NRRD (uint64, with
// axis min/max and labels) by extension.
void write_counts(const hist::Histogram& h, const std::filesystem::path& path);

}  // namespace volsig::picture
