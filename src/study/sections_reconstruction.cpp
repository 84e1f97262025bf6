// SPDX-License-Identifier: MIT
// Sections 5–6 of the study: derivative reconstruction on the sphere grid and on the
// boundary-refined point set (METHODS.md §2), measured against the analytic derivatives
// with the metrics of METHODS.md §10. In --data mode the same estimators run on the
// user's dataset and the metrics are replaced by histogram-quality measures.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "study/sections.hpp"
#include "volsig/derivatives.hpp"
#include "volsig/error.hpp"

namespace volsig::study::detail {

namespace {

using deriv::Gradient;
using deriv::SecondDerivative;

struct Ranges {
  double vmin = 0, vmax = 1, gmax = 1, dmax = 1;
};

// The shared outputs of one gradient method: histograms, metrics and per-sample data.
struct Builder {
  const Context& ctx;
  Reconstruction& r;
  Ranges ranges;
  std::string prefix;  // "s5" / "s6"
  std::string kind;    // "grid" / "mesh"
  std::span<const float> values;
  const synth::BlurredSphere* sphere = nullptr;  // null in --data mode
  std::vector<std::size_t> shell;                // metric samples (sphere mode)
  std::vector<float> ax, ay, az, ad2;            // analytic over the shell

  void gradient(const std::string& method, const deriv::Derivatives& d) {
    Figure f = make_figure(prefix + "_" + method + "_gradmag", method + ": value × |∇f|");
    f.histogram = histogram2(values, d.gradmag, ctx.bins, ranges.vmin, ranges.vmax,
                             Quantity::gradmag, 0, ranges.gmax);
    const double detected = detected_arc_gap_fraction(f.histogram, std::max(1, ctx.bins / 64));
    const auto nonempty = static_cast<double>(nonempty_bins(f.histogram));
    r.section.values.push_back({"nonempty_bins_" + method, "non-empty bins, " + method, nonempty});
    r.section.values.push_back({"detected_gap_fraction_" + method,
                                "gap fraction along the detected arc, " + method, detected});
    f.caption = method + " on the " + kind + "; " + std::to_string(f.histogram.out_of_range) +
                " samples outside the |∇f| range.";
    if (sphere) {
      const double gap = gap_fraction(
          f.histogram, [&](double v) { return sphere->gradient_magnitude_at_value(v); });
      r.section.values.push_back(
          {"gap_fraction_" + method, "gap fraction against the analytic arc, " + method, gap});
      MethodSamples ms{method, kind, {}, {}, {}, {}, {}};
      std::vector<float> rx, ry, rz;
      for (std::size_t i : shell) {
        rx.push_back(d.gx[i]);
        ry.push_back(d.gy[i]);
        rz.push_back(d.gz[i]);
        ms.gradmag.push_back(d.gradmag[i]);
      }
      GradientMetrics gm = gradient_metrics(ax, ay, az, rx, ry, rz);
      MethodMetrics mm;
      mm.method = method;
      mm.data_kind = kind;
      mm.samples = shell.size();
      mm.dm = summarize(gm.dm);
      mm.rm = summarize(gm.rm);
      mm.ldv = summarize(gm.ldv);
      mm.dp = summarize(gm.dp);
      ms.dm = std::move(gm.dm);
      ms.rm = std::move(gm.rm);
      ms.ldv = std::move(gm.ldv);
      ms.dp = std::move(gm.dp);
      r.metrics.push_back(std::move(mm));
      r.samples.push_back(std::move(ms));
    } else {
      r.samples.push_back({method, kind, {}, {}, {}, {}, {d.gradmag.begin(), d.gradmag.end()}});
    }
    r.section.figures.push_back(std::move(f));
  }

  void second(const std::string& method, const std::string& d2name, std::span<const float> d2) {
    Figure f = make_figure(prefix + "_" + method + "_" + d2name + "_d2",
                           method + " / " + d2name + ": value × f''");
    f.histogram =
        histogram2(values, d2, ctx.bins, ranges.vmin, ranges.vmax, Quantity::d2, -ranges.dmax,
                   ranges.dmax);
    f.caption = "f'' by " + d2name + " (gradient " + method + ") on the " + kind + ".";
    r.section.figures.push_back(std::move(f));
    if (!sphere) return;
    std::vector<double> err;
    err.reserve(shell.size());
    for (std::size_t k = 0; k < shell.size(); ++k)
      err.push_back(std::abs(static_cast<double>(d2[shell[k]]) - ad2[k]));
    auto it = std::find_if(r.metrics.begin(), r.metrics.end(),
                           [&](const MethodMetrics& m) { return m.method == method; });
    if (it != r.metrics.end()) it->d2_error.emplace_back(d2name, summarize(err));
  }
};

// The metric samples: the visible arc, i.e. the samples of the transition shell
// |r − R| < b/2 (METHODS.md §9) whose analytic |∇f| is at least 1 % of its maximum
// (|t| ≲ 2.15). Outside the shell both gradients are ~0 and every estimator is trivially
// right, which would drown the medians; in the shell's tails (|t| up to 6, f' down to
// e^{−36}) RM = |g_a|/|g_r| divides rounding noise by rounding noise.
void analytic_shell(Builder& b, const synth::BlurredSphere& sphere, const std::vector<Vec3>& pos) {
  const double floor = 0.01 * max_gradmag(sphere.width);
  for (std::size_t i = 0; i < pos.size(); ++i) {
    const Vec3& p = pos[i];
    const double dx = p[0] - sphere.centre[0], dy = p[1] - sphere.centre[1],
                 dz = p[2] - sphere.centre[2];
    if (std::abs(std::sqrt(dx * dx + dy * dy + dz * dz) - sphere.radius) >= sphere.width / 2)
      continue;
    const Vec3 g = sphere.gradient(p);
    if (std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]) < floor) continue;
    b.shell.push_back(i);
    b.ax.push_back(static_cast<float>(g[0]));
    b.ay.push_back(static_cast<float>(g[1]));
    b.az.push_back(static_cast<float>(g[2]));
    b.ad2.push_back(static_cast<float>(sphere.second_derivative(p)));
  }
}

// Ranges for data without analytic maxima: value over its finite range, |∇f| up to the
// 99.9th percentile and f'' over ±the 99.5th percentile of |f''| of the first method,
// so the histograms of all methods share axes.
Ranges data_ranges(std::span<const float> values, const deriv::Derivatives& d) {
  Ranges rg;
  const hist::Axis v = hist::make_axis(Quantity::value, 2, {}, values);
  rg.vmin = v.min;
  rg.vmax = v.max;
  rg.gmax =
      hist::make_axis(Quantity::gradmag, 2, {hist::RangeSpec::Kind::percentile, 0, 99.9}, d.gradmag).max;
  std::vector<float> ad2(d.d2.size());
  for (std::size_t i = 0; i < ad2.size(); ++i) ad2[i] = std::abs(d.d2[i]);
  rg.dmax = hist::make_axis(Quantity::d2, 2, {hist::RangeSpec::Kind::percentile, 0, 99.5}, ad2).max;
  if (!(rg.gmax > 0)) rg.gmax = 1;
  if (!(rg.dmax > 0)) rg.dmax = 1;
  return rg;
}

std::vector<Vec3> grid_positions(const GridGeometry& g) {
  std::vector<Vec3> p;
  p.reserve(g.node_count());
  for (std::int64_t k = 0; k < g.dims[2]; ++k)
    for (std::int64_t j = 0; j < g.dims[1]; ++j)
      for (std::int64_t i = 0; i < g.dims[0]; ++i) p.push_back(g.position(i, j, k));
  return p;
}

// METHODS.md §2: on the 6-neighbour stencil LS and WLS coincide, because every weight
// (1/d or d_c/d) is the same. Demonstrated by solving the weighted normal equations
// Σ w d dᵀ g = Σ w d Δf directly (Cramer's rule, double) at random interior nodes and
// comparing with the library's ls6.
double wls6_vs_ls6(const GridGeometry& g, std::span<const float> v, const deriv::Derivatives& ls6,
                   std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  double worst = 0;
  const std::int64_t n0 = g.dims[0], n1 = g.dims[1], n2 = g.dims[2];
  const double h[3] = {g.spacing[0], g.spacing[1], g.spacing[2]};
  for (int s = 0; s < 10000; ++s) {
    const std::int64_t i =
        1 + static_cast<std::int64_t>(rng() % static_cast<std::uint64_t>(n0 - 2));
    const std::int64_t j =
        1 + static_cast<std::int64_t>(rng() % static_cast<std::uint64_t>(n1 - 2));
    const std::int64_t k =
        1 + static_cast<std::int64_t>(rng() % static_cast<std::uint64_t>(n2 - 2));
    const double fc = v[g.index(i, j, k)];
    double A[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, bvec[3] = {0, 0, 0};
    const std::int64_t off[6][3] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                    {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
    for (const auto& o : off) {
      const double d[3] = {static_cast<double>(o[0]) * h[0], static_cast<double>(o[1]) * h[1],
                           static_cast<double>(o[2]) * h[2]};
      const double w = 1.0 / std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const double df = static_cast<double>(v[g.index(i + o[0], j + o[1], k + o[2])]) - fc;
      for (int a = 0; a < 3; ++a) {
        bvec[a] += w * d[a] * df;
        for (int c = 0; c < 3; ++c) A[a][c] += w * d[a] * d[c];
      }
    }
    auto det3 = [](const double M[3][3]) {
      return M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
             M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
             M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
    };
    const double det = det3(A);
    const std::size_t idx = g.index(i, j, k);
    const float lib[3] = {ls6.gx[idx], ls6.gy[idx], ls6.gz[idx]};
    for (int a = 0; a < 3; ++a) {
      double M[3][3];
      for (int rr = 0; rr < 3; ++rr)
        for (int c = 0; c < 3; ++c) M[rr][c] = c == a ? bvec[rr] : A[rr][c];
      worst = std::max(worst, std::abs(det3(M) / det - static_cast<double>(lib[a])));
    }
  }
  return worst;
}

}  // namespace

Reconstruction grid_reconstruction(const Context& ctx) {
  Reconstruction r;
  r.section = make_section(5, "grid_reconstruction", "Reconstruction on grids");
  if (ctx.data && !ctx.data->structured()) {
    r.section.text = "Not applicable: " + ctx.data->source + " is a mesh (see section 6).";
    return r;
  }
  const synth::BlurredSphere sphere;
  const std::int64_t n = ctx.quick ? 64 : 128;
  const Dataset data = ctx.data ? Dataset{} : synth::sphere_grid(sphere, n);
  const Dataset& ds = ctx.data ? *ctx.data : data;
  const GridGeometry& g = ds.grid();
  const std::span<const float> values = ds.steps.front().values;
  r.section.text =
      ctx.data
          ? "Grid estimators on " + ds.source +
                " (no analytic solution: non-empty bins and the gap "
                "fraction along the detected arc instead of metrics)."
          : "The sphere (b = 0.09375) on a " + std::to_string(n) +
                "³ grid: gradients by Prewitt, "
                "LS over 6 neighbours, WLS 1/d and WLS d_c/d over 26; f'' by the 27-point "
                "Laplacian, "
                "Prewitt applied twice and the Hessian path. Metrics over the nodes in the shell "
                "|r − R| < b/2 where the analytic |∇f| is at least 1 % of its maximum.";
  Builder b{ctx, r, {}, "s5", "grid", values, ctx.data ? nullptr : &sphere, {}, {}, {}, {}, {}};
  if (!ctx.data) {
    b.ranges = {0, 1, 1.2 * max_gradmag(sphere.width), 1.2 * max_d2(sphere.width)};
    analytic_shell(b, sphere, grid_positions(g));
  }
  const struct {
    Gradient id;
    const char* name;
  } methods[] = {{Gradient::prewitt, "prewitt"},
                 {Gradient::ls6, "ls6"},
                 {Gradient::wls, "wls"},
                 {Gradient::wls_dc, "wls-dc"}};
  deriv::Derivatives ls6;
  int step = 0;
  for (const auto& m : methods) {
    ctx.report(std::string("grid gradient ") + m.name, step++ / 5.0);
    deriv::Derivatives d = deriv::grid_derivatives(g, values, {m.id, SecondDerivative::hessian});
    if (ctx.data && m.id == Gradient::prewitt) b.ranges = data_ranges(values, d);
    b.gradient(m.name, d);
    b.second(m.name, "hessian", d.d2);
    b.second(m.name, "twice",
             deriv::grid_derivatives(g, values, {m.id, SecondDerivative::twice}).d2);
    if (m.id == Gradient::prewitt)
      b.second(m.name, "laplacian",
               deriv::grid_derivatives(g, values, {m.id, SecondDerivative::laplacian}).d2);
    if (m.id == Gradient::ls6) ls6 = std::move(d);
  }
  ctx.report("LS versus central differences", 0.8);
  const deriv::Derivatives central =
      deriv::grid_derivatives(g, values, {Gradient::central, SecondDerivative::none});
  double diff = 0;
  for (std::size_t i = 0; i < central.gx.size(); ++i)
    diff = std::max({diff, std::abs(static_cast<double>(central.gx[i]) - ls6.gx[i]),
                     std::abs(static_cast<double>(central.gy[i]) - ls6.gy[i]),
                     std::abs(static_cast<double>(central.gz[i]) - ls6.gz[i])});
  r.section.values.push_back({"max_abs_difference_ls6_central",
                              "max |ls6 − central| over all nodes (gradient components)", diff});
  if (g.dims[0] >= 3 && g.dims[1] >= 3 && g.dims[2] >= 3)
    r.section.values.push_back(
        {"max_abs_difference_wls6_ls6",
         "max |WLS (6 neighbours, w = 1/d) − ls6| at 10⁴ random interior nodes",
         wls6_vs_ls6(g, values, ls6, ctx.seed(5))});
  if (!ctx.data)
    r.section.values.push_back({"metric_samples", "nodes on the arc (metric samples)",
                                static_cast<double>(b.shell.size())});
  return r;
}

Reconstruction mesh_reconstruction(const Context& ctx) {
  Reconstruction r;
  r.section = make_section(6, "mesh_reconstruction", "Reconstruction on meshes");
  if (ctx.data && ctx.data->structured()) {
    r.section.text = "Not applicable: " + ctx.data->source + " is a grid (see section 5).";
    return r;
  }
  const synth::BlurredSphere sphere;
  const std::size_t count = ctx.quick ? 20000 : 100000;
  TetMesh own;
  std::vector<float> own_values;
  if (!ctx.data) {
    own.points =
        synth::sphere_points(sphere, synth::PointDistribution::boundary, count, ctx.seed(6));
    for (const Vec3& p : own.points) own_values.push_back(static_cast<float>(sphere.value(p)));
  }
  const TetMesh& mesh = ctx.data ? ctx.data->mesh() : own;
  const std::span<const float> values = ctx.data
                                            ? std::span<const float>(ctx.data->steps.front().values)
                                            : std::span<const float>(own_values);
  r.section.text =
      ctx.data
          ? "k-NN estimators (k = 32) on " + ctx.data->source +
                " (no analytic solution: non-empty "
                "bins and the gap fraction along the detected arc instead of metrics)."
          : "The sphere on the boundary-refined point set (" + std::to_string(count) +
                " points + 8 "
                "corners), k = 32 nearest neighbours: LS, WLS 1/d, WLS d_c/d; f'' by the gradient "
                "applied twice and the quadratic (Hessian) fit. Metrics over the points in the "
                "shell "
                "where the analytic |∇f| is at least 1 % of its maximum.";
  Builder b{ctx, r, {}, "s6", "mesh", values, ctx.data ? nullptr : &sphere, {}, {}, {}, {}, {}};
  if (!ctx.data) {
    b.ranges = {0, 1, 1.2 * max_gradmag(sphere.width), 1.2 * max_d2(sphere.width)};
    analytic_shell(b, sphere, mesh.points);
  }
  ctx.report("k-NN neighbourhoods", 0.0);
  const deriv::Neighbours nb = deriv::knn_neighbours(mesh.points, 32);
  const struct {
    Gradient id;
    const char* name;
  } methods[] = {{Gradient::knn_ls, "knn-ls"},
                 {Gradient::knn_wls, "knn-wls"},
                 {Gradient::knn_wls_dc, "knn-wls-dc"}};
  int step = 0;
  for (const auto& m : methods) {
    ctx.report(std::string("mesh gradient ") + m.name, 0.1 + 0.3 * step++);
    deriv::Derivatives d =
        deriv::mesh_derivatives(mesh, values, nb, {m.id, SecondDerivative::hessian});
    if (ctx.data && m.id == Gradient::knn_ls) b.ranges = data_ranges(values, d);
    b.gradient(m.name, d);
    b.second(m.name, "hessian", d.d2);
    b.second(m.name, "twice",
             deriv::mesh_derivatives(mesh, values, nb, {m.id, SecondDerivative::twice}).d2);
    r.section.values.push_back({"degenerate_" + std::string(m.name),
                                "neighbourhoods solved by pseudo-inverse, " + std::string(m.name),
                                static_cast<double>(d.degenerate)});
  }
  if (!ctx.data)
    r.section.values.push_back({"metric_samples", "points on the arc (metric samples)",
                                static_cast<double>(b.shell.size())});
  return r;
}

}  // namespace volsig::study::detail
