// SPDX-License-Identifier: MIT
// A key-framed timeline (METHODS.md §7) as a strip (tf/picture.hpp): one band of rows per
// time step from the first key (top) to the last, each the table baked at that time as
// colour × opacity over a checkerboard, the value axis across. 2D/3D timelines are
// projected by taking, per value, the entry of largest opacity over the other axes: the
// most opaque thing a ray could meet at that value. Key times are ticked and labelled on
// the left.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "plot_common.hpp"
#include "volsig/error.hpp"
#include "volsig/tf/picture.hpp"

namespace volsig::tf {

namespace {

using namespace detail;

constexpr int kStripHeight = 256;  // pixels the steps share, at least 2 rows each
constexpr int kLargeStrip = 384;   // strips at least this wide get 2× text
constexpr std::size_t kMaxEntries = std::size_t{1} << 24;  // per baked time (2D/3D)

struct Layout {
  int ts, gap, th, tick;
  PlotGeometry g;
  int width, height;
  std::vector<double> times;  // per step
};

const Timeline& timeline_of(const Document& doc) {
  if (!doc.timeline) throw Error("", "timeline", "the document has no timeline");
  if (doc.timeline->keys.empty()) throw Error("", "timeline.keys", "the timeline has no key");
  return *doc.timeline;
}

Layout layout(const Document& doc, int steps, int width) {
  if (steps < 1) throw Error("", "steps", "expected at least 1 step, got " + std::to_string(steps));
  if (width < 2) throw Error("", "width", "expected at least 2 pixels, got " + std::to_string(width));
  const Timeline& tl = timeline_of(doc);
  const Space& space = doc.space_of(kTimelineId);
  Layout L{};
  L.ts = width >= kLargeStrip ? 2 : 1;
  L.gap = 4 * L.ts;
  L.th = picture::text_height(L.ts);
  L.tick = 6 * L.ts;
  int label_w = picture::text_width("time", L.ts);
  for (const Key& k : tl.keys) label_w = std::max(label_w, picture::text_width(format_value(k.time), L.ts));
  PlotGeometry& g = L.g;
  g.x = L.gap + label_w + L.gap + L.tick;
  g.y = L.gap + L.th + L.gap;
  g.width = width;
  g.row_height = std::max(2, kStripHeight / steps);
  g.height = steps * g.row_height;
  g.x_min = space.axes[0].min;
  g.x_max = space.axes[0].max;
  g.y_min = tl.keys.front().time;
  g.y_max = tl.keys.back().time;
  L.width = g.x + g.width + 2 * L.gap;
  L.height = g.y + g.height + 3 * L.gap + 2 * L.th;
  for (int s = 0; s < steps; ++s)
    L.times.push_back(steps == 1 ? g.y_min : g.y_min + s * (g.y_max - g.y_min) / (steps - 1));
  return L;
}

// The timeline baked at time t, one entry per column; 2D/3D: the most opaque entry over
// the other axes.
std::vector<Rgba> row_at(const Document& doc, const Space& space, int width, double t,
                         const std::map<std::string, hist::Histogram>& histograms) {
  BakeRequest r;
  r.node = kTimelineId;
  r.time = t;
  r.histograms = histograms;
  r.size = {width};
  std::size_t extra = 1;
  for (int a = 1; a < space.dims(); ++a) {
    const std::size_t room = std::max<std::size_t>(1, kMaxEntries / (std::size_t(width) * extra));
    const int n = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(space.axes[a].bins), room));
    r.size.push_back(n);
    extra *= static_cast<std::size_t>(n);
  }
  const Table table = bake(doc, r);
  if (table.rgba.size() != std::size_t(width) * extra)
    throw std::logic_error("plot_timeline: the baked table has the wrong size");
  std::vector<Rgba> row(table.rgba.begin(), table.rgba.begin() + width);
  for (std::size_t k = 1; k < extra; ++k)
    for (int c = 0; c < width; ++c)
      if (const Rgba& v = table.rgba[c + std::size_t(width) * k]; v.a > row[c].a) row[c] = v;
  return row;
}

}  // namespace

PlotGeometry plot_timeline_geometry(const Document& doc, int steps, int width) {
  return layout(doc, steps, width).g;
}

Rgb8Image plot_timeline(const Document& doc, int steps, int width,
                             const std::map<std::string, hist::Histogram>& histograms) {
  const Layout L = layout(doc, steps, width);
  const PlotGeometry& g = L.g;
  const Space& space = doc.space_of(kTimelineId);
  Rgb8Image img(L.width, L.height, kWhite);
  for (int s = 0; s < steps; ++s) {
    const std::vector<Rgba> row = row_at(doc, space, width, L.times[s], histograms);
    for (int dy = 0; dy < g.row_height; ++dy) {
      const int r = s * g.row_height + dy;  // row within the strip (checkerboard origin)
      for (int c = 0; c < width; ++c) img.set(g.x + c, g.y + r, over_checker(row[c], c, r));
    }
  }
  frame_rect(img, g.x, g.y, g.width, g.height, kFrame);

  // Key times: a tick at the middle of the key's step, its label left of it (skipped
  // where it would overlap the label above).
  const int ts = L.ts, gap = L.gap, th = L.th;
  picture::draw_text(img, gap, gap, "time", kInk, ts);
  int free_from = 0;
  const Timeline& tl = *doc.timeline;
  const double span = g.y_max - g.y_min;
  for (const Key& k : tl.keys) {
    const int s = span > 0 ? static_cast<int>(std::lround((k.time - g.y_min) / span * (steps - 1))) : 0;
    const int yc = g.y + s * g.row_height + g.row_height / 2;
    fill_rect(img, g.x - 1 - L.tick, yc, L.tick, ts, kInk);
    const int ty = std::clamp(yc - th / 2, 0, L.height - th);
    if (ty < free_from) continue;
    const std::string label = format_value(k.time);
    picture::draw_text(img, g.x - 1 - L.tick - gap - picture::text_width(label, ts), ty, label, kInk, ts);
    free_from = ty + th + ts;
  }
  draw_value_axis_labels(img, g.x, g.y + g.height + gap, g.width, g.x_min, g.x_max,
                         quantity_name(space.axes[0].quantity), ts, gap);
  return img;
}

}  // namespace volsig::tf
