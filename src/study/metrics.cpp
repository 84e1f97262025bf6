// SPDX-License-Identifier: MIT
// Building blocks of the study (METHODS.md §9 gap fraction, §10 reconstruction metrics)
// and the small histogram helpers the sections share.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "study/sections.hpp"
#include "volsig/error.hpp"
#include "volsig/study.hpp"

namespace volsig::study {

double gap_fraction(const hist::Histogram& h, const std::function<double(double)>& curve) {
  if (h.axes.size() < 2) throw Error("", "histogram", "gap fraction needs a 2D histogram");
  const hist::Axis& ax = h.axes[0];
  const hist::Axis& ay = h.axes[1];
  const int nx = ax.bins, ny = ay.bins;
  std::vector<std::uint8_t> on_curve(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny),
                                     0);
  // METHODS.md §9: the bins the curve passes through. 16 sub-samples per x bin plus its
  // two edges; between consecutive samples of the SAME x bin every y bin in between is
  // crossed too (the curve is continuous), which keeps the steep feet of the arc
  // contiguous. Samples are never joined across x bins, so no bin is attributed to the
  // wrong column.
  constexpr int kSub = 16;
  const double w = (ax.max - ax.min) / nx;
  for (int bx = 0; bx < nx; ++bx) {
    int prev = -1;
    for (int s = 0; s <= kSub + 1; ++s) {
      double frac = s == 0 ? 1e-9 : s == kSub + 1 ? 1.0 - 1e-9 : (s - 0.5) / kSub;
      const double x = ax.min + (bx + frac) * w;
      const double y = curve(x);
      const int by = std::isfinite(y) ? ay.bin(y) : -1;
      if (by < 0) {
        prev = -1;  // outside the y range: not part of the curve, and no joining across
        continue;
      }
      const int lo = prev < 0 ? by : std::min(prev, by);
      const int hi = prev < 0 ? by : std::max(prev, by);
      for (int yb = lo; yb <= hi; ++yb)
        on_curve[static_cast<std::size_t>(bx) +
                 static_cast<std::size_t>(nx) * static_cast<std::size_t>(yb)] = 1;
      prev = by;
    }
  }
  std::uint64_t total = 0, empty = 0;
  for (int yb = 0; yb < ny; ++yb)
    for (int bx = 0; bx < nx; ++bx) {
      if (!on_curve[static_cast<std::size_t>(bx) +
                    static_cast<std::size_t>(nx) * static_cast<std::size_t>(yb)])
        continue;
      ++total;
      if (h.at(bx, yb) == 0) ++empty;
    }
  return total == 0 ? 0.0 : static_cast<double>(empty) / static_cast<double>(total);
}

double detected_arc_gap_fraction(const hist::Histogram& h, int skip_rows) {
  if (h.axes.size() < 2) throw Error("", "histogram", "gap fraction needs a 2D histogram");
  const int nx = h.axes[0].bins, ny = h.axes[1].bins;
  std::vector<std::uint8_t> filled(static_cast<std::size_t>(nx), 0);
  for (int bx = 0; bx < nx; ++bx)
    for (int by = std::max(0, skip_rows); by < ny; ++by)
      if (h.at(bx, by) != 0) {
        filled[static_cast<std::size_t>(bx)] = 1;
        break;
      }
  const auto first = std::find(filled.begin(), filled.end(), 1);
  if (first == filled.end()) return 0.0;
  const auto last = std::find(filled.rbegin(), filled.rend(), 1).base();  // one past
  const auto span = static_cast<double>(last - first);
  const auto empty = static_cast<double>(std::count(first, last, 0));
  return empty / span;
}

namespace {
// numpy.percentile's default "linear" rule on sorted data: position q·(n − 1).
double percentile_sorted(const std::vector<double>& v, double q) {
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  const double frac = pos - static_cast<double>(lo);
  return v[lo] + (v[hi] - v[lo]) * frac;
}
}  // namespace

Summary summarize(std::span<const double> values, std::uint64_t excluded) {
  std::vector<double> v;
  v.reserve(values.size());
  for (double x : values)
    if (std::isfinite(x)) v.push_back(x);
  Summary s;
  // A NaN marks a sample where the metric is undefined (METHODS.md §10): excluded.
  s.excluded = excluded + (values.size() - v.size());
  s.count = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  s.median = percentile_sorted(v, 0.5);
  s.p99 = percentile_sorted(v, 0.99);
  return s;
}

GradientMetrics gradient_metrics(std::span<const float> ax, std::span<const float> ay,
                                 std::span<const float> az, std::span<const float> rx,
                                 std::span<const float> ry, std::span<const float> rz) {
  const std::size_t n = ax.size();
  if (ay.size() != n || az.size() != n || rx.size() != n || ry.size() != n || rz.size() != n)
    throw Error("", "gradient", "gradient_metrics: arrays differ in length");
  GradientMetrics m;
  m.dm.resize(n);
  m.rm.resize(n);
  m.ldv.resize(n);
  m.dp.resize(n);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < n; ++i) {
    const double a0 = ax[i], a1 = ay[i], a2 = az[i];
    const double r0 = rx[i], r1 = ry[i], r2 = rz[i];
    const double ma = std::sqrt(a0 * a0 + a1 * a1 + a2 * a2);
    const double mr = std::sqrt(r0 * r0 + r1 * r1 + r2 * r2);
    const double d0 = a0 - r0, d1 = a1 - r1, d2 = a2 - r2;
    m.dm[i] = std::abs(mr - ma);
    m.ldv[i] = std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
    // METHODS.md §10: RM and DP need both magnitudes non-zero.
    if (ma > 0 && mr > 0) {
      m.rm[i] = ma / mr;
      m.dp[i] = std::clamp((a0 * r0 + a1 * r1 + a2 * r2) / (ma * mr), -1.0, 1.0);
    } else {
      m.rm[i] = nan;
      m.dp[i] = nan;
    }
  }
  return m;
}

namespace detail {

double max_gradmag(double width) { return 12.0 / width * std::numbers::inv_sqrtpi; }

double max_d2(double width) {
  const double k = 12.0 / width;
  return k * k * std::numbers::sqrt2 * std::exp(-0.5) * std::numbers::inv_sqrtpi;
}

double d2_at_value(const synth::BlurredSphere& sphere, double f) {
  const double g = sphere.gradient_magnitude_at_value(f);
  if (!(g > 0)) return 0.0;
  // f' = (12/b) e^{−t²}/√π  ⇒  t² = −ln(f'·b·√π/12); t < 0 inside (f < 1/2).
  const double t2 = std::max(0.0, -std::log(g / max_gradmag(sphere.width)));
  const double t = f < 0.5 ? -std::sqrt(t2) : std::sqrt(t2);
  const double r = sphere.radius + sphere.width * t / 12.0;
  const Vec3 p{sphere.centre[0] + r, sphere.centre[1], sphere.centre[2]};
  return sphere.second_derivative(p);
}

hist::Histogram histogram2(std::span<const float> x, std::span<const float> y, int bins,
                           double xmin, double xmax, Quantity y_quantity, double ymin,
                           double ymax, std::span<const std::uint8_t> excluded) {
  std::vector<hist::Axis> axes(2);
  axes[0] = hist::Axis{Quantity::value, bins, xmin, xmax};
  axes[1] = hist::Axis{y_quantity, bins, ymin, ymax};
  return hist::histogram(axes, {x, y}, excluded);
}

std::uint64_t nonempty_bins(const hist::Histogram& h) {
  return static_cast<std::uint64_t>(
      std::count_if(h.counts.begin(), h.counts.end(), [](std::uint64_t c) { return c != 0; }));
}

}  // namespace detail
}  // namespace volsig::study
