// SPDX-License-Identifier: MIT
// Histograms as pictures (METHODS.md §5): log(1 + count) through viridis, axis names and
// ranges at the ends of each axis, a title, a colour bar. Layout, in pixels: margins are
// sized from the label widths, so nothing is clipped; text doubles in size on large plots.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "volsig/error.hpp"
#include "volsig/picture.hpp"

namespace volsig::picture {

namespace {

constexpr Rgb8 kBackground{255, 255, 255};
constexpr Rgb8 kInk{0, 0, 0};
constexpr Rgb8 kFrame{128, 128, 128};
constexpr Rgb8 kEmptyBin{0, 0, 0};  // distinct from viridis(0) = (68, 1, 84)
constexpr Rgb8 kCurve{200, 30, 30};
constexpr int kLargePlot = 384;     // plots at least this big get 2× text
constexpr int kMinPlotSide = 128;  // 2D: each side of the plot, at least (pixels)
constexpr int kMinBarPlotWidth = 256;
constexpr int kBarPlotHeight = 200;

std::string format_value(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// An index axis (one unit-wide bin per integer, e.g. time steps) is labelled by its first
// and last bin centres; any other axis by its range.
std::pair<std::string, std::string> axis_labels(const hist::Axis& a) {
  const double c0 = a.centre(0);
  if (a.max - a.min == a.bins && c0 == std::round(c0))
    return {format_value(c0), format_value(a.centre(a.bins - 1))};
  return {format_value(a.min), format_value(a.max)};
}

double fraction(std::uint64_t c, std::uint64_t max, bool log_counts) {
  if (c == 0 || max == 0) return 0;
  return log_counts ? std::log1p(double(c)) / std::log1p(double(max)) : double(c) / double(max);
}

void fill_rect(Rgb8Image& img, int x0, int y0, int w, int h, Rgb8 c) {
  for (int y = std::max(0, y0); y < std::min(img.height, y0 + h); ++y)
    for (int x = std::max(0, x0); x < std::min(img.width, x0 + w); ++x) img.set(x, y, c);
}

void frame_rect(Rgb8Image& img, int x0, int y0, int w, int h, Rgb8 c) {
  fill_rect(img, x0 - 1, y0 - 1, w + 2, 1, c);
  fill_rect(img, x0 - 1, y0 + h, w + 2, 1, c);
  fill_rect(img, x0 - 1, y0, 1, h, c);
  fill_rect(img, x0 + w, y0, 1, h, c);
}

void draw_line(Rgb8Image& img, int x0, int y0, int x1, int y1, Rgb8 c) {  // Bresenham
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  for (int err = dx + dy;;) {
    if (x0 >= 0 && y0 >= 0 && x0 < img.width && y0 < img.height) img.set(x0, y0, c);
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) { err += dy; x0 += sx; }
    if (e2 <= dx) { err += dx; y0 += sy; }
  }
}

// The frame around a plot of W × H pixels: margins, title, axis labels. Both renderers
// share it, so 1D and 2D pictures read the same way.
struct Layout {
  int ts, gap, th;          // text scale, spacing, text height
  int left, top, w, h;      // the plot rectangle
  int over_h, under_h;      // room above and below it for the overflow and underflow rows
  int right_extra;          // room right of the plot (colour bar)
  int width, height;        // the whole picture
};

struct Labels {
  std::string title, x_name, x_lo, x_hi, y_name, y_lo, y_hi;
};

// An edge row's label, left of it.
constexpr const char* kOverLabel = "over";
constexpr const char* kUnderLabel = "under";

Layout make_layout(int w, int h, const Labels& l, int right_extra, bool over = false,
                   bool under = false) {
  Layout L{};
  L.ts = std::max(w, h) >= kLargePlot ? 2 : 1;
  L.gap = 4 * L.ts;
  L.th = text_height(L.ts);
  L.w = w;
  L.h = h;
  L.right_extra = right_extra;
  // An edge row is as tall as its label, one gap away from the plot.
  L.over_h = over ? L.th + L.gap : 0;
  L.under_h = under ? L.th + L.gap : 0;
  L.left = 2 * L.gap + std::max({text_width(l.y_lo, L.ts), text_width(l.y_hi, L.ts),
                                 over ? text_width(kOverLabel, L.ts) : 0,
                                 under ? text_width(kUnderLabel, L.ts) : 0});
  L.top = L.gap + (l.title.empty() ? 0 : L.th + L.gap) + L.th + L.gap + L.over_h;
  L.width = L.left + w + std::max(2 * L.gap, right_extra);
  // Wide titles or axis names widen the picture rather than being clipped.
  L.width = std::max({L.width, text_width(l.title, L.ts) + 2 * L.gap,
                      L.left + text_width(l.x_name, L.ts) + L.gap,
                      text_width(l.y_name, L.ts) + 2 * L.gap});
  L.height = L.top + h + L.under_h + 3 * L.gap + 2 * L.th;
  return L;
}

Rgb8Image draw_frame(const Layout& L, const Labels& l) {
  Rgb8Image img(L.width, L.height, kBackground);
  const int ts = L.ts, g = L.gap;
  if (!l.title.empty()) draw_text(img, (L.width - text_width(l.title, ts)) / 2, g, l.title, kInk, ts);
  draw_text(img, g, L.top - L.over_h - g - L.th, l.y_name, kInk, ts);
  draw_text(img, L.left - g - text_width(l.y_hi, ts), L.top, l.y_hi, kInk, ts);
  draw_text(img, L.left - g - text_width(l.y_lo, ts), L.top + L.h - L.th, l.y_lo, kInk, ts);
  const int ly = L.top + L.h + L.under_h + g;
  draw_text(img, L.left, ly, l.x_lo, kInk, ts);
  draw_text(img, L.left + L.w - text_width(l.x_hi, ts), ly, l.x_hi, kInk, ts);
  const int name_x = std::max(0, L.left + (L.w - text_width(l.x_name, ts)) / 2);
  draw_text(img, name_x, ly + L.th + g, l.x_name, kInk, ts);
  frame_rect(img, L.left, L.top, L.w, L.h, kFrame);
  return img;
}

// Curves over a 2D plot: one pixel wide (the bins beside them stay visible), each point
// clipped to the plot rectangle, with the label on a white box above the curve's highest
// point inside the plot.
void draw_curves(Rgb8Image& img, const Layout& L, const hist::Axis& ax, const hist::Axis& ay,
                 const std::vector<HistogramPictureOptions::Curve>& curves) {
  const auto px = [&](double v) { return L.left + (v - ax.min) / (ax.max - ax.min) * L.w; };
  const auto py = [&](double g) { return L.top + L.h - (g - ay.min) / (ay.max - ay.min) * L.h; };
  for (const auto& c : curves) {
    std::vector<bool> drawn(static_cast<std::size_t>(L.w) * L.h, false);
    int top_x = -1, top_y = L.h;
    for (std::size_t i = 0; i + 1 < c.points.size(); ++i) {
      const double x0 = px(c.points[i].first) - L.left, y0 = py(c.points[i].second) - L.top;
      const double x1 = px(c.points[i + 1].first) - L.left, y1 = py(c.points[i + 1].second) - L.top;
      const int steps = std::max(1, static_cast<int>(std::ceil(std::max(std::abs(x1 - x0), std::abs(y1 - y0)))));
      for (int s = 0; s <= steps; ++s) {
        const double t = double(s) / steps;
        const int x = static_cast<int>(std::floor(x0 + t * (x1 - x0))), y = static_cast<int>(std::floor(y0 + t * (y1 - y0)));
        if (x < 0 || y < 0 || x >= L.w || y >= L.h) continue;
        drawn[static_cast<std::size_t>(x) + static_cast<std::size_t>(L.w) * y] = true;
        if (y < top_y) {
          top_y = y;
          top_x = x;
        }
      }
    }
    for (int y = 0; y < L.h; ++y)
      for (int x = 0; x < L.w; ++x)
        if (drawn[static_cast<std::size_t>(x) + static_cast<std::size_t>(L.w) * y]) img.set(L.left + x, L.top + y, c.colour);
    if (!c.label.empty() && top_x >= 0) {
      const int tw = text_width(c.label, L.ts), th = L.th;
      const int bx = std::clamp(L.left + top_x - tw / 2 - 2, L.left, L.left + L.w - tw - 4);
      const int by = std::clamp(L.top + top_y - th - 6, L.top, L.top + L.h - th - 4);
      fill_rect(img, bx, by, tw + 4, th + 4, kBackground);
      frame_rect(img, bx, by, tw + 4, th + 4, c.colour);
      draw_text(img, bx + 2, by + 2, c.label, kInk, L.ts);
    }
  }
}

std::string count_label(bool log_counts) { return log_counts ? "count (log)" : "count"; }

Rgb8Image render_2d(const hist::Histogram& h, const HistogramPictureOptions& o) {
  const auto& ax = h.axes[0];
  const auto& ay = h.axes[1];
  const int nx = ax.bins, ny = ay.bins;
  // Small histograms are enlarged so the labels around them have room; each axis on its
  // own, so that a time histogram of a few steps (rows) still shows readable rows.
  const int sx = std::max({1, o.scale, (kMinPlotSide + nx - 1) / nx});
  const int sy = std::max({1, o.scale, (kMinPlotSide + ny - 1) / ny});
  const std::uint64_t max = h.max_count();
  const auto [x_lo, x_hi] = axis_labels(ax);
  const auto [y_lo, y_hi] = axis_labels(ay);
  const Labels l{o.title, quantity_name(ax.quantity), x_lo, x_hi,
                 quantity_name(ay.quantity), y_lo, y_hi};
  // Colour bar: a strip right of the plot, labelled with 0, the middle and the max count.
  const int ts = std::max(nx * sx, ny * sy) >= kLargePlot ? 2 : 1;
  const std::uint64_t mid = o.log_counts ? static_cast<std::uint64_t>(std::llround(
                                               std::expm1(0.5 * std::log1p(double(max)))))
                                         : max / 2;
  const std::string max_s = std::to_string(max), mid_s = std::to_string(mid);
  const int bar_w = 10 * ts, g = 4 * ts;
  const int right = 3 * g + bar_w + g + std::max(text_width(max_s, ts), text_width(mid_s, ts)) + g;
  const bool over = !h.overflow.empty(), under = !h.underflow.empty();
  Layout L = make_layout(nx * sx, ny * sy, l, right, over, under);
  L.width = std::max(L.width, L.left + L.w + 3 * g + text_width(count_label(o.log_counts), ts) + g);
  Rgb8Image img = draw_frame(L, l);

  // The samples beyond the y axis, per x bin, in a row of their own above (below) the plot,
  // on the plot's colour scale (clamped at its top).
  const auto edge_row = [&](const std::vector<std::uint64_t>& row, int y, const char* label) {
    for (int bx = 0; bx < nx; ++bx) {
      const std::uint64_t c = row[static_cast<std::size_t>(bx)];
      const Rgb8 col = c == 0 ? kEmptyBin : viridis(fraction(std::min(c, max), max, o.log_counts));
      fill_rect(img, L.left + bx * sx, y, sx, L.th, col);
    }
    draw_text(img, L.left - g - text_width(label, ts), y, label, kInk, ts);
  };
  if (over) edge_row(h.overflow, L.top - L.over_h, kOverLabel);
  if (under) edge_row(h.underflow, L.top + L.h + g, kUnderLabel);

  for (int by = 0; by < ny; ++by)
    for (int bx = 0; bx < nx; ++bx) {
      const std::uint64_t c = h.at(bx, by);
      const Rgb8 col = c == 0 ? kEmptyBin : viridis(fraction(c, max, o.log_counts));
      fill_rect(img, L.left + bx * sx, L.top + (ny - 1 - by) * sy, sx, sy, col);  // y upwards
    }

  draw_curves(img, L, ax, ay, o.curves);

  const int bar_x = L.left + L.w + 3 * g;
  for (int r = 0; r < L.h; ++r)
    fill_rect(img, bar_x, L.top + r, bar_w, 1, viridis(L.h > 1 ? 1.0 - double(r) / (L.h - 1) : 1.0));
  frame_rect(img, bar_x, L.top, bar_w, L.h, kFrame);
  const int lab_x = bar_x + bar_w + g;
  draw_text(img, bar_x, L.top - g - L.th, count_label(o.log_counts), kInk, ts);
  draw_text(img, lab_x, L.top, max_s, kInk, ts);
  if (L.h >= 3 * L.th + 2 * g)  // room for a middle label between the ends
    draw_text(img, lab_x, L.top + (L.h - L.th) / 2, mid_s, kInk, ts);
  draw_text(img, lab_x, L.top + L.h - L.th, "0", kInk, ts);
  return img;
}

Rgb8Image render_1d(const hist::Histogram& h, const HistogramPictureOptions& o) {
  const auto& ax = h.axes[0];
  const int n = ax.bins;
  int bw = std::max(1, o.scale);
  if (n * bw < kMinBarPlotWidth) bw = (kMinBarPlotWidth + n - 1) / n;
  const std::uint64_t max = h.max_count();
  const auto [x_lo, x_hi] = axis_labels(ax);
  // The samples beyond the axis, which a bar plot has no row for, are said in the title.
  std::string title = o.title;
  if (!h.overflow.empty() || !h.underflow.empty()) {
    const std::string note = std::to_string(h.overflow_total()) + " over, " +
                             std::to_string(h.underflow_total()) + " under the axis";
    title = title.empty() ? note : title + " (" + note + ")";
  }
  const Labels l{title, quantity_name(ax.quantity), x_lo, x_hi, count_label(o.log_counts), "0",
                 std::to_string(max)};
  const Layout L = make_layout(n * bw, kBarPlotHeight, l, 0);
  Rgb8Image img = draw_frame(L, l);

  const auto top_of = [&](int b) {
    const double t = fraction(h.at(b), max, o.log_counts);
    return L.top + L.h - static_cast<int>(std::lround(t * L.h));
  };
  for (int b = 0; b < n; ++b) {
    const double t = fraction(h.at(b), max, o.log_counts);
    if (h.at(b) > 0) fill_rect(img, L.left + b * bw, top_of(b), bw, L.top + L.h - top_of(b), viridis(t));
  }
  // The curve through the bar tops (bin centres), drawn over the bars.
  for (int b = 0; b + 1 < n; ++b)
    draw_line(img, L.left + b * bw + bw / 2, std::min(top_of(b), L.top + L.h - 1),
              L.left + (b + 1) * bw + bw / 2, std::min(top_of(b + 1), L.top + L.h - 1), kCurve);
  return img;
}

// Σ over z: the 3D histogram volume seen along its third axis.
hist::Histogram project_xy(const hist::Histogram& h) {
  hist::Histogram p;
  p.axes = {h.axes[0], h.axes[1]};
  const auto nxy = static_cast<std::size_t>(h.axes[0].bins) * static_cast<std::size_t>(h.axes[1].bins);
  p.counts.assign(nxy, 0);
  for (std::size_t i = 0; i < h.counts.size(); ++i) p.counts[i % nxy] += h.counts[i];
  p.samples = h.samples;  // the edge rows are over (x, y), beyond z: not drawn here
  return p;
}

}  // namespace

Rgb8Image render_histogram(const hist::Histogram& h, const HistogramPictureOptions& options) {
  std::size_t nbins = 1;
  for (const auto& a : h.axes) nbins *= static_cast<std::size_t>(std::max(a.bins, 0));
  if (h.axes.empty() || h.axes.size() > 3 || nbins != h.counts.size() || nbins == 0)
    throw Error("", "histogram", "cannot draw: needs 1 to 3 axes whose bins match the counts");
  if (h.axes.size() == 1) return render_1d(h, options);
  if (h.axes.size() == 2) return render_2d(h, options);
  HistogramPictureOptions o = options;
  const std::string note = std::string("sum over ") + quantity_name(h.axes[2].quantity);
  o.title = o.title.empty() ? note : o.title + " (" + note + ")";
  return render_2d(project_xy(h), o);
}

}  // namespace volsig::picture
