// SPDX-License-Identifier: MIT
// volsig derive FILE -o out.vti|out.vtu: the derivative arrays, for ParaView or numpy.
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "stats_options.hpp"
#include "volsig/dist.hpp"
#include "volsig/error.hpp"
#include "volsig/request_options.hpp"
#include "volsig/session.hpp"
#include "volsig/statistics.hpp"

namespace volsig::cli {

namespace {

ScalarField array(std::string name, std::vector<float> values) {
  ScalarField f;
  f.name = std::move(name);
  f.values = std::move(values);
  update_stats(f);
  return f;
}

// A step's name and time with new, computed values (float: no original type of their
// own), without copying the old values.
ScalarField with_values(const ScalarField& like, std::vector<float> values) {
  ScalarField f;
  f.name = like.name;
  f.association = like.association;
  f.time = like.time;
  f.values = std::move(values);
  update_stats(f);
  return f;
}

}  // namespace

void register_derive(CLI::App& app, const GlobalOptions& global) {
  struct State {
    std::vector<std::string> inputs;
    InputOptions in;
    StatsOptions stats;
    std::size_t time = 0;
    std::string output;
    bool json = false;
    int blocks = 0;
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd = app.add_subcommand(
      "derive", "Write f, the gradient, |∇f| and f'' as arrays (.vti for grids, .vtu for meshes)");
  cmd->add_option("FILE", st->inputs, "Input file")->required();
  add_input_options(cmd, st->in);
  add_stats_options(cmd, st->stats);
  cmd->add_option("--time", st->time, registry::summary("step") + " (default 0)");
  cmd->add_option("-o,--output", st->output, "Output .vti or .vtu")->required();
  cmd->add_flag("--json", st->json, "Print a JSON summary");
  cmd->add_option("--blocks", st->blocks, "Under mpirun: blocks of the grid's decomposition (default one per rank)")
      ->check(CLI::PositiveNumber);
  cmd->callback([st, &global] {
    const auto ext = std::filesystem::path(st->output).extension();
    if (ext != ".vti" && ext != ".vtu")
      throw Error("", "--output", "expected a .vti or .vtu file, which hold several arrays");
    const stats::DeriveRequest r{.estimator = to_estimator(st->stats), .time_step = st->time};
    if (dist::launched_by_mpi()) {
      // Every rank writes its blocks' rows into the one .vti (docs/DISTRIBUTED.md).
      const dist::GridSource source = distributed_grid(st->inputs, st->in, "derive");
      dist::Report report;
      dist::derive(source, r, st->output, {.blocks = st->blocks}, &report);
      if (dist::rank() != 0) return;
      if (st->json)
        std::cout << nlohmann::json{{"gradient", deriv::gradient_name(r.estimator.gradient_for(Dataset{.geometry = source.geometry}))},
                                    {"samples", source.geometry.node_count()},
                                    {"distributed",
                                     {{"ranks", report.ranks},
                                      {"blocks", report.blocks},
                                      {"ghost_layers", report.ghost_layers},
                                      {"access", source.access},
                                      {"nodes_read", report.nodes_read},
                                      {"seconds", report.seconds}}}}
                         .dump(2)
                  << "\n";
      else if (!global.quiet)
        std::cerr << "volsig: wrote " << st->output << " (" << report.ranks << " ranks, " << report.blocks << " blocks)\n";
      return;
    }
    auto t0 = std::chrono::steady_clock::now();
    const auto session = Session::open(read_input(st->inputs, st->in, global.quiet));
    const Dataset& data = session->dataset();
    const double read_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stats::DeriveResult res;
    {
      Progress p("computing derivatives", global.quiet);
      res = session->derive(r);
    }
    t0 = std::chrono::steady_clock::now();
    // The output's main array is f as used (after smoothing); the rest ride along.
    ScalarField main = with_values(data.steps[st->time], std::move(res.values));
    Dataset out{.geometry = data.geometry, .steps = {std::move(main)}, .source = data.source};
    io::WriteOptions w;
    auto& d = res.derivatives;
    // ∇f as one 3-component array (ParaView's glyphs and stream tracer take vectors).
    io::VectorField gradient{.name = "gradient", .components = 3};
    gradient.values.reserve(3 * d.gx.size());
    for (std::size_t n = 0; n < d.gx.size(); ++n)
      gradient.values.insert(gradient.values.end(), {d.gx[n], d.gy[n], d.gz[n]});
    for (auto* c : {&d.gx, &d.gy, &d.gz}) std::vector<float>().swap(*c);  // one copy at a time
    w.vector_arrays.push_back(std::move(gradient));
    w.extra_arrays.push_back(array("gradmag", std::move(d.gradmag)));
    if (!d.d2.empty()) w.extra_arrays.push_back(array("d2", std::move(d.d2)));
    io::write(out, st->output, w);
    const double write_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (st->json) {
      nlohmann::json j{{"gradient", res.gradient},
                       {"degenerate", d.degenerate},
                       {"widened", d.widened},
                       {"samples", out.sample_count()},
                       {"timings",
                        {{"read", read_s},
                         {"smooth", res.timings.smooth},
                         {"derivatives", res.timings.derivatives},
                         {"write", write_s},
                         {"compute", res.timings.compute()}}}};
      std::cout << j.dump(2) << "\n";
    } else if (!global.quiet) {
      std::cerr << "volsig: wrote " << st->output << " (" << res.gradient
                << (d.widened ? ", " + std::to_string(d.widened) + " fits on the mesh's ring" : "")
                << (d.degenerate ? ", " + std::to_string(d.degenerate) + " degenerate neighbourhoods" : "")
                << ")\n";
    }
  });
}

void register_smooth(CLI::App& app, const GlobalOptions& global) {
  struct State {
    std::vector<std::string> inputs;
    InputOptions in;
    int levels = 1;
    std::size_t k = stats::EstimatorOptions{}.k;
    std::size_t time = 0;
    std::string output;
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd = app.add_subcommand("smooth", "Gaussian smoothing, N levels (docs/METHODS.md §3)");
  cmd->add_option("FILE", st->inputs, "Input file")->required();
  add_input_options(cmd, st->in);
  cmd->add_option("--levels", st->levels, registry::summary("levels"))->capture_default_str();
  cmd->add_option("--k", st->k, registry::summary("k"))->capture_default_str();
  cmd->add_option("--time", st->time, registry::summary("step") + " (default 0)");
  cmd->add_option("-o,--output", st->output, "Output file")->required();
  cmd->callback([st, &global] {
    const auto session = Session::open(read_input(st->inputs, st->in, global.quiet), {.warm_up = false});
    const Dataset& data = session->dataset();
    std::vector<float> smoothed;
    {
      Progress p("smoothing", global.quiet);
      smoothed = session->smoothed(st->time, {.k = st->k, .smooth_levels = st->levels});
    }
    ScalarField f = with_values(data.steps[st->time], std::move(smoothed));
    Dataset out{.geometry = data.geometry, .steps = {std::move(f)}, .source = data.source};
    io::write(out, st->output);
    if (!global.quiet) std::cerr << "volsig: wrote " << st->output << "\n";
  });
}

}  // namespace volsig::cli
