// SPDX-License-Identifier: MIT
// Section 10 of the study: sentences generated from the measured numbers of the other
// sections. Every sentence quotes the numbers it rests on, so the report's text can never
// drift from its tables.
#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "study/sections.hpp"

namespace volsig::study::detail {

namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::optional<double> find_value(const std::vector<Section>& sections, int number,
                                 const std::string& key) {
  for (const Section& s : sections)
    if (s.number == number)
      for (const Value& v : s.values)
        if (v.key == key) return v.value;
  return std::nullopt;
}

std::string kind_phrase(const std::string& kind) {
  return kind == "grid" ? "On the grid" : "On the mesh";
}

// Best method by a median (lowest or highest), with every method's median quoted.
std::string best_by(const std::vector<const MethodMetrics*>& ms, bool lowest, const char* metric,
                    double (*get)(const MethodMetrics&), const std::string& what) {
  const MethodMetrics* best = ms.front();
  for (const MethodMetrics* m : ms)
    if (lowest ? get(*m) < get(*best) : get(*m) > get(*best)) best = m;
  // Methods that tie exactly (WLS 1/d and d_c/d give the same solution whenever d_c is
  // constant over a neighbourhood) are named together.
  std::string name = best->method, others;
  for (const MethodMetrics* m : ms) {
    if (m == best) continue;
    if (get(*m) == get(*best))
      name += " and " + m->method;
    else
      others += (others.empty() ? "" : ", ") + m->method + " " + num(get(*m));
  }
  return kind_phrase(best->data_kind) + ", " + name + " approximate" +
         (name == best->method ? "s" : "") + " the " + what + " best: median " + metric + " " +
         num(get(*best)) + " (" + (lowest ? "lowest" : "highest") +
         (others.empty() ? std::string() : "; " + others) + ").";
}

std::optional<double> d2_median(const MethodMetrics& m, const std::string& name) {
  for (const auto& [n, s] : m.d2_error)
    if (n == name && s.count > 0) return s.median;
  return std::nullopt;
}

}  // namespace

std::vector<std::string> conclusions(const std::vector<Section>& sections,
                                     const std::vector<MethodMetrics>& metrics, bool data_mode) {
  std::vector<std::string> out;
  for (const std::string kind : {"grid", "mesh"}) {
    std::vector<const MethodMetrics*> ms;
    for (const MethodMetrics& m : metrics)
      if (m.data_kind == kind && m.dm.count > 0) ms.push_back(&m);
    if (ms.empty()) continue;
    out.push_back(best_by(
        ms, true, "DM", [](const MethodMetrics& m) { return m.dm.median; }, "magnitude"));
    out.push_back(best_by(
        ms, false, "DP", [](const MethodMetrics& m) { return m.dp.median; }, "direction"));
    // f'': the Hessian path against the twice-applied estimator, per gradient method.
    int wins = 0, pairs = 0;
    std::string detail;
    for (const MethodMetrics* m : ms) {
      const auto h = d2_median(*m, "hessian"), t = d2_median(*m, "twice");
      if (!h || !t) continue;
      ++pairs;
      if (*h < *t) ++wins;
      detail +=
          (detail.empty() ? "" : "; ") + m->method + ": hessian " + num(*h) + ", twice " + num(*t);
    }
    if (pairs > 0)
      out.push_back(kind_phrase(kind) + ", the Hessian path " +
                    (wins * 2 > pairs ? "beats"
                     : wins == 0      ? "does not beat"
                                      : "only partly beats") +
                    " the twice-applied estimator for f'' (median |f''_r − f''_a| lower for " +
                    std::to_string(wins) + " of " + std::to_string(pairs) +
                    " gradient methods: " + detail + ").");
  }
  const auto mc1 = find_value(sections, 1, "gap_fraction_mc_1e5");
  const auto mc4 = find_value(sections, 1, "gap_fraction_mc_4e5");
  if (mc1 && mc4)
    out.push_back(std::string("With Monte Carlo sampling the gap fraction ") +
                  (*mc4 < *mc1 ? "falls" : "does not fall") + " from " + num(*mc1) +
                  " at 10⁵ samples to " + num(*mc4) + " at 4·10⁵.");
  const auto g128 = find_value(sections, 2, "gap_fraction_grid128");
  const auto g512 = find_value(sections, 2, "gap_fraction_grid512");
  if (g128 && g512)
    out.push_back("10⁵ random nodes of the 128³ grid leave a gap fraction of " + num(*g128) +
                  ", of the 512³ grid " + num(*g512) + ".");
  const auto reg = find_value(sections, 3, "gap_fraction_regular");
  const auto hom = find_value(sections, 3, "gap_fraction_homogeneous");
  const auto bnd = find_value(sections, 3, "gap_fraction_boundary");
  if (reg && hom && bnd) {
    const double best = std::min({*reg, *hom, *bnd});
    const char* name = best == *bnd   ? "boundary-refined"
                       : best == *reg ? "regular"
                                      : "homogeneous-refined";
    out.push_back(std::string("Of the unstructured distributions at ≈10⁵ points, the ") + name +
                  " one leaves the fewest gaps (gap fraction regular " + num(*reg) +
                  ", homogeneous-refined " + num(*hom) + ", boundary-refined " + num(*bnd) + ").");
  }
  if (data_mode) {
    for (const Section& s : sections) {
      if (s.number != 5 && s.number != 6) continue;
      const std::string prefix = "detected_gap_fraction_";
      std::optional<double> best;
      for (const Value& v : s.values)
        if (v.key.rfind(prefix, 0) == 0 && (!best || v.value < *best)) best = v.value;
      if (!best) continue;
      std::string names, others;
      for (const Value& v : s.values) {
        if (v.key.rfind(prefix, 0) != 0) continue;
        const std::string m = v.key.substr(prefix.size());
        if (v.value == *best)
          names += (names.empty() ? "" : ", ") + m;
        else
          others += (others.empty() ? "" : ", ") + m + " " + num(v.value);
      }
      out.push_back("Without an analytic solution, the most complete arc on the " +
                    std::string(s.number == 5 ? "grid" : "mesh") + " comes from " + names +
                    " (gap fraction along the detected arc " + num(*best) +
                    (others.empty() ? std::string() : "; " + others) + ").");
    }
  }
  for (const std::string set : {"regular", "boundary"}) {
    std::string wtext;
    for (const std::string w : {"0.05", "0.09375", "0.2"})
      if (const auto g = find_value(sections, 4, "gap_fraction_w" + w + "_" + set))
        wtext += (wtext.empty() ? "" : ", ") + ("b = " + w + ": " + num(*g));
    if (!wtext.empty())
      out.push_back("Across boundary widths, the " + set + " distribution's gap fraction is " +
                    wtext + ".");
  }
  // Smoothing (section 8): the detected-arc gap fraction at every level, per subject.
  for (const std::string subject : {"sphere_grid", "sphere_mesh", "real", "data"}) {
    std::string levels;
    for (const int l : {0, 1, 3, 5, 9})
      if (const auto g = find_value(sections, 8,
                                    "detected_gap_fraction_" + subject + "_L" + std::to_string(l)))
        levels += (levels.empty() ? "" : ", ") + ("level " + std::to_string(l) + ": " + num(*g));
    if (levels.empty()) continue;
    const std::string label = subject == "sphere_grid"   ? "the sphere grid"
                              : subject == "sphere_mesh" ? "the sphere mesh"
                                                         : "the real dataset";
    out.push_back("Under smoothing, the gap fraction along the detected arc of " + label +
                  " goes " + levels + ".");
  }
  const auto dropped = find_value(sections, 9, "dropped_sphere_outliers");
  if (dropped)
    out.push_back("The outlier filter drops " + num(*dropped) +
                  " samples of the sphere mesh "
                  "with 20 badly connected vertices.");
  return out;
}

}  // namespace volsig::study::detail
