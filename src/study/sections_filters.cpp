// SPDX-License-Identifier: MIT
// Sections 8–9 of the study: smoothing before histogramming (METHODS.md §3) and the
// statistical outlier filter (METHODS.md §4), on the sphere and on real data.
#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "study/sections.hpp"
#include "volsig/derivatives.hpp"
#include "volsig/io.hpp"
#include "volsig/smoothing.hpp"

namespace volsig::study::detail {

namespace {

constexpr int kLevels[] = {0, 1, 3, 5, 9};

// Mean edge length for the mesh filter's σ (METHODS.md §3: in mean edges). A point set
// without tets falls back to the mean nearest-neighbour distance, the closest stand-in.
double mean_edge(const TetMesh& mesh, const deriv::Neighbours& nb) {
  if (!mesh.tets.empty()) return compute_edge_stats(mesh).mean;
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < nb.size(); ++i)
    if (!nb.distances_of(i).empty()) {
      sum += nb.distances_of(i)[0];
      ++n;
    }
  return n ? sum / static_cast<double>(n) : 1.0;
}

// |∇f| of one dataset's values: Prewitt on grids, k-NN WLS (k = 32) on meshes.
std::vector<float> gradmag(const Dataset& d, std::span<const float> v,
                           const deriv::Neighbours* nb) {
  if (d.structured())
    return deriv::grid_derivatives(d.grid(), v,
                                   {deriv::Gradient::prewitt, deriv::SecondDerivative::none})
        .gradmag;
  return deriv::mesh_derivatives(d.mesh(), v, *nb,
                                 {deriv::Gradient::knn_wls, deriv::SecondDerivative::none})
      .gradmag;
}

// One subject under levels 0, 1, 3, 5, 9; each level continues from the previous one
// (level N = the filter applied N times, so the chain is the same as starting over).
void smooth_subject(Section& s, const Context& ctx, const Dataset& d, const std::string& subject,
                    const std::string& label, bool sphere_axes, double from, double to) {
  std::optional<deriv::Neighbours> nb;
  double edge = 0;
  if (!d.structured()) {
    nb = deriv::knn_neighbours(d.mesh().points, 32);
    edge = mean_edge(d.mesh(), *nb);
  }
  std::vector<float> v = d.steps.front().values.to_vector();
  double vmin = 0, vmax = 1, gmax = 1.05 * max_gradmag(synth::BlurredSphere{}.width);
  int done = 0;
  for (const int level : kLevels) {
    ctx.report("smoothing " + label + " level " + std::to_string(level),
               from + (to - from) * done / 5.0);
    if (level > done) {
      if (d.structured())
        v = deriv::smooth_grid(d.grid(), v, {.levels = level - done});
      else
        v = deriv::smooth_mesh(d.mesh(), v, *nb, edge, {.levels = level - done});
    }
    done = level;
    const std::vector<float> g = gradmag(d, v, nb ? &*nb : nullptr);
    if (level == 0 && !sphere_axes) {
      const hist::Axis va = hist::make_axis(Quantity::value, 2, {}, v);
      vmin = va.min;
      vmax = va.max;
      gmax = hist::make_axis(Quantity::gradmag, 2, {hist::RangeSpec::Kind::percentile, 0, 99.9}, g).max;
    }
    const std::string tag = subject + "_L" + std::to_string(level);
    Figure f = make_figure("s8_" + tag, label + ", smoothing level " + std::to_string(level));
    f.histogram = histogram2(v, g, ctx.bins, vmin, vmax, Quantity::gradmag, 0, gmax);
    const double nonempty = static_cast<double>(nonempty_bins(f.histogram));
    const double gap = detected_arc_gap_fraction(f.histogram, std::max(1, ctx.bins / 64));
    f.caption = label + " after " + std::to_string(level) + " smoothing passes; " +
                std::to_string(static_cast<long long>(nonempty)) + " non-empty bins.";
    s.figures.push_back(std::move(f));
    s.values.push_back({"nonempty_bins_" + tag,
                        "non-empty bins, " + label + ", level " + std::to_string(level), nonempty});
    s.values.push_back(
        {"detected_gap_fraction_" + tag,
         "gap fraction along the detected arc, " + label + ", level " + std::to_string(level),
         gap});
  }
}

// Before/after the outlier filter (n = 10 σ) on one dataset.
void filter_subject(Section& s, const Context& ctx, const Dataset& d, const std::string& subject,
                    const std::string& label, bool unit_values) {
  std::optional<deriv::Neighbours> nb;
  if (!d.structured()) nb = deriv::knn_neighbours(d.mesh().points, 32);
  const std::span<const float> v = d.steps.front().values;
  const std::vector<float> g = gradmag(d, v, nb ? &*nb : nullptr);
  const hist::OutlierMask mask = hist::outlier_mask(g, 10.0);
  // The sphere's values stay on [0, 1] (the spikes count as out of range); real data
  // uses its own range.
  const hist::Axis va =
      unit_values ? hist::Axis{Quantity::value, ctx.bins, 0, 1}
                  : hist::make_axis(Quantity::value, ctx.bins, {}, v);
  for (const bool after : {false, true}) {
    const std::span<const std::uint8_t> ex =
        after ? std::span<const std::uint8_t>(mask.excluded) : std::span<const std::uint8_t>();
    // Automatic |∇f| range: before the filter the outliers stretch it and squash the arc
    // into the lowest rows, which is what the filter is for (METHODS.md §4).
    // The exact range, as the source drew it (METHODS.md §5).
    const hist::RangeSpec exact{.kind = hist::RangeSpec::Kind::exact};
    std::vector<hist::Axis> axes{va, hist::make_axis(Quantity::gradmag, ctx.bins, exact, g, ex)};
    Figure f =
        make_figure("s9_" + subject + (after ? "_after" : "_before"),
                    label + (after ? ", after the outlier filter" : ", before the outlier filter"));
    f.histogram = hist::histogram(axes, {v, g}, ex);
    f.caption = after ? std::to_string(mask.dropped) +
                            " samples dropped (|f' − μ| > 10 s, μ = " + std::to_string(mask.mean) +
                            ", s = " + std::to_string(mask.stddev) + ")."
                      : "All " + std::to_string(v.size()) + " samples.";
    s.figures.push_back(std::move(f));
  }
  s.values.push_back({"dropped_" + subject, "samples dropped by the filter, " + label,
                      static_cast<double>(mask.dropped)});
  s.values.push_back({"threshold_" + subject, "filter threshold μ + 10 s, " + label,
                      mask.mean + 10 * mask.stddev});
}

std::string stem(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

Section section_smoothing(const Context& ctx) {
  Section s = make_section(8, "smoothing", "Smoothing");
  const synth::BlurredSphere sphere;
  if (ctx.data) {
    s.text =
        "Smoothing levels 0, 1, 3, 5, 9 (Gaussian, σ = 2, cut-off 3, in samples on grids "
        "and mean edges on meshes; METHODS.md §3) of " +
        ctx.data->source + ".";
    smooth_subject(s, ctx, *ctx.data, "data", stem(ctx.data->source), false, 0, 1);
    return s;
  }
  const std::int64_t n = ctx.quick ? 64 : 128;
  const std::size_t count = ctx.quick ? 20000 : 100000;
  s.text =
      "Smoothing levels 0, 1, 3, 5, 9 (Gaussian, σ = 2, cut-off 3, in samples on grids "
      "and mean Delaunay edges on meshes; METHODS.md §3): the sphere on a " +
      std::to_string(n) + "³ grid (Prewitt), on the boundary-refined Delaunay mesh of " +
      std::to_string(count) + " points (k-NN WLS, k = 32)" +
      (ctx.options->real_data.empty() ? std::string(".") : ", and " + ctx.options->real_data + ".");
  smooth_subject(s, ctx, synth::sphere_grid(sphere, n), "sphere_grid", "sphere grid", true, 0, 0.3);
  ctx.report("Delaunay mesh for smoothing", 0.3);
  smooth_subject(s, ctx,
                 synth::sphere_mesh(sphere, synth::PointDistribution::boundary, count, ctx.seed(8)),
                 "sphere_mesh", "sphere mesh", true, 0.35, 0.8);
  if (!ctx.options->real_data.empty()) {
    Dataset real = io::read(ctx.options->real_data);
    smooth_subject(s, ctx, real, "real", stem(ctx.options->real_data), false, 0.8, 1);
  }
  return s;
}

Section section_outliers(const Context& ctx) {
  Section s = make_section(9, "outliers", "Outlier filter");
  if (ctx.data) {
    s.text = "The statistical outlier filter (n = 10; METHODS.md §4) on " + ctx.data->source + ".";
    filter_subject(s, ctx, *ctx.data, "data", stem(ctx.data->source), false);
    return s;
  }
  // The generated bad mesh: the boundary-refined sphere point set plus 20 vertices
  // scattered 0.05–0.1 outside the face x = 1 (well outside the box), with the value 1000
  // (a sensor spike). Their k-NN neighbourhoods are mostly each other, and they join those
  // of only the few box points nearest to them: a value jump of ~10³ over ~0.1 gives
  // gradients ~10⁴, against an analytic maximum of ~72 — the isolated, badly connected
  // samples the filter is for.
  const synth::BlurredSphere sphere;
  Dataset bad;
  TetMesh mesh;
  mesh.points =
      synth::sphere_points(sphere, synth::PointDistribution::boundary, 20000, ctx.seed(9));
  std::vector<float> v;
  for (const Vec3& p : mesh.points) v.push_back(static_cast<float>(sphere.value(p)));
  std::mt19937_64 rng(ctx.seed(9));
  constexpr int kOutliers = 20;
  for (int i = 0; i < kOutliers; ++i) {
    mesh.points.push_back(
        {1.05 + 0.05 * uniform01(rng), 0.4 + 0.2 * uniform01(rng), 0.4 + 0.2 * uniform01(rng)});
    v.push_back(1000.0f);
  }
  bad.geometry = std::move(mesh);
  ScalarField field;
  field.name = "f";
  field.values = std::move(v);
  bad.steps.push_back(std::move(field));
  s.text =
      "The outlier filter (|f' − μ| > 10 s; METHODS.md §4) on the boundary-refined sphere "
      "(2·10⁴ points) plus 20 far-away, badly connected vertices (k-NN WLS, k = 32)" +
      (ctx.options->real_mesh.empty() ? std::string(".")
                                      : ", and on " + ctx.options->real_mesh + ".");
  s.values.push_back({"outlier_vertices", "far-away vertices added", kOutliers});
  ctx.report("outlier filter, sphere", 0.0);
  filter_subject(s, ctx, bad, "sphere_outliers", "sphere with outliers", true);
  if (!ctx.options->real_mesh.empty()) {
    ctx.report("outlier filter, real mesh", 0.5);
    const Dataset real = io::read(ctx.options->real_mesh);
    filter_subject(s, ctx, real, "real", stem(ctx.options->real_mesh), false);
  }
  return s;
}

}  // namespace volsig::study::detail
