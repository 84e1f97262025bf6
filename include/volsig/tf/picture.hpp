// SPDX-License-Identifier: MIT
#pragma once
// TFs as pictures and baked tables as files: a 1D TF over its value histogram with a
// colour bar, 2D widgets outlined on the histogram image, a timeline as a strip of tables
// over time; tables as NRRD (float RGBA, Teem) and PNG (8-bit RGBA, libpng).
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "volsig/histogram.hpp"
#include "volsig/picture.hpp"
#include "volsig/tf/bake.hpp"
#include "volsig/tf/model.hpp"

namespace volsig::tf {

struct PlotOptions {
  std::string title;
  int width = 512;  // plot area (1D); 2D plots use the histogram's bins × scale
  int scale = 1;
  // Histograms for reductions (as BakeRequest::histograms), when the node needs them.
  std::map<std::string, hist::Histogram> histograms;
  std::optional<double> time;
};
// The node drawn over `over`, a histogram of its space (nullptr: the TF alone).
// 1D: the histogram's bars (log counts, grey), the opacity curve on top and a colour bar
// below showing colour × opacity over a checkerboard. 2D: the histogram image with the TF
// tinted over it and each widget of a WidgetSet outlined; sampled TFs and ensembles get
// the α = 0.5 contour instead. A histogram over a different space than the node's throws
// volsig::Error.
Rgb8Image plot_tf(const Document& doc, std::string_view node, const hist::Histogram* over,
                       const PlotOptions& options = {});
// The timeline as a strip: one row per time (steps rows from the first to the last key),
// each the 1D table (2D: the table projected by max opacity over y) as colour × opacity,
// with key times marked.
Rgb8Image plot_timeline(const Document& doc, int steps = 32, int width = 512,
                             const std::map<std::string, hist::Histogram>& histograms = {});

// Where the pictures above put things (pixels, x right, y down), for tests and for front
// ends that map pixels back to data. The plot area is [x, x + width) × [y, y + height);
// pixel column c is centred at x_min + (c + ½)(x_max − x_min)/width and, in 2D plots, row
// r at y_max − (r + ½)(y_max − y_min)/height (y upwards). 1D plots: the colour bar has the
// plot's columns and rows [bar_y, bar_y + bar_height). Timelines: the strip is the plot
// area, row_height pixel rows per step, step s at time t0 + s·(t1 − t0)/(steps − 1).
// Colour × opacity is shown composited over a checkerboard of kCheckerSize-pixel squares
// counted from the top-left of the colour bar or strip: grey level kCheckerLight where
// (column / size + row / size) is even, kCheckerDark elsewhere; each byte is
// round(255·(α·c + (1 − α)·grey)).
inline constexpr int kCheckerSize = 8;
inline constexpr double kCheckerLight = 0.8, kCheckerDark = 0.6;
struct PlotGeometry {
  int x = 0, y = 0, width = 0, height = 0;
  int bar_y = 0, bar_height = 0;  // 1D plots
  int row_height = 0;             // timelines
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
};
PlotGeometry plot_tf_geometry(const Document& doc, std::string_view node,
                              const hist::Histogram* over, const PlotOptions& options = {});
PlotGeometry plot_timeline_geometry(const Document& doc, int steps = 32, int width = 512);

// NRRD: float, axis 0 the 4 channels (kind RGBA), then one axis per table axis with
// axis min/max (cell centring), labels from the quantities; raw encoding. Atomic.
void write_table_nrrd(const Table& table, const std::filesystem::path& path);
Table read_table_nrrd(const std::filesystem::path& path);  // for round trips and tests
// PNG: RGBA 8-bit, x to the right, y (2D) upwards; 1D tables as a strip `height` rows tall.
void write_table_png(const Table& table, const std::filesystem::path& path, int height = 16);

}  // namespace volsig::tf
