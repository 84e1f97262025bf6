// SPDX-License-Identifier: MIT
// volsig hist FILE: value × |∇f| (and friends) histograms as pictures and raw counts.
#include <chrono>
#include <cstdio>
#include <cmath>
#include <iostream>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "cli_common.hpp"
#include "stats_options.hpp"
#include "volsig/dist.hpp"
#include "volsig/error.hpp"
#include "volsig/picture.hpp"
#include "volsig/request_options.hpp"
#include "volsig/session.hpp"
#include "volsig/statistics.hpp"
#include "volsig/synth.hpp"

namespace volsig::cli {

namespace {

struct HistState {
  std::vector<std::string> inputs;
  InputOptions in;
  StatsOptions stats;
  std::string x = quantity_name(stats::HistogramRequest{}.x), y = quantity_name(*stats::HistogramRequest{}.y),
              z = "none";
  std::string bins = registry::request_option("bins").default_text;
  std::string range_x, range_y, range_z;
  std::optional<std::size_t> time;
  bool all_steps = false;
  std::string output, counts;
  bool json = false;
  bool linear = false;
  int blocks = 0;  // distributed runs: blocks of the decomposition (0: one per rank)
};

// A quantity, or nothing for "none" (y: a 1D histogram, z: no third axis).
std::optional<Quantity> quantity(const std::string& name, const std::string& option) {
  if (name == "none") return std::nullopt;
  return registry::quantity_named(name, option);
}

stats::HistogramRequest make_request(const HistState& st) {
  stats::HistogramRequest r;
  const auto x = quantity(st.x, "--x");
  if (!x) throw Error("", "--x", "expected value, gradmag, d2 or cov");
  r.x = *x;
  r.y = quantity(st.y, "--y");
  r.z = quantity(st.z, "--z");
  std::string b = st.bins;
  for (char& c : b)
    if (c == 'x' || c == 'X' || c == ',') c = ' ';
  std::istringstream ss(b);
  std::vector<int> bins;
  for (int v; ss >> v;) bins.push_back(v);
  if (bins.empty() || bins.size() > 3 || !ss.eof())
    throw Error("", "--bins", "expected NX, NXxNY or NXxNYxNZ, got '" + st.bins + "'");
  r.bins_x = bins[0];
  r.bins_y = bins.size() > 1 ? bins[1] : bins[0];
  r.bins_z = bins.size() > 2 ? bins[2] : 128;
  r.range_x = hist::parse_range(st.range_x, "--range-x");
  r.range_y = hist::parse_range(st.range_y, "--range-y");
  r.range_z = hist::parse_range(st.range_z, "--range-z");
  r.estimator = to_estimator(st.stats);
  r.time_step = st.time;
  r.all_steps = st.all_steps;
  return r;
}

std::string title_of(const stats::HistogramRequest& r, const stats::HistogramResult& res,
                     const std::string& file) {
  const stats::EstimatorOptions& e = r.estimator;
  std::string t = std::filesystem::path(file).filename().string() + ": ";
  for (std::size_t a = 0; a < res.histogram.axes.size(); ++a)
    t += (a ? " x " : "") + std::string(quantity_name(res.histogram.axes[a].quantity));
  // value × cov: x is each sample's mean over time (METHODS.md §6).
  if (r.y == Quantity::cov) t += " (value: mean over time)";
  if (!res.gradient.empty()) {
    t += " (" + res.gradient;
    if (e.neighbourhood != deriv::NeighbourhoodKind::knn && res.gradient.rfind("knn", 0) == 0)
      t += e.neighbourhood == deriv::NeighbourhoodKind::ring1 ? ", 1-ring" : ", 2-ring";
    if (r.x == Quantity::d2 || r.y == Quantity::d2 || r.z == Quantity::d2)
      for (const auto& d : deriv::second_derivative_registry())
        if (d.id == e.second) t += ", f'' " + std::string(d.name);
    t += ")";
  }
  if (e.smooth_levels > 0) t += ", smoothed " + std::to_string(e.smooth_levels) + "x";
  if (res.outliers > 0) t += ", " + std::to_string(res.outliers) + " outliers dropped";
  return t;
}

nlohmann::json summary(const stats::HistogramResult& res, double read_s, double write_s) {
  nlohmann::json j;
  const auto& h = res.histogram;
  j["samples"] = h.samples;
  j["outliers"] = res.outliers;
  j["degenerate"] = res.degenerate;
  j["widened"] = res.widened;
  j["out_of_range"] = h.out_of_range;
  j["nonfinite"] = h.nonfinite;
  j["undefined_cov"] = res.undefined_cov;
  j["axes"] = nlohmann::json::array();
  j["bins"] = nlohmann::json::array();
  for (const auto& a : h.axes) {
    j["axes"].push_back(quantity_name(a.quantity));
    j["bins"].push_back(a.bins);
  }
  j["range_x"] = {h.axes[0].min, h.axes[0].max};
  j["range_y"] = h.axes.size() > 1 ? nlohmann::json{h.axes[1].min, h.axes[1].max} : nlohmann::json(nullptr);
  if (h.axes.size() > 2) j["range_z"] = {h.axes[2].min, h.axes[2].max};
  // Where the robust rule cut a tail: the data's extent, and the samples beyond the last
  // axis (drawn as the picture's overflow and underflow rows).
  j["clipped"] = nlohmann::json::array();
  for (std::size_t a = 0; a < h.axes.size(); ++a)
    if (h.axes[a].clipped) {
      j["clipped"].push_back(std::string(1, "xyz"[a]));
      j[std::string("exact_range_") + "xyz"[a]] = {h.axes[a].exact_min, h.axes[a].exact_max};
    }
  j["overflow"] = h.overflow_total();
  j["underflow"] = h.underflow_total();
  j["gradient"] = res.gradient;
  j["fused"] = res.fused;
  if (res.dynamics)
    j["dynamics"] = {{"static", res.dynamics->is_static},
                     {"measure", "largest total-variation distance between consecutive rows"},
                     {"value", res.dynamics->max_row_distance},
                     {"threshold", res.dynamics->threshold}};
  j["timings"] = {{"read", read_s},
                  {"smooth", res.timings.smooth},
                  {"derivatives", res.timings.derivatives},
                  {"histogram", res.timings.histogram},
                  {"write", write_s},
                  {"compute", res.timings.compute()}};
  return j;
}

// For the stderr line: ", the gradmag axis's tail cut at [0, 43] of [0, 168.3] (--range-y
// exact), 20 in the edge rows".
std::string clipped_note(const hist::Histogram& h) {
  std::string note;
  for (std::size_t a = 0; a < h.axes.size(); ++a) {
    const hist::Axis& ax = h.axes[a];
    if (!ax.clipped) continue;
    char buf[160];
    std::snprintf(buf, sizeof buf, ", the %s axis's tail cut at [%.4g, %.4g] of [%.4g, %.4g] (--range-%c exact)",
                  quantity_name(ax.quantity), ax.min, ax.max, ax.exact_min, ax.exact_max, "xyz"[a]);
    note += buf;
  }
  if (!h.overflow.empty() || !h.underflow.empty())
    note += ", " + std::to_string(h.overflow_total() + h.underflow_total()) + " in the edge rows";
  return note;
}

// What a distributed run did (docs/DISTRIBUTED.md): the keys of both kinds of data, then a
// grid's ghost layers or a mesh's ghosts.
nlohmann::json distributed_summary(const dist::Report& r, const std::string& access) {
  return {{"ranks", r.ranks},
          {"blocks", r.blocks},
          {"access", access},
          {"nodes_read", r.nodes_read},
          {"passes", r.passes},
          {"kept", r.kept},
          {"reduction_rounds", r.reduction_rounds},
          {"reduction_bytes", r.reduction_bytes},
          {"all_reduces", r.all_reduces},
          {"all_reduce_bytes", r.all_reduce_bytes},
          {"seconds", r.seconds},
          {"peak_rank_bytes", r.peak_rank_bytes}};
}
nlohmann::json distributed_summary(const dist::Report& r, const dist::GridSource& source) {
  nlohmann::json j = distributed_summary(r, source.access);
  j["ghost_layers"] = r.ghost_layers;
  return j;
}
nlohmann::json distributed_summary(const dist::Report& r, const dist::MeshSource& source) {
  nlohmann::json j = distributed_summary(r, source.access);
  j["kd_rounds"] = r.kd_rounds;
  j["ghost_points"] = r.ghost_points;
  j["ghost_cells"] = r.ghost_cells;
  j["ghost_bytes"] = r.ghost_bytes;
  j["ill_conditioned"] = r.ill_conditioned;
  return j;
}

}  // namespace

void register_hist(CLI::App& app, const GlobalOptions& global) {
  auto st = std::make_shared<HistState>();
  CLI::App* cmd = app.add_subcommand("hist", "Histograms of value, |∇f|, f'' or CoV as pictures and counts");
  cmd->add_option("FILE", st->inputs, "Input file or folder (DICOM series, OpenFOAM case), pattern or list of files (a time series)")->required();
  add_input_options(cmd, st->in);
  cmd->add_option("--x", st->x, registry::summary("x"))->capture_default_str();
  cmd->add_option("--y", st->y, registry::summary("y"))->capture_default_str();
  cmd->add_option("--z", st->z, registry::summary("z"))->capture_default_str();
  cmd->add_option("--bins", st->bins, registry::summary("bins") + ", e.g. 512x512")->capture_default_str();
  for (const auto& [flag, option, target] : {std::tuple{"--range-x", "range_x", &st->range_x},
                                             std::tuple{"--range-y", "range_y", &st->range_y},
                                             std::tuple{"--range-z", "range_z", &st->range_z}})
    cmd->add_option(flag, *target, registry::summary(option));
  add_stats_options(cmd, st->stats);
  cmd->add_option("--outlier", st->stats.outlier, registry::summary("outlier"));
  auto* t = cmd->add_option("--time", st->time, registry::summary("step") + " (default 0)");
  cmd->add_flag("--all-steps", st->all_steps, registry::summary("all_steps"))->excludes(t);
  cmd->add_flag("--linear", st->linear, "Linear counts in the picture (default log(1 + count))");
  cmd->add_option("-o,--output", st->output, "Picture (.png)")->required();
  cmd->add_option("--counts", st->counts, "Also write the raw counts (.nrrd or .csv)");
  cmd->add_flag("--json", st->json, "Print a JSON summary (samples, outliers, ranges, timings)");
  cmd->add_option("--blocks", st->blocks,
                  "Under mpirun: blocks of the grid's decomposition (default one per rank; more "
                  "blocks than ranks bound each block's memory)")
      ->check(CLI::PositiveNumber);
  cmd->callback([st, &global] {
    if (std::filesystem::path(st->output).extension() != ".png")
      throw Error("", "--output", "expected a .png file, got '" + st->output + "'");
    const stats::HistogramRequest request = make_request(*st);
    auto t0 = std::chrono::steady_clock::now();
    stats::HistogramResult res;
    double read_s = 0;
    std::optional<nlohmann::json> distributed;
    const auto sphere_n = synthetic_sphere(st->inputs);
    if (dist::launched_by_mpi()) {
      // Every rank reads its blocks; rank 0 writes what the serial command writes.
      const auto source = distributed_source(st->inputs, st->in);
      dist::Report report;
      res = std::visit([&](const auto& s) { return dist::histogram(s, request, {.blocks = st->blocks}, &report); },
                       source);
      if (dist::rank() != 0) return;
      distributed = std::visit([&](const auto& s) { return distributed_summary(report, s); }, source);
    } else {
      const auto session = Session::open(sphere_n ? synth::sphere_grid({}, *sphere_n)
                                                  : read_input(st->inputs, st->in, global.quiet));
      read_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      Progress p("computing the histogram", global.quiet);
      res = session->histogram(request);
    }
    t0 = std::chrono::steady_clock::now();
    const Rgb8Image img = picture::render_histogram(
        res.histogram, {.log_counts = !st->linear, .title = title_of(request, res, st->inputs.front())});
    picture::write_png(img, st->output);
    if (!st->counts.empty()) picture::write_counts(res.histogram, st->counts);
    const double write_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (st->json) {
      nlohmann::json j = summary(res, read_s, write_s);
      if (distributed) j["distributed"] = *distributed;
      std::cout << j.dump(2) << "\n";
    } else if (!global.quiet) {
      std::cerr << "volsig: wrote " << st->output << " (" << res.histogram.samples << " samples"
                << clipped_note(res.histogram)
                << (res.outliers ? ", " + std::to_string(res.outliers) + " outliers dropped" : "")
                << (res.widened ? ", " + std::to_string(res.widened) + " fits on the mesh's ring" : "")
                << (res.degenerate ? ", " + std::to_string(res.degenerate) + " degenerate neighbourhoods" : "")
                << ")\n";
    }
  });
}

}  // namespace volsig::cli
