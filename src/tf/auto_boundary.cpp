// SPDX-License-Identifier: MIT
// The semi-automatic boundary TF of Kindlmann & Durkin (1998), METHODS.md §7. From the
// histogram volume H(v, g, h) over value × |∇f| × f'': per value bin the means
// g(v) = Σ g·H / Σ H and h(v) = Σ h·H / Σ H (bin centres), σ = g_max / (√e · |h|_max)
// and the position p(v) = −σ² h(v) / g(v) (2D: p(v, g) = −σ² h(v) / g). For a boundary
// blurred by a Gaussian of standard deviation s, σ = s and p is the signed distance to
// the boundary along ∇f, so an emphasis b(p/σ) around 0 makes the boundary opaque.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "volsig/error.hpp"
#include "volsig/tf/auto_boundary.hpp"
#include "volsig/tf/presets.hpp"

namespace volsig::tf {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// (decision) p(v) is left undefined (so the TF is transparent there) where the bin's mean
// |∇f| is below min_gradient·g_max (default kDefaultMinGradient = 20 %): in flat regions
// both g and h are ≈ 0 and their ratio is noise, which would otherwise make the material
// interiors (v ≈ min, max) look like boundaries, above all in 2D, where
// p(v, g) = −σ² h(v)/g is then ≈ 0 for every g.

void check_volume(const hist::Histogram& v) {
  static constexpr Quantity kAxes[3] = {Quantity::value, Quantity::gradmag, Quantity::d2};
  std::string got;
  for (const hist::Axis& a : v.axes)
    got += (got.empty() ? "" : " × ") + std::string(quantity_name(a.quantity));
  bool ok = v.axes.size() == 3;
  for (std::size_t i = 0; ok && i < 3; ++i) ok = v.axes[i].quantity == kAxes[i] && v.axes[i].bins > 0;
  if (!ok)
    throw Error("", "histogram",
                "the boundary TF needs the histogram volume value × gradmag × d2, got " +
                    (got.empty() ? std::string("no axes") : got));
  const std::size_t n = static_cast<std::size_t>(v.axes[0].bins) *
                        static_cast<std::size_t>(v.axes[1].bins) *
                        static_cast<std::size_t>(v.axes[2].bins);
  if (v.counts.size() != n) throw Error("", "histogram", "the counts do not match the axes");
}

}  // namespace

stats::HistogramRequest histogram_volume_request(int bins_value, int bins_gradmag, int bins_d2,
                                                 const stats::HistogramRequest& base) {
  stats::HistogramRequest r = base;
  r.x = Quantity::value;
  r.y = Quantity::gradmag;
  r.z = Quantity::d2;
  r.bins_x = bins_value;
  r.bins_y = bins_gradmag;
  r.bins_z = bins_d2;
  r.range_x = r.range_y = {};
  r.range_z = {.kind = hist::RangeSpec::Kind::percentile, .a = 0.5, .b = 99.5};
  return r;
}

BoundaryAnalysis analyse_boundaries(const hist::Histogram& volume, double min_gradient) {
  if (!(min_gradient >= 0 && min_gradient < 1))
    throw Error("", "tf/auto/min_gradient", "expected a fraction of g_max in [0, 1)");
  check_volume(volume);
  const hist::Axis &av = volume.axes[0], &ag = volume.axes[1], &ah = volume.axes[2];
  const int nv = av.bins, ng = ag.bins, nh = ah.bins;
  BoundaryAnalysis out;
  out.value.resize(nv);
  out.g.assign(nv, kNaN);
  out.h.assign(nv, kNaN);
  out.p.assign(nv, kNaN);
  out.count.assign(nv, 0);
  std::vector<double> sum_g(nv, 0.0), sum_h(nv, 0.0);
  for (int k = 0; k < nh; ++k)
    for (int j = 0; j < ng; ++j)
      for (int i = 0; i < nv; ++i) {
        const std::uint64_t c = volume.counts[i + std::size_t(nv) * (j + std::size_t(ng) * k)];
        if (c == 0) continue;
        out.count[i] += c;
        sum_g[i] += double(c) * ag.centre(j);
        sum_h[i] += double(c) * ah.centre(k);
      }
  bool any = false;
  for (int i = 0; i < nv; ++i) {
    out.value[i] = av.centre(i);
    if (out.count[i] == 0) continue;
    any = true;
    out.g[i] = sum_g[i] / double(out.count[i]);
    out.h[i] = sum_h[i] / double(out.count[i]);
    out.g_max = std::max(out.g_max, out.g[i]);
    out.h_max = std::max(out.h_max, std::abs(out.h[i]));
  }
  if (!any) throw Error("", "histogram", "the histogram volume holds no sample");
  if (!(out.g_max > 0 && out.h_max > 0))
    throw Error("", "histogram",
                "|∇f| or f'' is 0 in every value bin: the data has no boundary to find");
  out.sigma = out.g_max / (std::sqrt(std::exp(1.0)) * out.h_max);
  const double s2 = out.sigma * out.sigma;
  for (int i = 0; i < nv; ++i)
    if (out.count[i] > 0 && out.g[i] >= min_gradient * out.g_max)
      out.p[i] = -s2 * out.h[i] / out.g[i];
  return out;
}

Document automatic_boundary_tf(const hist::Histogram& volume, const Emphasis& emphasis, int dims,
                               const std::string& colour_preset, double min_gradient) {
  if (dims != 1 && dims != 2) throw Error("", "dims", "expected 1 or 2, got " + std::to_string(dims));
  const BoundaryAnalysis b = analyse_boundaries(volume, min_gradient);
  const hist::Axis &av = volume.axes[0], &ag = volume.axes[1];
  const SpaceAxis value_axis{.quantity = Quantity::value, .min = av.min, .max = av.max, .bins = av.bins};
  const SpaceAxis grad_axis{.quantity = Quantity::gradmag, .min = ag.min, .max = ag.max, .bins = ag.bins};

  // Colour from the preset, opacity from b(p(v)/σ) at every value bin centre.
  Curve1D scratch;
  apply_preset(scratch, colour_preset, av.min, av.max);
  Curve1D curve;
  curve.colour = scratch.colour;
  // Empty value bins get no point: the curve interpolates across them. (Integer data
  // histogrammed finer than its steps, or a coarse grid, leaves many bins empty; an α of 0
  // there would comb the TF into spikes.)
  for (int i = 0; i < av.bins; ++i) {
    if (b.count[i] == 0) continue;
    const double a = std::isnan(b.p[i]) ? 0.0 : std::clamp(emphasis(b.p[i] / b.sigma), 0.0, 1.0);
    curve.opacity.push_back({.x = b.value[i], .a = static_cast<float>(a)});
  }
  // h(v) and "p defined" across empty value bins for 2D, from the nearest non-empty bins
  // on either side (h linearly; undefined if either side is).
  std::vector<double> h_fill(b.h.size(), kNaN);
  {
    int prev = -1;
    for (int i = 0; i < av.bins; ++i) {
      if (b.count[i] == 0) continue;
      h_fill[i] = std::isnan(b.p[i]) ? kNaN : b.h[i];
      if (prev >= 0)
        for (int k = prev + 1; k < i; ++k) {
          const double w = double(k - prev) / double(i - prev);
          h_fill[k] = (1 - w) * h_fill[prev] + w * h_fill[i];  // NaN if either is
        }
      prev = i;
    }
  }

  // 2D: p(v, g) = −σ² h(v) / g at the bin centres (x = value fastest), the curve's colour;
  // undefined in the value bins where p(v) is.
  SampledTF sampled;
  sampled.values.reserve(static_cast<std::size_t>(av.bins) * static_cast<std::size_t>(ag.bins));
  const double s2 = b.sigma * b.sigma;
  for (int j = 0; j < ag.bins; ++j) {
    const double g = ag.centre(j);
    for (int i = 0; i < av.bins; ++i) {
      Rgba c = curve.at(b.value[i]);
      const double p = std::isnan(h_fill[i]) || g == 0 || g < min_gradient * b.g_max
                           ? kNaN
                           : -s2 * h_fill[i] / g;
      c.a = static_cast<float>(std::clamp(emphasis(p / b.sigma), 0.0, 1.0));
      sampled.values.push_back(c);
    }
  }

  Document doc;
  doc.name = "automatic boundary TF (Kindlmann–Durkin)";
  doc.spaces = {Space{.id = "value", .axes = {value_axis}},
                Space{.id = "value-gradmag", .axes = {value_axis, grad_axis}}};
  doc.tfs.push_back({.id = "boundary", .space = "value", .name = "boundary opacity b(p(v)/σ)",
                     .body = std::move(curve)});
  doc.tfs.push_back({.id = "boundary-2d", .space = "value-gradmag",
                     .name = "boundary opacity b(p(v, |∇f|)/σ)", .body = std::move(sampled)});
  doc.output = dims == 1 ? "boundary" : "boundary-2d";
  return doc;
}

}  // namespace volsig::tf
