// SPDX-License-Identifier: MIT
// Histogram ↔ space linking (METHODS.md §11): a region of the value × |∇f| histogram, the
// samples inside it, and their projections blended over a rendering.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>

#include "volsig/error.hpp"
#include "volsig/highlight.hpp"

namespace volsig::render {

namespace {

constexpr std::string_view kForms =
    "expected 'value=MIN:MAX,gradmag=MIN:MAX' (either part, ends may be empty, inf or -inf) "
    "or 'polygon=V:G;V:G;V:G...'";

// p on the segment a–b (the region is closed, as the ranges are: edges belong to it). The
// tolerance is relative to the segment's size, so it is scale free.
bool on_segment(const std::array<double, 2>& a, const std::array<double, 2>& b, double x, double y) {
  const double ex = b[0] - a[0], ey = b[1] - a[1];
  const double px = x - a[0], py = y - a[1];
  const double cross = ex * py - ey * px;
  const double len2 = ex * ex + ey * ey;
  if (std::abs(cross) > 1e-12 * (len2 + std::abs(ex * px) + std::abs(ey * py))) return false;
  const double dot = ex * px + ey * py;
  return dot >= 0 && dot <= len2;
}

// Even–odd rule: count the edges that cross the horizontal ray from (x, y) towards +x,
// each edge half-open in y so that a vertex on the ray is counted once.
bool in_polygon(const std::vector<std::array<double, 2>>& poly, double x, double y) {
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto& a = poly[j];
    const auto& b = poly[i];
    if (on_segment(a, b, x, y)) return true;
    if ((a[1] > y) != (b[1] > y)) {
      const double xc = a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
      if (x < xc) inside = !inside;
    }
  }
  return inside;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// A number, or an open end: "inf", "+inf", "-inf", or empty (→ `open`).
double parse_bound(std::string_view s, double open, const std::string& option, std::string_view what) {
  s = trim(s);
  if (s.empty()) return open;
  if (s == "inf" || s == "+inf") return INFINITY;
  if (s == "-inf") return -INFINITY;
  double v = 0;
  const char* end = s.data() + s.size();
  const char* first = s.data() + (s.front() == '+' ? 1 : 0);
  const auto r = std::from_chars(first, end, v);
  if (r.ec != std::errc() || r.ptr != end || !std::isfinite(v))
    throw Error("", option, std::string(what) + ": '" + std::string(s) + "' is not a number");
  return v;
}

// "MIN:MAX" → the two bounds; MIN ≤ MAX.
std::array<double, 2> parse_range(std::string_view s, const std::string& option, std::string_view what) {
  const std::size_t colon = s.find(':');
  if (colon == std::string_view::npos || s.find(':', colon + 1) != std::string_view::npos)
    throw Error("", option, std::string(what) + ": expected MIN:MAX, got '" + std::string(s) + "'");
  const double lo = parse_bound(s.substr(0, colon), -INFINITY, option, what);
  const double hi = parse_bound(s.substr(colon + 1), INFINITY, option, what);
  if (lo > hi)
    throw Error("", option, std::string(what) + ": the minimum is above the maximum in '" +
                                std::string(s) + "'");
  return {lo, hi};
}

std::vector<std::array<double, 2>> parse_polygon(std::string_view s, const std::string& option) {
  std::vector<std::array<double, 2>> poly;
  while (true) {
    const std::size_t semi = s.find(';');
    const std::string_view vertex = trim(s.substr(0, semi));
    const std::size_t colon = vertex.find(':');
    if (colon == std::string_view::npos || vertex.find(':', colon + 1) != std::string_view::npos)
      throw Error("", option, "polygon: expected a vertex V:G, got '" + std::string(vertex) + "'");
    const auto number = [&](std::string_view t) {
      t = trim(t);
      if (t.empty() || t == "inf" || t == "+inf" || t == "-inf")
        throw Error("", option, "polygon: vertex '" + std::string(vertex) + "' must be finite");
      return parse_bound(t, 0, option, "polygon");
    };
    poly.push_back({number(vertex.substr(0, colon)), number(vertex.substr(colon + 1))});
    if (semi == std::string_view::npos) break;
    s.remove_prefix(semi + 1);
  }
  if (poly.size() < 3)
    throw Error("", option, "polygon: expected at least 3 vertices, got " + std::to_string(poly.size()));
  return poly;
}

}  // namespace

bool Region::contains(double value, double gradmag) const {
  if (!polygon.empty()) return in_polygon(polygon, value, gradmag);
  // Closed ranges; NaN compares false and is never inside.
  return value >= value_min && value <= value_max && gradmag >= gradmag_min && gradmag <= gradmag_max;
}

Region parse_region(const std::string& text, const std::string& option) {
  std::string_view s = trim(text);
  if (s.empty()) throw Error("", option, "empty region: " + std::string(kForms));
  Region r;
  bool have_value = false, have_gradmag = false;
  if (s.substr(0, 8) == "polygon=") {
    r.polygon = parse_polygon(s.substr(8), option);
    return r;
  }
  while (!s.empty()) {
    const std::size_t comma = s.find(',');
    const std::string_view part = trim(s.substr(0, comma));
    const std::size_t eq = part.find('=');
    const std::string_view key = eq == std::string_view::npos ? part : trim(part.substr(0, eq));
    if (eq == std::string_view::npos || (key != "value" && key != "gradmag"))
      throw Error("", option, "unknown part '" + std::string(part) + "': " + std::string(kForms));
    bool& seen = key == "value" ? have_value : have_gradmag;
    if (seen) throw Error("", option, std::string(key) + " is given twice");
    seen = true;
    const auto range = parse_range(part.substr(eq + 1), option, key);
    if (key == "value") {
      r.value_min = range[0];
      r.value_max = range[1];
    } else {
      r.gradmag_min = range[0];
      r.gradmag_max = range[1];
    }
    if (comma == std::string_view::npos) break;
    s.remove_prefix(comma + 1);
    if (trim(s).empty()) throw Error("", option, "a part is missing after the last ','");
  }
  return r;
}

std::vector<std::size_t> select_samples(const SampleChannels& channels, const Region& region) {
  const FloatBuffer& value = channels.value;
  const bool open_gradmag = region.polygon.empty() && region.gradmag_min == -INFINITY &&
                            region.gradmag_max == INFINITY;
  if (!open_gradmag && channels.gradmag.size() != value.size())
    throw Error("", "render/highlight", "the region limits |∇f|, but the channels have no gradmag");
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const double g = open_gradmag ? 0.0 : static_cast<double>(channels.gradmag[i]);
    if (region.contains(value[i], g)) out.push_back(i);
  }
  return out;
}

std::vector<Vec3> sample_positions(const Dataset& data, const std::vector<std::size_t>& samples) {
  const std::size_t n = data.sample_count();
  std::vector<Vec3> out;
  out.reserve(samples.size());
  for (const std::size_t s : samples) {
    if (s >= n)
      throw Error(data.source, "samples",
                  "index " + std::to_string(s) + " is beyond the " + std::to_string(n) + " samples");
    if (data.structured()) {
      const GridGeometry& g = data.grid();
      const auto nx = static_cast<std::size_t>(g.dims[0]), ny = static_cast<std::size_t>(g.dims[1]);
      out.push_back(g.position(static_cast<std::int64_t>(s % nx), static_cast<std::int64_t>(s / nx % ny),
                               static_cast<std::int64_t>(s / (nx * ny))));
    } else {
      out.push_back(data.mesh().points[s]);
    }
  }
  return out;
}

std::size_t draw_highlight(RgbaFloatImage& image, const View& view, const std::vector<Vec3>& positions,
                           const HighlightStyle& style) {
  image.check();
  const float o = std::clamp(style.opacity, 0.0f, 1.0f);
  const int r = std::max(style.radius, 0);
  std::size_t drawn = 0;
  for (const Vec3& p : positions) {
    const auto q = view.project(p);
    if (!q || (*q)[2] < 0) continue;  // behind the eye (orthographic views too)
    if (!((*q)[0] >= 0 && (*q)[0] < image.width && (*q)[1] >= 0 && (*q)[1] < image.height)) continue;
    const int ci = static_cast<int>((*q)[0]), cj = static_cast<int>((*q)[1]);
    // The disc: pixels whose offset from the sample's pixel is within the radius, clipped.
    for (int dj = -r; dj <= r; ++dj) {
      for (int di = -r; di <= r; ++di) {
        const int i = ci + di, j = cj + dj;
        if (di * di + dj * dj > r * r || i < 0 || j < 0 || i >= image.width || j >= image.height) continue;
        RgbaFloat& px = image.pixels[static_cast<std::size_t>(j) * static_cast<std::size_t>(image.width) +
                                     static_cast<std::size_t>(i)];
        for (int c = 0; c < 3; ++c) px[c] = (1.0f - o) * px[c] + o * style.colour[static_cast<std::size_t>(c)];
        px[3] += (1.0f - px[3]) * o;
      }
    }
    ++drawn;
  }
  return drawn;
}

}  // namespace volsig::render
