// SPDX-License-Identifier: MIT
// A TF as a picture over the histogram it was designed on (tf/picture.hpp).
// 1D: grey bars of log(1 + count), the opacity curve (2 px) on top, below it a colour bar
// of colour × opacity over a checkerboard (so transparent parts read as transparent).
// 2D/3D: the histogram picture of picture::render_histogram (3D: summed over the third
// axis), the TF's colour blended over each pixel with its opacity (3D: the entry of
// largest opacity along the third axis), then widget outlines at u = 1 (WidgetSet TFs)
// or the α = 0.5 contour (everything else). Without a histogram the TF is drawn alone
// (over black bins in 2D). The TF is baked at one entry per pixel and looked up at the
// pixel centres, so a histogram range other than the space's still lines up.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "plot_common.hpp"
#include "volsig/error.hpp"
#include "volsig/tf/picture.hpp"

namespace volsig::tf {

namespace {

using namespace detail;

constexpr int kPlotHeight = 200;       // 1D plot area, pixels
constexpr int kBarHeight = 16;         // 1D colour bar (× text scale)
constexpr int kLargePlot = 384;        // plots at least this wide get 2× text
constexpr Rgb8 kBars{200, 200, 200};   // histogram bars (1D)
constexpr Rgb8 kCountInk{150, 150, 150};
constexpr float kDarkWidget = 0.3f;    // luminance below which an outline is drawn white
constexpr std::size_t kMax3dEntries = std::size_t{1} << 24;  // 3D bake for the projection

std::string node_id(const Document& doc, std::string_view node) {
  return node.empty() ? doc.output : std::string(node);
}

// The histogram must be over the node's space: the same quantities, in order.
void check_over(const Space& space, const hist::Histogram* over) {
  if (over == nullptr) return;
  std::string want, got;
  bool same = over->axes.size() == space.axes.size();
  for (std::size_t i = 0; i < space.axes.size(); ++i) {
    want += (i ? " × " : "") + std::string(quantity_name(space.axes[i].quantity));
    same = same && over->axes[i].quantity == space.axes[i].quantity;
  }
  for (std::size_t i = 0; i < over->axes.size(); ++i)
    got += (i ? " × " : "") + std::string(quantity_name(over->axes[i].quantity));
  if (!same)
    throw Error("", "histogram", "histogram is " + (got.empty() ? "empty" : got) +
                                     ", TF is over " + want);
}

BakeRequest bake_request(const std::string& node, std::vector<int> size, const PlotOptions& o) {
  BakeRequest r;
  r.node = node;
  r.size = std::move(size);
  r.time = o.time;
  r.histograms = o.histograms;
  return r;
}

// --- 1D -----------------------------------------------------------------------------------

struct Layout1D {
  int ts, gap, th;
  PlotGeometry g;
  int width, height;
};

Layout1D layout_1d(const Space& space, const hist::Histogram* over, const PlotOptions& o) {
  if (o.width < 2) throw Error("", "width", "a 1D plot needs a width of at least 2 pixels");
  Layout1D L{};
  L.ts = o.width >= kLargePlot ? 2 : 1;
  L.gap = 4 * L.ts;
  L.th = picture::text_height(L.ts);
  PlotGeometry& g = L.g;
  g.x = 2 * L.gap + picture::text_width("1", L.ts);
  g.y = L.gap + (o.title.empty() ? 0 : L.th + L.gap) + L.th + L.gap;
  g.width = o.width;
  g.height = kPlotHeight;
  g.bar_y = g.y + g.height + L.gap;
  g.bar_height = kBarHeight * L.ts;
  const SpaceAxis& a = space.axes[0];
  g.x_min = over ? over->axes[0].min : a.min;
  g.x_max = over ? over->axes[0].max : a.max;
  g.y_min = 0;
  g.y_max = 1;
  L.width = std::max({g.x + g.width + 2 * L.gap, picture::text_width(o.title, L.ts) + 2 * L.gap});
  L.height = g.bar_y + g.bar_height + 3 * L.gap + 2 * L.th;
  return L;
}

double count_fraction(const hist::Histogram& h, double x, std::uint64_t max) {
  const int b = h.axes[0].bin(x);
  if (b < 0 || max == 0) return 0;
  return std::log1p(double(h.at(b))) / std::log1p(double(max));
}

// The opacity curve as a 2-pixel line: α = 1 at the plot's top row, 0 at its bottom row.
void draw_opacity(Rgb8Image& img, const PlotGeometry& g, const std::vector<double>& alpha) {
  const auto row = [&](double a) {
    return g.y + 1 + static_cast<int>(std::lround((1 - std::clamp(a, 0.0, 1.0)) * (g.height - 2)));
  };
  for (int c = 0; c < g.width; ++c) {
    const int y1 = row(alpha[c]), y0 = c > 0 ? row(alpha[c - 1]) : y1;
    for (int y = std::min(y0, y1); y <= std::max(y0, y1); ++y) {
      img.set(g.x + c, y, kInk);
      img.set(g.x + c, y - 1, kInk);
    }
  }
}

Rgb8Image plot_1d(const Document& doc, const std::string& node, const Space& space,
              const hist::Histogram* over, const PlotOptions& o) {
  const Layout1D L = layout_1d(space, over, o);
  const PlotGeometry& g = L.g;
  Rgb8Image img(L.width, L.height, kWhite);
  const Table table = bake(doc, bake_request(node, {g.width}, o));
  std::vector<double> alpha(g.width);
  const std::uint64_t max = over ? over->max_count() : 0;
  for (int c = 0; c < g.width; ++c) {
    const double x = pixel_centre(c, g.width, g.x_min, g.x_max);
    const Rgba t = table.lookup(x);
    alpha[c] = t.a;
    if (over) {
      const int bar = static_cast<int>(std::lround(count_fraction(*over, x, max) * g.height));
      fill_rect(img, g.x + c, g.y + g.height - bar, 1, bar, kBars);
    }
    for (int r = 0; r < g.bar_height; ++r) img.set(g.x + c, g.bar_y + r, over_checker(t, c, r));
  }
  draw_opacity(img, g, alpha);
  frame_rect(img, g.x, g.y, g.width, g.height, kFrame);
  frame_rect(img, g.x, g.bar_y, g.width, g.bar_height, kFrame);

  const int ts = L.ts, gap = L.gap, th = L.th;
  if (!o.title.empty())
    picture::draw_text(img, (L.width - picture::text_width(o.title, ts)) / 2, gap, o.title, kInk, ts);
  picture::draw_text(img, gap, g.y - gap - th, "opacity", kInk, ts);
  if (over) {
    const std::string counts = "bars: count (log)";
    picture::draw_text(img, g.x + g.width - picture::text_width(counts, ts), g.y - gap - th, counts,
                       kCountInk, ts);
  }
  picture::draw_text(img, g.x - gap - picture::text_width("1", ts), g.y, "1", kInk, ts);
  picture::draw_text(img, g.x - gap - picture::text_width("0", ts), g.y + g.height - th, "0", kInk, ts);
  draw_value_axis_labels(img, g.x, g.bar_y + g.bar_height + gap, g.width, g.x_min, g.x_max,
                         quantity_name(space.axes[0].quantity), ts, gap);
  return img;
}

// --- 2D / 3D --------------------------------------------------------------------------------

// A histogram with no counts over the space's axes: render_histogram draws its bins black.
hist::Histogram empty_over(const Space& space) {
  hist::Histogram h;
  std::size_t n = 1;
  for (const SpaceAxis& a : space.axes) {
    h.axes.push_back({.quantity = a.quantity, .bins = a.bins, .min = a.min, .max = a.max});
    n *= static_cast<std::size_t>(a.bins);
  }
  h.counts.assign(n, 0);
  return h;
}

// The plot rectangle of a render_histogram picture: the first frame (kFrame, 1 pixel
// outside the plot) whose inner width and height are whole multiples of the bins. The
// colour-count bar's frame lies to its right, so scanning rows from the top and columns
// from the left meets the plot's frame first.
PlotGeometry locate_plot(const Rgb8Image& img, int nx, int ny) {
  const auto is_frame = [&](int x, int y) {
    const Rgb8 p = img.get(x, y);
    return p.r == kFrame.r && p.g == kFrame.g && p.b == kFrame.b;
  };
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      if (!is_frame(x, y)) continue;
      int run = 0, down = 0;
      while (x + run < img.width && is_frame(x + run, y)) ++run;
      while (y + down < img.height && is_frame(x, y + down)) ++down;
      const int w = run - 2, h = down - 2;
      if (w >= nx && h >= ny && w % nx == 0 && h % ny == 0)
        return PlotGeometry{.x = x + 1, .y = y + 1, .width = w, .height = h};
      x += run - 1;
    }
  throw std::logic_error("plot_tf: the histogram picture has no plot frame");
}

// The node's table over the plot's pixels, reduced to 2D (3D: the entry of largest
// opacity along the third axis, as seen down that axis).
Table table_2d(const Document& doc, const std::string& node, const Space& space,
               const PlotGeometry& g, const PlotOptions& o) {
  if (space.dims() == 2) return bake(doc, bake_request(node, {g.width, g.height}, o));
  const std::size_t plane = static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height);
  const int nz = static_cast<int>(std::clamp<std::size_t>(kMax3dEntries / plane, 1,
                                                           static_cast<std::size_t>(space.axes[2].bins)));
  const Table t3 = bake(doc, bake_request(node, {g.width, g.height, nz}, o));
  Table t2 = make_table({t3.axes[0], t3.axes[1]});
  for (std::size_t i = 0; i < plane; ++i) {
    Rgba best = t3.rgba[i];
    for (int k = 1; k < nz; ++k)
      if (const Rgba& c = t3.rgba[i + plane * static_cast<std::size_t>(k)]; c.a > best.a) best = c;
    t2.rgba[i] = best;
  }
  return t2;
}

// u, the normalised radius of a widget (u = 1 on its edge; tf/model.hpp): rectangle max |d|/half,
// ellipse and gaussian the Euclidean norm of d/half (gaussian: one standard deviation),
// triangle the larger of y/half[1] and |dx| over the half-width at y. 3D widgets are
// outlined by their footprint over the first two axes.
double widget_u(const Widget& w, double x, double y) {
  const double dx = (x - w.centre[0]) / w.half[0];
  switch (w.shape) {
    case WidgetShape::rectangle: return std::max(std::abs(dx), std::abs((y - w.centre[1]) / w.half[1]));
    case WidgetShape::ellipse:
    case WidgetShape::gaussian: return std::hypot(dx, (y - w.centre[1]) / w.half[1]);
    case WidgetShape::triangle: {
      const double s = y / w.half[1];  // 0 at the apex (y = 0), 1 at the top
      if (s <= 0) return s == 0 && dx == 0 ? 0 : std::numeric_limits<double>::infinity();
      return std::max(s, std::abs(dx) / s);
    }
  }
  throw std::logic_error("widget_u: unknown shape");
}

// Marks pixels inside (value ≤ 1) with a 4-neighbour in the plot outside (value > 1).
template <class Inside>
void outline(Rgb8Image& img, const PlotGeometry& g, Inside inside, Rgb8 colour) {
  std::vector<char> in(static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height));
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c) in[c + std::size_t(g.width) * r] = inside(c, r) ? 1 : 0;
  const auto at = [&](int c, int r) {
    return c < 0 || r < 0 || c >= g.width || r >= g.height ? true : in[c + std::size_t(g.width) * r] != 0;
  };
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c)
      if (at(c, r) && (!at(c - 1, r) || !at(c + 1, r) || !at(c, r - 1) || !at(c, r + 1)))
        img.set(g.x + c, g.y + r, colour);
}

Rgb8 outline_colour(const Rgba& c) {
  const float lum = 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
  if (lum < kDarkWidget) return kWhite;
  const auto b = [](float v) { return static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(v, 0.0f, 1.0f))); };
  return {b(c.r), b(c.g), b(c.b)};
}

// Pixel (c, r) of the plot in data coordinates.
struct PixelMap {
  const PlotGeometry& g;
  double x(int c) const { return pixel_centre(c, g.width, g.x_min, g.x_max); }
  double y(int r) const { return pixel_centre(g.height - 1 - r, g.height, g.y_min, g.y_max); }
};

Rgb8Image plot_2d(const Document& doc, const std::string& node, const Space& space,
              const hist::Histogram* over, const PlotOptions& o, PlotGeometry* geometry) {
  const hist::Histogram empty = over ? hist::Histogram{} : empty_over(space);
  const hist::Histogram& h = over ? *over : empty;
  picture::HistogramPictureOptions ho;
  ho.title = o.title;
  ho.scale = std::max(1, o.scale);
  Rgb8Image img = picture::render_histogram(h, ho);
  PlotGeometry g = locate_plot(img, h.axes[0].bins, h.axes[1].bins);
  g.x_min = h.axes[0].min;
  g.x_max = h.axes[0].max;
  g.y_min = h.axes[1].min;
  g.y_max = h.axes[1].max;
  if (geometry) {
    *geometry = g;
    return img;
  }
  const Table t = table_2d(doc, node, space, g, o);
  const PixelMap px{g};
  std::vector<float> alpha(static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height));
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c) {
      const Rgba v = t.lookup(px.x(c), px.y(r));
      const double a = std::clamp(static_cast<double>(v.a), 0.0, 1.0);
      alpha[c + std::size_t(g.width) * r] = static_cast<float>(a);
      const Rgb8 under = img.get(g.x + c, g.y + r);
      const auto blend = [&](std::uint8_t u, float col) {
        const double cc = std::clamp(static_cast<double>(col), 0.0, 1.0);
        return static_cast<std::uint8_t>(std::lround((1 - a) * u + a * 255.0 * cc));
      };
      img.set(g.x + c, g.y + r, {blend(under.r, v.r), blend(under.g, v.g), blend(under.b, v.b)});
    }
  const TransferFunction* tf = doc.find_tf(node);
  if (const auto* set = tf ? std::get_if<WidgetSet>(&tf->body) : nullptr) {
    for (const Widget& w : set->widgets)
      outline(img, g, [&](int c, int r) { return widget_u(w, px.x(c), px.y(r)) <= 1; },
              outline_colour(w.colour));
  } else {
    outline(img, g, [&](int c, int r) { return alpha[c + std::size_t(g.width) * r] >= 0.5f; }, kWhite);
  }
  return img;
}

Rgb8Image draw(const Document& doc, std::string_view node_in, const hist::Histogram* over,
           const PlotOptions& options, PlotGeometry* geometry) {
  const std::string node = node_id(doc, node_in);
  const Space& space = doc.space_of(node);
  if (space.dims() < 1 || space.dims() > 3)
    throw Error("", "spaces", "space '" + space.id + "' has no axes to plot");
  check_over(space, over);
  if (space.dims() == 1) {
    if (geometry) {
      *geometry = layout_1d(space, over, options).g;
      return {};
    }
    return plot_1d(doc, node, space, over, options);
  }
  return plot_2d(doc, node, space, over, options, geometry);
}

}  // namespace

Rgb8Image plot_tf(const Document& doc, std::string_view node, const hist::Histogram* over,
                       const PlotOptions& options) {
  return draw(doc, node, over, options, nullptr);
}

PlotGeometry plot_tf_geometry(const Document& doc, std::string_view node,
                              const hist::Histogram* over, const PlotOptions& options) {
  PlotGeometry g;
  draw(doc, node, over, options, &g);
  return g;
}

}  // namespace volsig::tf
