// SPDX-License-Identifier: MIT
// Section 7 of the study: the metrics table of sections 5–6 (METHODS.md §10), the
// distribution of each metric per method, and difference histograms between methods.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "study/sections.hpp"

namespace volsig::study::detail {

namespace {

std::vector<float> finite_floats(const std::vector<double>& v) {
  std::vector<float> out;
  out.reserve(v.size());
  for (double x : v)
    if (std::isfinite(x)) out.push_back(static_cast<float>(x));
  return out;
}

// The distribution of a metric (or of a difference): the axis holds its values, the
// figure's title says what they are.
hist::Histogram hist1(std::span<const float> v, double lo, double hi) {
  if (!(hi > lo)) hi = lo + 1;
  return hist::histogram({hist::Axis{Quantity::value, 128, lo, hi}}, {v});
}

// (|∇f| a − |∇f| b) per sample, over the samples both methods were measured on.
void add_difference(Section& s, const std::vector<MethodSamples>& samples, const std::string& a,
                    const std::string& b, const std::string& kind) {
  const auto fa = std::find_if(samples.begin(), samples.end(),
                               [&](const MethodSamples& m) { return m.method == a; });
  const auto fb = std::find_if(samples.begin(), samples.end(),
                               [&](const MethodSamples& m) { return m.method == b; });
  if (fa == samples.end() || fb == samples.end() || fa->gradmag.size() != fb->gradmag.size())
    return;
  std::vector<float> d(fa->gradmag.size());
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = fa->gradmag[i] - fb->gradmag[i];
  Figure f = make_figure("s7_" + kind + "_" + a + "_minus_" + b, "|∇f| " + a + " − |∇f| " + b);
  f.histogram = hist::histogram({hist::make_axis(Quantity::value, 128, {}, d)}, {d});
  f.caption = "Per-sample difference of the two magnitudes on the " + kind + " (" +
              std::to_string(d.size()) + " samples).";
  s.figures.push_back(std::move(f));
}

}  // namespace

Section section_metrics(const Context& ctx, const Reconstruction& grid,
                        const Reconstruction& mesh) {
  Section s = make_section(7, "metrics", "Reconstruction metrics");
  std::vector<const MethodSamples*> all;
  for (const auto* r : {&grid, &mesh}) {
    s.metrics.insert(s.metrics.end(), r->metrics.begin(), r->metrics.end());
    for (const MethodSamples& m : r->samples) all.push_back(&m);
  }
  if (ctx.data) {
    s.text = "No analytic solution for " + ctx.data->source +
             ": instead of DM/RM/LDV/DP, the "
             "histogram-quality measures of sections 5–6 per method, and the difference "
             "histograms between methods.";
    for (const auto* r : {&grid, &mesh})
      for (const Value& v : r->section.values)
        if (v.key.rfind("nonempty_bins_", 0) == 0 || v.key.rfind("detected_gap_fraction_", 0) == 0)
          s.values.push_back(v);
  } else {
    s.text =
        "DM = ||g_r| − |g_a||, RM = |g_a|/|g_r|, LDV = |g_a − g_r|, DP = ĝ_a·ĝ_r "
        "(METHODS.md §10) over the shell samples of sections 5 and 6: min, max, mean, "
        "median and 99th percentile; RM and DP exclude samples with a zero magnitude.";
    for (const MethodMetrics& m : s.metrics) {
      s.values.push_back({"excluded_" + m.method, "samples excluded from RM/DP, " + m.method,
                          static_cast<double>(m.dp.excluded)});
      s.values.push_back({"median_dm_" + m.method, "median DM, " + m.method, m.dm.median});
      s.values.push_back({"median_dp_" + m.method, "median DP, " + m.method, m.dp.median});
    }
    // One common range per metric (the largest 99th percentile over the methods), so the
    // per-method distributions can be compared at a glance; DP is always [−1, 1].
    double top_dm = 0, top_rm = 0, top_ldv = 0;
    for (const MethodMetrics& m : s.metrics) {
      top_dm = std::max(top_dm, m.dm.p99);
      top_rm = std::max(top_rm, m.rm.p99);
      top_ldv = std::max(top_ldv, m.ldv.p99);
    }
    for (const MethodSamples* m : all) {
      const struct {
        const char* id;
        const char* label;
        const std::vector<double>* v;
        double lo, hi;
      } ms[] = {{"dm", "DM", &m->dm, 0, top_dm},
                {"rm", "RM", &m->rm, 0, top_rm},
                {"ldv", "LDV", &m->ldv, 0, top_ldv},
                {"dp", "DP", &m->dp, -1, 1}};
      for (const auto& x : ms) {
        const std::vector<float> v = finite_floats(*x.v);
        Figure f =
            make_figure("s7_" + m->method + "_" + x.id, std::string(x.label) + ", " + m->method);
        f.histogram = hist1(v, x.lo, x.hi);
        f.caption = std::string(x.label) + " per sample (" + m->data_kind + ", " +
                    std::to_string(v.size()) + " samples where defined).";
        s.figures.push_back(std::move(f));
      }
    }
  }
  add_difference(s, grid.samples, "prewitt", "ls6", "grid");
  add_difference(s, mesh.samples, "knn-ls", "knn-wls", "mesh");
  return s;
}

}  // namespace volsig::study::detail
