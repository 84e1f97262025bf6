// SPDX-License-Identifier: MIT
// Section 11 of the study: volsig's mesh gradient estimators on a real simulation mesh,
// against the gradient the simulation code computed itself (docs/STUDY.md, section 11).
// The reference is an OpenFOAM case that wrote gradTx, gradTy and gradTz beside T (as
// laplacianFoam does, with the case's grad(T) scheme on the cells), read as ParaView shows it:
// the reader interpolates both T and the gradient from the cells to the points. Where the
// two agree, the point gradients a user histograms are as good as the solver's own.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "study/sections.hpp"
#include "volsig/derivatives.hpp"
#include "volsig/error.hpp"
#include "volsig/io.hpp"

namespace volsig::study::detail {

namespace {

struct Method {
  std::string name;  // the report's method column
  deriv::Gradient gradient;
  bool ring1;  // the mesh's 1-ring instead of the k nearest points
};

Dataset read_array(const std::string& path, const std::string& array) {
  io::ReadOptions o;
  o.array = array;
  return io::read(path, o);
}

const ScalarField* step_at(const Dataset& d, double time) {
  for (const ScalarField& f : d.steps)
    if (std::abs(f.time - time) <= 1e-9 * std::max(1.0, std::abs(time))) return &f;
  return nullptr;
}

}  // namespace

Section section_real_gradients(const Context& ctx) {
  Section s = make_section(11, "real_gradients", "Gradients on a real mesh, against the solver's own");
  const std::string& path = ctx.options->reference_case;
  const Dataset t = read_array(path, "T");
  const Dataset gx = read_array(path, "gradTx"), gy = read_array(path, "gradTy"),
                gz = read_array(path, "gradTz");
  if (t.structured()) throw Error(path, "study/reference_case", "expected a mesh");
  const TetMesh& mesh = t.mesh();
  std::vector<double> times;
  for (const ScalarField& f : gx.steps)
    if (step_at(t, f.time) && step_at(gy, f.time) && step_at(gz, f.time)) times.push_back(f.time);
  if (times.empty())
    throw Error(path, "gradTx", "no time holds T, gradTx, gradTy and gradTz together");

  const std::size_t k = 32;
  ctx.report("neighbourhoods", 0.0);
  const deriv::Neighbours knn = deriv::knn_neighbours(mesh.points, k);
  const deriv::Neighbours ring = deriv::ring_neighbours(mesh, 1);
  const std::vector<Method> methods{{"knn-ls", deriv::Gradient::knn_ls, false},
                                    {"knn-wls", deriv::Gradient::knn_wls, false},
                                    {"knn-wls ring1", deriv::Gradient::knn_wls, true}};
  // knn-wls-dc is left out: its weights are knn-wls's times one constant per sample,
  // which leaves a weighted least-squares solution unchanged (METHODS.md §2).

  // The last time's value × |∇f| histograms share one frame: the reference's and each
  // method's, so the arcs can be compared by eye.
  const ScalarField& last_t = *step_at(t, times.back());
  auto magnitude = [](std::span<const float> x, std::span<const float> y, std::span<const float> z) {
    std::vector<float> m(x.size());
    for (std::size_t i = 0; i < m.size(); ++i)
      m[i] = std::sqrt(x[i] * x[i] + y[i] * y[i] + z[i] * z[i]);
    return m;
  };
  const std::vector<float> ref_last = magnitude(step_at(gx, times.back())->values,
                                                step_at(gy, times.back())->values,
                                                step_at(gz, times.back())->values);
  double ymax = 0;
  for (float g : ref_last) ymax = std::max(ymax, static_cast<double>(g));
  ymax *= 1.25;
  // A few thousand points fill a coarse frame only: at most 128 bins a side.
  const int bins = std::min(ctx.bins, 128);
  const double xmin = last_t.stats.min, xmax = last_t.stats.max;

  std::size_t done = 0;
  for (const Method& m : methods) {
    ctx.report(m.name, static_cast<double>(done++) / static_cast<double>(methods.size()));
    GradientMetrics pooled;
    std::vector<double> relative;  // |g_r − g_a| / |g_a|
    std::vector<float> last_mag;
    for (const double time : times) {
      const deriv::Derivatives d = deriv::mesh_derivatives(
          mesh, step_at(t, time)->values, m.ring1 ? ring : knn, {m.gradient, deriv::SecondDerivative::none});
      const auto& ax = step_at(gx, time)->values;
      const auto& ay = step_at(gy, time)->values;
      const auto& az = step_at(gz, time)->values;
      GradientMetrics g = gradient_metrics(ax, ay, az, d.gx, d.gy, d.gz);
      for (std::size_t i = 0; i < g.ldv.size(); ++i) {
        const double a = std::sqrt(double(ax[i]) * ax[i] + double(ay[i]) * ay[i] + double(az[i]) * az[i]);
        if (a > 0 && std::isfinite(g.ldv[i])) relative.push_back(g.ldv[i] / a);
      }
      pooled.dm.insert(pooled.dm.end(), g.dm.begin(), g.dm.end());
      pooled.rm.insert(pooled.rm.end(), g.rm.begin(), g.rm.end());
      pooled.ldv.insert(pooled.ldv.end(), g.ldv.begin(), g.ldv.end());
      pooled.dp.insert(pooled.dp.end(), g.dp.begin(), g.dp.end());
      if (time == times.back()) last_mag = d.gradmag;
    }
    MethodMetrics mm;
    mm.method = m.name;
    mm.data_kind = "openfoam";
    mm.samples = pooled.ldv.size();
    auto finite_summary = [](const std::vector<double>& v) {
      std::vector<double> kept;
      for (double x : v)
        if (std::isfinite(x)) kept.push_back(x);
      return summarize(kept, v.size() - kept.size());
    };
    mm.dm = finite_summary(pooled.dm);
    mm.rm = finite_summary(pooled.rm);
    mm.ldv = finite_summary(pooled.ldv);
    mm.dp = finite_summary(pooled.dp);
    s.metrics.push_back(mm);
    const Summary rel = summarize(relative);
    std::string key = m.name;  // JSON keys and file names without spaces
    std::replace(key.begin(), key.end(), ' ', '_');
    s.values.push_back({"median_relative_ldv_" + key, "median |Δ∇T| / |∇T_OpenFOAM|, " + m.name, rel.median});
    s.values.push_back({"median_dp_" + key, "median cosine to OpenFOAM's gradient, " + m.name, mm.dp.median});

    Figure f = make_figure("s11_" + key, "T × |∇T|, " + m.name);
    f.caption = m.name + " at t = " + std::to_string(times.back()).substr(0, 4) +
                ", in the reference's frame.";
    f.histogram = histogram2(last_t.values, last_mag, bins, xmin, xmax, Quantity::gradmag, 0, ymax);
    s.figures.push_back(std::move(f));
  }
  Figure ref = make_figure("s11_openfoam", "T × |∇T|, OpenFOAM's own gradient");
  ref.caption = "OpenFOAM's cell gradient interpolated to the points by the reader.";
  ref.histogram = histogram2(last_t.values, ref_last, bins, xmin, xmax, Quantity::gradmag, 0, ymax);
  s.figures.insert(s.figures.begin(), std::move(ref));

  std::string best;
  double best_rel = 1e300;
  for (const Value& v : s.values)
    if (v.key.rfind("median_relative_ldv_", 0) == 0 && v.value < best_rel) {
      best_rel = v.value;
      best = v.key.substr(20);
      std::replace(best.begin(), best.end(), '_', ' ');
    }
  s.values.push_back({"points", "mesh points", static_cast<double>(mesh.points.size())});
  s.values.push_back({"times", "times compared", static_cast<double>(times.size())});
  char line[160];
  std::snprintf(line, sizeof line, "%.1f %%", 100 * best_rel);
  s.text = "T of " + path + " (" + std::to_string(mesh.points.size()) + " points, " +
           std::to_string(mesh.tets.size()) + " tets) at " + std::to_string(times.size()) +
           " times, against the solver's own gradient of T (gradTx, gradTy, gradTz) as the "
           "OpenFOAM reader interpolates it to the points; volsig's estimators with k = 32 "
           "(and the 1-ring). Closest: " + best + ", median relative difference " + line + ".";
  return s;
}

}  // namespace volsig::study::detail
