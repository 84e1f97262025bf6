// SPDX-License-Identifier: MIT
// volsig synth sphere|shells|marschner-lobb|pulse: the synthetic data of METHODS.md §9 and
// docs/ARCS.md.
#include <iostream>

#include "cli_common.hpp"
#include "volsig/error.hpp"
#include "volsig/synth.hpp"

namespace volsig::cli {

namespace {

struct SynthState {
  std::string output;
  std::int64_t grid = 0;
  double width = 0.09375;
  std::size_t points = 0;
  std::string distribution = "boundary";
  std::uint64_t seed = 1;
  bool with_analytic = false;
  std::int64_t steps = 16;
  std::string profile = "blurred_step";
  std::vector<double> radii, values, widths;
};

synth::PointDistribution parse_distribution(const std::string& name) {
  for (auto d : {synth::PointDistribution::regular, synth::PointDistribution::homogeneous,
                 synth::PointDistribution::boundary, synth::PointDistribution::random})
    if (name == synth::distribution_name(d)) return d;
  throw Error("", "--distribution", "expected regular, homogeneous, boundary or random, got '" + name + "'");
}

void write_output(const Dataset& data, const std::string& output,
                  const std::vector<ScalarField>& extra, bool quiet) {
  io::WriteOptions w;
  w.extra_arrays = extra;
  Progress progress("writing " + output, quiet);
  if (data.steps.size() > 1)
    io::write_series(data, output, w);
  else
    io::write(data, output, w);
  if (!quiet) std::cerr << "volsig: wrote " << output << "\n";
}

void run_sphere(const SynthState& s, bool quiet) {
  synth::BlurredSphere sphere;
  if (!(s.width > 0 && s.width < 1)) throw Error("", "--width", "expected 0 < width < 1");
  sphere.width = s.width;
  if ((s.grid > 0) == (s.points > 0))
    throw Error("", "--grid/--points", "give exactly one of --grid N or --points N");
  Dataset data;
  {
    Progress progress("generating the sphere", quiet);
    if (s.grid > 0) {
      if (s.grid < 2 || s.grid > 1024) throw Error("", "--grid", "expected 2 ≤ N ≤ 1024");
      data = synth::sphere_grid(sphere, s.grid);
    } else {
      if (s.points < 4 || s.points > 20'000'000)
        throw Error("", "--points", "expected 4 ≤ N ≤ 20000000");
      data = synth::sphere_mesh(sphere, parse_distribution(s.distribution), s.points, s.seed);
    }
  }
  std::vector<ScalarField> extra;
  const auto ext = std::filesystem::path(s.output).extension();
  if (s.with_analytic && ext != ".vti" && ext != ".vtu")
    throw Error("", "--with-analytic", "needs a .vti or .vtu output, which hold several arrays");
  if (s.with_analytic) extra = synth::sphere_analytic_arrays(sphere, data);
  write_output(data, s.output, extra, quiet);
}

void run_shells(const SynthState& s, bool quiet) {
  synth::NestedShells shells;
  bool known = false;
  for (auto p : {synth::ShellProfile::blurred_step, synth::ShellProfile::ramp, synth::ShellProfile::one_sided})
    if (s.profile == synth::shell_profile_name(p)) {
      shells.profile = p;
      known = true;
    }
  if (!known) throw Error("", "--profile", "expected blurred_step, ramp or one_sided, got '" + s.profile + "'");
  if (!s.radii.empty()) shells.radii = s.radii;
  if (!s.values.empty()) shells.values = s.values;
  if (!s.widths.empty()) shells.widths = s.widths;
  synth::check_shells(shells);
  if ((s.grid > 0) == (s.points > 0))
    throw Error("", "--grid/--points", "give exactly one of --grid N or --points N");
  Dataset data;
  {
    Progress progress("generating the shells", quiet);
    if (s.grid > 0) {
      if (s.grid < 2 || s.grid > 1024) throw Error("", "--grid", "expected 2 ≤ N ≤ 1024");
      data = synth::shells_grid(shells, s.grid);
    } else {
      if (s.points < 4 || s.points > 20'000'000) throw Error("", "--points", "expected 4 ≤ N ≤ 20000000");
      data = synth::shells_mesh(shells, s.points, s.seed);
    }
  }
  write_output(data, s.output, {}, quiet);
}

}  // namespace

void register_synth(CLI::App& app, const GlobalOptions& global) {
  auto st = std::make_shared<SynthState>();
  CLI::App* cmd = app.add_subcommand("synth", "Generate synthetic data (docs/METHODS.md §9)");
  cmd->require_subcommand(1);

  CLI::App* sphere = cmd->add_subcommand("sphere", "The blurred sphere, on a grid or a Delaunay mesh");
  sphere->add_option("--grid", st->grid, "Grid of N³ nodes over [0,1]³");
  sphere->add_option("--points", st->points, "Point set of about N points, tetrahedralised (Delaunay)");
  sphere->add_option("--distribution", st->distribution, "regular, homogeneous, boundary or random")
      ->capture_default_str();
  sphere->add_option("--width", st->width, "Boundary width b")->capture_default_str();
  sphere->add_option("--seed", st->seed, "Random seed")->capture_default_str();
  sphere->add_flag("--with-analytic", st->with_analytic,
                   "Also write the analytic f, gradient, |gradient| and f'' arrays (.vti/.vtu)");
  sphere->add_option("-o,--output", st->output, "Output file")->required();
  sphere->callback([st, &global] { run_sphere(*st, global.quiet); });

  CLI::App* shells = cmd->add_subcommand("shells", "Nested shells: boundaries of chosen values, widths and profile");
  shells->add_option("--grid", st->grid, "Grid of N³ nodes over [0,1]³");
  shells->add_option("--points", st->points, "About N points, 80 % near the shells, tetrahedralised (Delaunay)");
  shells->add_option("--profile", st->profile, "blurred_step, ramp or one_sided")->capture_default_str();
  shells->add_option("--radii", st->radii, "Radii of the boundaries, rising (default 0.14 0.26 0.38)")->delimiter(',');
  shells->add_option("--values", st->values, "Values inside, between and outside (default 0 0.35 0.6 1)")->delimiter(',');
  shells->add_option("--widths", st->widths, "Width of each boundary: σ, ramp width or decay length (default 0.016 0.02 0.024)")
      ->delimiter(',');
  shells->add_option("--seed", st->seed, "Random seed")->capture_default_str();
  shells->add_option("-o,--output", st->output, "Output file")->required();
  shells->callback([st, &global] { run_shells(*st, global.quiet); });

  CLI::App* ml = cmd->add_subcommand("marschner-lobb", "The Marschner–Lobb test signal on [-1,1]³");
  ml->add_option("--grid", st->grid, "Grid of N³ nodes")->required();
  ml->add_option("-o,--output", st->output, "Output file")->required();
  ml->callback([st, &global] {
    if (st->grid < 2 || st->grid > 1024) throw Error("", "--grid", "expected 2 ≤ N ≤ 1024");
    write_output(synth::marschner_lobb_grid(st->grid), st->output, {}, global.quiet);
  });

  CLI::App* pulse = cmd->add_subcommand("pulse", "A time-varying sphere and an oscillating region");
  pulse->add_option("--grid", st->grid, "Grid of N³ nodes")->required();
  pulse->add_option("--steps", st->steps, "Time steps")->capture_default_str();
  pulse->add_option("-o,--output", st->output, "Output: a .pvd or a pattern such as pulse_%02d.vti")
      ->required();
  pulse->callback([st, &global] {
    if (st->grid < 2 || st->grid > 512) throw Error("", "--grid", "expected 2 ≤ N ≤ 512");
    if (st->steps < 2 || st->steps > 1000) throw Error("", "--steps", "expected 2 ≤ steps ≤ 1000");
    const bool series = st->output.find('%') != std::string::npos ||
                        std::filesystem::path(st->output).extension() == ".pvd";
    if (!series)
      throw Error("", "--output", "expected a .pvd or a pattern with %d for the time steps");
    write_output(synth::pulse_series({.grid = st->grid, .steps = st->steps}), st->output, {},
                 global.quiet);
  });
}

}  // namespace volsig::cli
