// SPDX-License-Identifier: MIT
// Arc detection in a value × |∇f| histogram (docs/ARCS.md): a Hough transform per curve
// family with non-maximum suppression, least-squares refinements of each peak's ridge
// under every boundary model, a confidence from the bins along each refined curve, the
// model the histogram supports best, and one arc per boundary.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <boost/math/special_functions/erf.hpp>
#include <cmath>
#include <optional>
#include <string>
#include <tuple>

#include "volsig/arcs.hpp"
#include "volsig/error.hpp"

namespace volsig::arcs {

namespace {

// The histogram summed into at most `cells` columns and rows: the Hough transform's
// resolution, and log(1 + count) per cell so that faint arcs vote too.
struct Coarse {
  int nx = 0, ny = 0;
  std::vector<double> edge;      // nx + 1 column edges in value
  std::vector<double> centre;    // column centres
  std::vector<double> row_g;     // row centres in |∇f|
  double dg = 0;                 // row height
  std::vector<double> weight;    // weight[i + nx·j]
};

Coarse coarsen(const hist::Histogram& h, int cells) {
  const hist::Axis& ax = h.axes[0];
  const hist::Axis& ay = h.axes[1];
  const int fx = (ax.bins + cells - 1) / cells, fy = (ay.bins + cells - 1) / cells;
  Coarse c;
  c.nx = (ax.bins + fx - 1) / fx;
  c.ny = (ay.bins + fy - 1) / fy;
  const double bx = (ax.max - ax.min) / ax.bins, by = (ay.max - ay.min) / ay.bins;
  for (int i = 0; i <= c.nx; ++i) c.edge.push_back(ax.min + bx * std::min(ax.bins, i * fx));
  for (int i = 0; i < c.nx; ++i) c.centre.push_back(0.5 * (c.edge[i] + c.edge[i + 1]));
  c.dg = by * fy;
  for (int j = 0; j < c.ny; ++j) c.row_g.push_back(ay.min + by * (0.5 * (std::min(ay.bins, (j + 1) * fy) + j * fy)));
  std::vector<std::uint64_t> sum(static_cast<std::size_t>(c.nx) * c.ny, 0);
  for (int y = 0; y < ay.bins; ++y)
    for (int x = 0; x < ax.bins; ++x) sum[static_cast<std::size_t>(x / fx + c.nx * (y / fy))] += h.at(x, y);
  c.weight.resize(sum.size());
  for (std::size_t i = 0; i < sum.size(); ++i) c.weight[i] = std::log1p(static_cast<double>(sum[i]));
  return c;
}

// The curve families the transform votes for: each boundary model, the one-sided edge
// with its sharp side at either end.
struct Family {
  BoundaryModel model;
  bool sharp_high;
};
constexpr Family kFamilies[] = {{BoundaryModel::blurred_step, false},
                                {BoundaryModel::ramp, false},
                                {BoundaryModel::one_sided, false},
                                {BoundaryModel::one_sided, true}};

// How far above a point of the curve at u = (v − v₁)/(v₂ − v₁) its height lies:
// height / g(u).
double apex_factor(const Family& f, double u) {
  switch (f.model) {
    case BoundaryModel::blurred_step: {
      const double t = boost::math::erf_inv(std::clamp(2.0 * u - 1.0, -1.0 + 1e-15, 1.0 - 1e-15));  // ±1 throws
      return std::exp(t * t);
    }
    case BoundaryModel::ramp: return 1.0;
    case BoundaryModel::one_sided: return f.sharp_high ? 1.0 / u : 1.0 / (1.0 - u);
  }
  return 1.0;
}

struct Peak {
  int family, a, b, k;
  double score;
};

// Votes: every cell (i, j) above the floor votes, for each pair of column edges a ≤ i < b,
// for the height that puts the family's curve from edge a to edge b through its centre,
// split linearly between the two nearest height cells. A cell's score is its votes over
// the square root of the columns it spans: between the mean log-count along the curve,
// which a short arc on a steep, crowded foot of a long one would win, and the sum, which
// wide arcs crossing many ridges would; a stretch of a ridge scores less than all of it.
void hough_peaks(const Coarse& c, int family, int min_cols, double g_floor, double h_min, double h_max, int kh,
                 std::vector<Peak>& peaks) {
  const Family& fam = kFamilies[family];
  const int n = c.nx;
  const double dh = h_max / kh;
  const auto at = [&](int a, int b, int k) {
    return (static_cast<std::size_t>(a) * (n + 1) + static_cast<std::size_t>(b)) * kh + static_cast<std::size_t>(k);
  };
  std::vector<float> acc(static_cast<std::size_t>(n + 1) * (n + 1) * kh, 0.0f);
  // Per column, its cells above the floor (row, weight).
  std::vector<std::vector<std::pair<double, double>>> columns(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < c.ny; ++j) {
      const double w = c.weight[static_cast<std::size_t>(i + n * j)];
      if (w > 0 && c.row_g[j] >= g_floor) columns[i].emplace_back(c.row_g[j], w);
    }
  // Each a owns acc[a][·][·]: no two tasks write the same cell.
  tbb::parallel_for(tbb::blocked_range<int>(0, n), [&](const tbb::blocked_range<int>& r) {
    for (int a = r.begin(); a < r.end(); ++a)
      for (int b = a + min_cols; b <= n; ++b) {
        const double v1 = c.edge[a], v2 = c.edge[b];
        for (int i = a; i < b; ++i) {
          if (columns[i].empty()) continue;
          const double e = apex_factor(fam, (c.centre[i] - v1) / (v2 - v1));
          for (const auto& [g, w] : columns[i]) {
            const double k = g * e / dh - 0.5;
            if (k >= kh - 1) break;  // rows rise: the rest are higher still
            if (k < 0) continue;
            const int k0 = static_cast<int>(k);
            const double f = k - k0;
            acc[at(a, b, k0)] += static_cast<float>(w * (1 - f));
            acc[at(a, b, k0 + 1)] += static_cast<float>(w * f);
          }
        }
      }
  });
  const int k_min = std::max(1, static_cast<int>(std::ceil(h_min / dh - 0.5)));
  const auto score = [&](int a, int b, int k) {
    return b - a < min_cols || k < k_min ? 0.0 : acc[at(a, b, k)] / std::sqrt(double(b - a));
  };
  for (int a = 0; a < n; ++a)
    for (int b = a + min_cols; b <= n; ++b)
      for (int k = k_min; k < kh; ++k) {
        const double s = score(a, b, k);
        if (s <= 0) continue;
        bool is_max = true;
        for (int da = -1; da <= 1 && is_max; ++da)
          for (int db = -1; db <= 1 && is_max; ++db)
            for (int dk = -1; dk <= 1 && is_max; ++dk) {
              const int a2 = a + da, b2 = b + db, k2 = k + dk;
              if ((da | db | dk) == 0 || a2 < 0 || b2 > n || k2 < 0 || k2 >= kh || b2 <= a2) continue;
              const double s2 = score(a2, b2, k2);
              // Ties go to the first in scan order, so a plateau gives one peak.
              if (s2 > s || (s2 == s && std::tie(a2, b2, k2) < std::tie(a, b, k))) is_max = false;
            }
        if (is_max) peaks.push_back({family, a, b, k, s});
      }
}

// A curve tabulated once for the column loops (a blurred curve's gradient_at computes
// its whole profile).
class Lookup {
 public:
  explicit Lookup(const BoundaryCurve& c) : c_(c) {
    for (const auto& [v, g] : curve_points(c, 512)) {
      v_.push_back(v);
      g_.push_back(g);
    }
  }
  double at(double v) const {
    if (!(v > c_.v1 && v < c_.v2) || v_.empty()) return 0.0;
    const auto it = std::upper_bound(v_.begin(), v_.end(), v);
    if (it == v_.begin()) return g_.front();
    if (it == v_.end()) return g_.back();
    const std::size_t i = static_cast<std::size_t>(it - v_.begin());
    const double t = v_[i] > v_[i - 1] ? (v - v_[i - 1]) / (v_[i] - v_[i - 1]) : 0.0;
    return g_[i - 1] + t * (g_[i] - g_[i - 1]);
  }

 private:
  BoundaryCurve c_;
  std::vector<double> v_, g_;
};

// The full-resolution histogram seen column by column.
struct Columns {
  const hist::Histogram& h;
  double v0, dv, g0, dg;
  int nx, ny;
  explicit Columns(const hist::Histogram& hh)
      : h(hh), v0(hh.axes[0].min), dv((hh.axes[0].max - hh.axes[0].min) / hh.axes[0].bins),
        g0(hh.axes[1].min), dg((hh.axes[1].max - hh.axes[1].min) / hh.axes[1].bins),
        nx(hh.axes[0].bins), ny(hh.axes[1].bins) {}
  double v(int x) const { return v0 + (x + 0.5) * dv; }
  double g(int y) const { return g0 + (y + 0.5) * dg; }
  double g_max() const { return g0 + ny * dg; }
  int row(double g) const { return static_cast<int>(std::floor((g - g0) / dg)); }
};

// Ridge points within [lo(v), hi(v)] per column, for the columns of [from, to].
template <class Band>
std::vector<RidgePoint> ridge(const Columns& cols, double from, double to, const BoundaryCurve& c, Band&& band) {
  std::vector<RidgePoint> out;
  const int x0 = std::max(0, static_cast<int>(std::floor((from - cols.v0) / cols.dv)));
  const int x1 = std::min(cols.nx - 1, static_cast<int>(std::ceil((to - cols.v0) / cols.dv)));
  for (int x = x0; x <= x1; ++x) {
    const auto [lo, hi] = band(cols.v(x));
    if (!(hi > lo)) continue;
    double sw = 0, sg = 0;
    for (int y = std::max(0, cols.row(lo)); y <= std::min(cols.ny - 1, cols.row(hi)); ++y) {
      const double g = cols.g(y);
      if (g < lo || g > hi) continue;
      const double w = std::log1p(static_cast<double>(cols.h.at(x, y)));
      sw += w;
      sg += w * g;
    }
    if (sw > 0)
      out.push_back({cols.v(x), sg / sw, sw, cols.dv, lo, false});
    else if (cols.v(x) < c.v1 || cols.v(x) > c.v2)
      out.push_back({cols.v(x), 0.0, 0.0, cols.dv, lo, true});  // weighed below
  }
  // A column past an end whose band is empty says the curve does not go on there (above
  // the band's floor), with the median weight: without them, a flat ramp could grow past
  // its ends at no cost. Inside, an empty column is a gap (sampling leaves them), not
  // evidence, and the estimated feet of an arc sit lower than any model's.
  std::vector<double> weights;
  for (const RidgePoint& p : out)
    if (p.weight > 0) weights.push_back(p.weight);
  if (weights.empty()) return {};
  std::nth_element(weights.begin(), weights.begin() + static_cast<std::ptrdiff_t>(weights.size() / 2), weights.end());
  const double median = weights[weights.size() / 2];
  for (RidgePoint& p : out)
    if (p.weight == 0) p.weight = median;
  return out;
}

// Confidence and samples of a curve (Arc::confidence). A column under the curve supports
// it when the bins within its tolerance hold samples, over twice as densely as the band of
// the same width one band-width above (uniform noise does not: a ridge does, even one
// that the grid's directions thicken near its apex). A column just past
// an end where the curve ends high (a ramp, a one-sided edge's sharp side) supports the
// end when the band at the end's height is empty there: a stretch of a longer ridge is
// not a boundary. Returns the supporting columns less the others: the measure by which the
// best of several arcs for one boundary is chosen (a stretch of it has fewer supporting
// columns, one drawn past its ends more that do not support it).
int score_arc(const Columns& cols, double g_floor, double h_min, Arc& arc) {
  int considered = 0, support = 0;
  double top_supported = 0;
  std::uint64_t samples = 0;
  const Lookup curve(arc.curve);
  // Counts and bins of a column's band on the curve and of its neighbour one band-width
  // above, or below where the axis leaves too little room above (an arc at the top of a
  // clipped axis, or noise that the axis cuts off).
  struct Band {
    std::uint64_t on = 0, side = 0;
    int on_bins = 0, side_bins = 0;
    bool supports() const {
      return on > 0 && (side_bins == 0 || double(on) / on_bins > 2.0 * double(side) / side_bins);
    }
  };
  const auto band = [&](int x, double pred, double tol) {
    Band b, below;
    for (int y = std::max(0, cols.row(pred - 4 * tol)); y <= std::min(cols.ny - 1, cols.row(pred + 4 * tol)); ++y) {
      const double d = cols.g(y) - pred;
      const std::uint64_t n = cols.h.at(x, y);
      if (std::abs(d) <= tol) {
        b.on += n;
        ++b.on_bins;
      } else if (d > 2 * tol && d <= 4 * tol) {
        b.side += n;
        ++b.side_bins;
      } else if (d < -2 * tol && d >= -4 * tol && cols.g(y) >= g_floor) {
        below.side += n;
        ++below.side_bins;
      }
    }
    if (2 * b.side_bins < b.on_bins) {
      b.side = below.side;
      b.side_bins = below.side_bins;
    }
    return b;
  };
  for (int x = 0; x < cols.nx; ++x) {
    const double pred = curve.at(cols.v(x));
    const double tol = std::max(1.5 * cols.dg, 0.15 * pred);
    if (pred < g_floor || pred - tol > cols.g_max()) continue;
    const Band b = band(x, pred, tol);
    const std::uint64_t on = b.on;
    ++considered;
    if (b.supports()) {
      ++support;
      top_supported = std::max(top_supported, pred);
    }
    samples += on;
  }
  const BoundaryCurve& c = arc.curve;
  const double margin = std::max(2 * cols.dv, 0.05 * (c.v2 - c.v1));
  for (const int side : {0, 1}) {
    const double eps = 1e-6 * (c.v2 - c.v1);
    const double end = curve.at(side == 0 ? c.v1 + eps : c.v2 - eps);
    if (end < g_floor) continue;
    const double tol = std::max(1.5 * cols.dg, 0.15 * end);
    for (int x = 0; x < cols.nx; ++x) {
      const double v = cols.v(x);
      const bool beyond = side == 0 ? v < c.v1 && v >= c.v1 - margin : v > c.v2 && v <= c.v2 + margin;
      if (!beyond) continue;
      ++considered;
      if (band(x, end, tol).on == 0) ++support;
    }
  }
  // Where only the curve's low part is supported, it runs along the top of a material's
  // blob on the floor, not over a boundary.
  arc.confidence = considered >= 3 && top_supported >= h_min ? double(support) / considered : 0.0;
  arc.samples = samples;
  return 2 * support - considered;
}

// Whether two arcs are the same boundary: their value intervals overlap over half the
// shorter one and their curves agree there (within a quarter of the higher one's height).
bool same_boundary(const BoundaryCurve& a, const BoundaryCurve& b) {
  const double lo = std::max(a.v1, b.v1), hi = std::min(a.v2, b.v2);
  if (!(hi - lo > 0.5 * std::min(a.v2 - a.v1, b.v2 - b.v1))) return false;
  const Lookup la(a), lb(b);
  double diff = 0, top = 0;
  for (int i = 0; i < 32; ++i) {
    const double v = lo + (hi - lo) * (i + 0.5) / 32;
    const double ga = la.at(v), gb = lb.at(v);
    diff += std::abs(ga - gb) / 32;
    top = std::max({top, ga, gb});
  }
  return diff < 0.25 * top;
}

// The histogram with s × s bins summed into one, its axes extended to whole cells.
hist::Histogram merged_bins(const hist::Histogram& h, int s) {
  hist::Histogram m;
  m.axes = h.axes;
  for (hist::Axis& a : m.axes) {
    const double width = (a.max - a.min) / a.bins;
    a.bins = (a.bins + s - 1) / s;
    a.max = a.min + width * s * a.bins;
  }
  const int nx = h.axes[0].bins, ny = h.axes[1].bins, mx = m.axes[0].bins;
  m.counts.assign(static_cast<std::size_t>(mx) * static_cast<std::size_t>(m.axes[1].bins), 0);
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x)
      m.counts[static_cast<std::size_t>(x / s) + static_cast<std::size_t>(mx) * static_cast<std::size_t>(y / s)] +=
          h.counts[static_cast<std::size_t>(x) + static_cast<std::size_t>(nx) * static_cast<std::size_t>(y)];
  return m;
}

// How many bins (1, 2 or 4 per axis, while 32 per axis remain) are merged into one before
// the ridges are followed: the fewest at which at least 80 % of the columns that hold
// samples above `g_floor` with 4 × 4 merged hold some too. A continuous ridge puts
// samples in every column it crosses; a dotted one leaves gaps between its dots.
int bins_for_ridges(const hist::Histogram& h, double g_floor) {
  const int nx = h.axes[0].bins, ny = h.axes[1].bins;
  const double dg = (h.axes[1].max - h.axes[1].min) / ny;
  std::vector<char> held(static_cast<std::size_t>(nx), 0);  // column x holds samples above the floor
  for (int x = 0; x < nx; ++x)
    for (int y = 0; y < ny && !held[x]; ++y)
      held[x] = h.axes[1].min + (y + 0.5) * dg >= g_floor && h.counts[static_cast<std::size_t>(x + nx * y)] > 0;
  const auto columns_held = [&](int s) {
    std::vector<char> c(static_cast<std::size_t>((nx + s - 1) / s), 0);
    for (int x = 0; x < nx; ++x) c[x / s] |= held[x];
    return c;
  };
  int coarsest = 1;
  while (coarsest < 4 && nx / (2 * coarsest) >= 32 && ny / (2 * coarsest) >= 32) coarsest *= 2;
  const std::vector<char> reference = columns_held(coarsest);
  for (int s = 1; s < coarsest; s *= 2) {
    const std::vector<char> c = columns_held(s);
    std::size_t candidates = 0, filled = 0;
    for (std::size_t x = 0; x < c.size(); ++x)
      if (reference[x * s / coarsest]) {
        ++candidates;
        filled += c[x] != 0;
      }
    if (candidates == 0 || 5 * filled >= 4 * candidates) return s;
  }
  return coarsest;
}

}  // namespace

std::vector<Arc> detect_arcs(const hist::Histogram& h, const ArcOptions& o) {
  if (h.axes.size() != 2 || h.axes[0].quantity != Quantity::value || h.axes[1].quantity != Quantity::gradmag ||
      h.counts.size() != static_cast<std::size_t>(h.axes[0].bins) * static_cast<std::size_t>(h.axes[1].bins))
    throw Error("", "histogram", "arc detection needs a value × gradmag histogram");
  if (h.axes[0].bins < 8 || h.axes[1].bins < 8)
    throw Error("", "bins", "arc detection needs at least 8 bins on each axis");
  const int cells = std::clamp(o.parameter_bins, 16, 256);
  const Coarse coarse = coarsen(h, cells);
  // The lowest rows hold the materials' insides (|∇f| near 0), not boundaries.
  const double g_floor = std::max(h.axes[1].min, 0.0) + 2 * coarse.dg;
  // The ridges are followed and scored in the finest bins that keep them continuous
  // (bins_for_ridges): a boundary that few samples cross, or one narrower than the grid
  // spacing, leaves a dotted ridge in fine bins (its samples sit on discrete values),
  // whose gaps count against it while its dense feet pass alone as short arcs.
  const int scale = bins_for_ridges(h, g_floor);
  const hist::Histogram merged = scale > 1 ? merged_bins(h, scale) : hist::Histogram{};
  const Columns cols(scale > 1 ? merged : h);
  const double range = h.axes[0].max - h.axes[0].min;
  const int min_cols = std::max(3, static_cast<int>(std::ceil(o.min_width * coarse.nx)));
  // Heights up to 1.5× the axis: an arc whose apex the axis cut still shows its flanks.
  // At least 6 rows: lower "arcs" are the tops of the materials' blobs on the floor.
  const double h_max = 1.5 * cols.g_max(), h_min = 6 * coarse.dg;
  const int kh = cells;
  // Each family's best peaks (scores of different families do not compare: a ramp's votes
  // pile up wherever a ridge is flat), fewer where a peak of another family, or a
  // neighbouring cell, has nearly the same ends: those start the same fits.
  std::vector<Peak> starts;
  const std::size_t per_family = static_cast<std::size_t>(2 * std::max(o.max_arcs, 1));
  const int thin = std::max(2, coarse.nx / 32);  // "nearly the same ends": within 3 % of the axis
  for (int f = 0; f < (o.fit_models ? static_cast<int>(std::size(kFamilies)) : 1); ++f) {
    std::vector<Peak> peaks;
    hough_peaks(coarse, f, min_cols, g_floor, h_min, h_max, kh, peaks);
    std::sort(peaks.begin(), peaks.end(), [](const Peak& p, const Peak& q) { return p.score > q.score; });
    std::size_t taken = 0;
    for (const Peak& p : peaks) {
      if (taken >= per_family) break;
      bool near = false;
      for (const Peak& q : starts) near |= std::abs(p.a - q.a) <= thin && std::abs(p.b - q.b) <= thin;
      if (near) continue;
      starts.push_back(p);
      ++taken;
    }
  }

  // A fit may run off: a boundary's values lie near the data's, its width is a few
  // columns at least and its height above the floor's blobs.
  const auto plausible = [&](const BoundaryCurve& c) {
    return std::isfinite(c.v1) && std::isfinite(c.v2) && std::isfinite(c.height) &&
           c.v1 >= h.axes[0].min - 0.1 * range && c.v2 <= h.axes[0].max + 0.1 * range &&
           c.v2 - c.v1 >= o.min_width * range && c.height >= h_min;
  };
  // The ridge near a curve, a fit, and again from the fitted curve. Returns the last fit's
  // residual, or a negative number when the first fit ran off.
  const double g_top = cols.g_max();
  const auto refine = [&](BoundaryCurve& c) {
    double rms = -1;
    for (int it = 0; it < 3; ++it) {
      const double margin = 0.1 * (c.v2 - c.v1);
      const Lookup curve(c);
      const auto pts = ridge(cols, c.v1 - margin, c.v2 + margin, c, [&](double v) {
        // Beyond an end, the curve as it was at the end: a ramp (or a one-sided edge's
        // sharp side) that goes on further is seen and followed.
        const double eps = 1e-6 * (c.v2 - c.v1);
        const double pred = curve.at(std::clamp(v, c.v1 + eps, c.v2 - eps));
        if (pred < g_floor || pred > g_top) return std::pair{0.0, 0.0};
        return std::pair{std::max(g_floor, 0.5 * pred), 1.5 * pred + 2 * cols.dg};
      });
      if (pts.size() < 4) break;  // (counted with the empty columns)
      const auto [fit, r] = fit_boundary(pts, c.model, c, it > 0);
      if (!plausible(fit)) break;
      c = fit;
      rms = r;
    }
    return rms;
  };
  std::vector<std::pair<int, Arc>> found;  // (score_arc's measure, arc)
  // Each start on its own (in parallel): every model is fitted from the peak; the one
  // whose curve the histogram supports best (then: with the smaller residual) names the
  // boundary.
  std::vector<std::optional<std::pair<int, Arc>>> results(starts.size());
  tbb::parallel_for(std::size_t{0}, starts.size(), [&](std::size_t i) {
    const Peak& p = starts[i];
    BoundaryCurve start;
    start.sharp_high = kFamilies[p.family].sharp_high;
    start.v1 = coarse.edge[p.a];
    start.v2 = coarse.edge[p.b];
    start.height = (p.k + 0.5) * h_max / kh;  // the cell's centre
    double residual[3] = {std::nan(""), std::nan(""), std::nan("")};
    Arc best;
    int best_support = -1;
    for (const BoundaryModel m : {BoundaryModel::blurred_step, BoundaryModel::ramp, BoundaryModel::one_sided}) {
      if (!o.fit_models && m != BoundaryModel::blurred_step) continue;
      BoundaryCurve c = start;
      c.model = m;
      const double rms = refine(c);
      if (rms < 0) continue;
      Arc arc;
      arc.curve = c;
      const int support = score_arc(cols, g_floor, h_min, arc);
      residual[static_cast<int>(m)] = rms;
      if (best_support < 0 || arc.confidence > best.confidence + 1e-9 ||
          (std::abs(arc.confidence - best.confidence) <= 1e-9 && rms < residual[static_cast<int>(best.curve.model)])) {
        best = arc;
        best_support = support;
      }
    }
    std::copy(std::begin(residual), std::end(residual), std::begin(best.residual));
    if (best_support >= 0 && best.confidence >= o.min_confidence) results[i] = std::pair{best_support, best};
  });
  for (auto& r : results)
    if (r) found.push_back(*r);
  // The same boundary found from several peaks, or a stretch of it: the arc score_arc
  // measures best stands for it.
  std::stable_sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<Arc> out;
  for (const auto& [support, a] : found) {
    bool duplicate = false;
    for (const Arc& b : out) duplicate |= same_boundary(a.curve, b.curve);
    if (!duplicate && out.size() < static_cast<std::size_t>(std::max(o.max_arcs, 0))) out.push_back(a);
  }
  std::stable_sort(out.begin(), out.end(), [](const Arc& a, const Arc& b) { return a.confidence > b.confidence; });
  return out;
}

}  // namespace volsig::arcs
