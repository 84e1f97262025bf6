// SPDX-License-Identifier: MIT
// Sections 1–4 of the study: sampling with ANALYTIC values (METHODS.md §9). No
// reconstruction happens here, so every gap in these histograms comes from where the
// samples are, not from how derivatives were estimated.
#include <cstdio>
#include <random>
#include <string>
#include <unordered_set>
#include <vector>

#include "study/sections.hpp"

namespace volsig::study::detail {

namespace {

struct Analytic {
  std::vector<float> value, gradmag, d2;
};

Analytic evaluate(const synth::BlurredSphere& sphere, const std::vector<Vec3>& points,
                  bool with_d2) {
  Analytic a;
  a.value.reserve(points.size());
  a.gradmag.reserve(points.size());
  for (const Vec3& p : points) {
    a.value.push_back(static_cast<float>(sphere.value(p)));
    a.gradmag.push_back(static_cast<float>(sphere.gradient_magnitude(p)));
    if (with_d2) a.d2.push_back(static_cast<float>(sphere.second_derivative(p)));
  }
  return a;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// The value × f' figure (and, with d2, value × f'') of one sample set, plus its gap
// fractions against the analytic arcs. Ranges are given (value [0,1]; f' [0, 1.05·max];
// f'' ±1.05·max) so figures of the same width are comparable.
void add_set(Section& s, const Context& ctx, const synth::BlurredSphere& sphere,
             const std::vector<Vec3>& points, const std::string& tag, const std::string& what,
             bool with_d2) {
  const Analytic a = evaluate(sphere, points, with_d2);
  const double gmax = 1.05 * max_gradmag(sphere.width);
  Figure fg = make_figure(
      s.id == "width" ? "s4_" + tag : "s" + std::to_string(s.number) + "_" + tag + "_gradmag",
      what + ": value × f'");
  fg.histogram = histogram2(a.value, a.gradmag, ctx.bins, 0, 1, Quantity::gradmag, 0, gmax);
  const double gap =
      gap_fraction(fg.histogram, [&](double f) { return sphere.gradient_magnitude_at_value(f); });
  fg.caption = std::to_string(points.size()) + " samples, analytic values; gap fraction " +
               fmt("%.4f", gap) + ".";
  s.values.push_back({"gap_fraction_" + tag, "gap fraction, value × f', " + what, gap});
  s.figures.push_back(std::move(fg));
  if (!with_d2) return;
  const double dmax = 1.05 * max_d2(sphere.width);
  Figure fd =
      make_figure("s" + std::to_string(s.number) + "_" + tag + "_d2", what + ": value × f''");
  fd.histogram = histogram2(a.value, a.d2, ctx.bins, 0, 1, Quantity::d2, -dmax, dmax);
  const double gap2 = gap_fraction(fd.histogram, [&](double f) { return d2_at_value(sphere, f); });
  fd.caption = std::to_string(points.size()) + " samples, analytic values; gap fraction " +
               fmt("%.4f", gap2) + ".";
  s.values.push_back({"gap_fraction_d2_" + tag, "gap fraction, value × f'', " + what, gap2});
  s.figures.push_back(std::move(fd));
}

std::vector<Vec3> uniform_points(std::mt19937_64& rng, std::size_t n) {
  std::vector<Vec3> p(n);
  for (Vec3& q : p) q = {uniform01(rng), uniform01(rng), uniform01(rng)};
  return p;
}

}  // namespace

// k distinct indices below n, uniformly (every k-subset equally likely): Floyd's
// algorithm, so no array of n indices is allocated (n is 512³ here).
std::vector<std::uint64_t> distinct_indices(std::mt19937_64& rng, std::uint64_t n, std::size_t k) {
  std::vector<std::uint64_t> out;
  std::unordered_set<std::uint64_t> taken;
  out.reserve(k);
  taken.reserve(2 * k);
  for (std::uint64_t j = n - k; j < n; ++j) {
    const std::uint64_t t = std::uniform_int_distribution<std::uint64_t>(0, j)(rng);
    const std::uint64_t pick = taken.insert(t).second ? t : j;
    if (pick == j) taken.insert(j);
    out.push_back(pick);
  }
  return out;
}

Section section_sampling(const Context& ctx) {
  Section s = make_section(1, "sampling", "Sampling with analytic values: Monte Carlo");
  s.text =
      "Uniform random points in [0,1]³ (Monte Carlo, 10⁵ and 4·10⁵), the blurred sphere "
      "(b = 0.09375) evaluated analytically at each: value × f' and value × f'' at " +
      std::to_string(ctx.bins) +
      "² bins, and the fraction of empty bins under the "
      "analytic arc (METHODS.md §9).";
  const synth::BlurredSphere sphere;
  std::mt19937_64 rng(ctx.seed(1));
  ctx.report("Monte Carlo 10⁵", 0.0);
  add_set(s, ctx, sphere, uniform_points(rng, 100000), "mc_1e5", "Monte Carlo 10⁵", true);
  ctx.report("Monte Carlo 4·10⁵", 0.3);
  add_set(s, ctx, sphere, uniform_points(rng, 400000), "mc_4e5", "Monte Carlo 4·10⁵", true);
  return s;
}

Section section_grids(const Context& ctx) {
  Section s = make_section(2, "grids", "Structured grids: random nodes");
  s.text =
      "A random subset of 10⁵ distinct nodes of the 128³ and 512³ lattices on "
      "[0,1]³ (spacing 1/(n−1)), analytic values at the nodes; no grid array is "
      "allocated.";
  const synth::BlurredSphere sphere;
  std::mt19937_64 rng(ctx.seed(2));
  for (const std::int64_t n : {std::int64_t{128}, std::int64_t{512}}) {
    ctx.report("grid " + std::to_string(n) + "³ nodes", n == 128 ? 0.0 : 0.5);
    const double h = 1.0 / static_cast<double>(n - 1);
    const auto un = static_cast<std::uint64_t>(n);
    std::vector<Vec3> p;
    p.reserve(100000);
    for (const std::uint64_t node : distinct_indices(rng, un * un * un, 100000))
      p.push_back({static_cast<double>(node % un) * h, static_cast<double>(node / un % un) * h,
                   static_cast<double>(node / (un * un)) * h});
    const std::string ns = std::to_string(n);
    add_set(s, ctx, sphere, p, "grid" + ns, "grid " + ns + "³, 10⁵ nodes", true);
  }
  return s;
}

Section section_unstructured(const Context& ctx) {
  Section s = make_section(3, "unstructured", "Unstructured point distributions");
  s.text =
      "The three point sets of METHODS.md §9 (≈10⁵ points each plus the 8 box corners): "
      "the regular 46³ lattice, refined in the homogeneous regions (98 % outside the "
      "shell |r − R| < b/2), refined at the boundary (80 % inside it); analytic values.";
  const synth::BlurredSphere sphere;
  int i = 0;
  for (const auto d : {synth::PointDistribution::regular, synth::PointDistribution::homogeneous,
                       synth::PointDistribution::boundary}) {
    ctx.report(std::string("distribution ") + synth::distribution_name(d), i++ / 3.0);
    const std::string name = synth::distribution_name(d);
    add_set(s, ctx, sphere, synth::sphere_points(sphere, d, 100000, ctx.seed(3)), name,
            name + " distribution", true);
  }
  return s;
}

Section section_width(const Context& ctx) {
  Section s = make_section(4, "width", "Boundary width × distribution");
  s.text =
      "Boundary widths b = 0.05, 0.09375 and 0.2 for the three distributions of section "
      "3 (≈10⁵ points each): value × f', with the f' axis [0, 1.05 · 12/(b√π)] per width.";
  int i = 0;
  for (const double w : {0.05, 0.09375, 0.2}) {
    synth::BlurredSphere sphere;
    sphere.width = w;
    const std::string ws = w == 0.05 ? "0.05" : w == 0.2 ? "0.2" : "0.09375";
    for (const auto d : {synth::PointDistribution::regular, synth::PointDistribution::homogeneous,
                         synth::PointDistribution::boundary}) {
      ctx.report("width " + ws, i++ / 9.0);
      const std::string name = synth::distribution_name(d);
      add_set(s, ctx, sphere, synth::sphere_points(sphere, d, 100000, ctx.seed(4)),
              "w" + ws + "_" + name, "b = " + ws + ", " + name, false);
    }
  }
  return s;
}

}  // namespace volsig::study::detail
