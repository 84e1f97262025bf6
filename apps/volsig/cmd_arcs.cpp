// SPDX-License-Identifier: MIT
// volsig arcs FILE: the boundaries in the value × |∇f| histogram (docs/ARCS.md), as
// lines, JSON and an overlay picture.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.hpp"
#include "stats_options.hpp"
#include "volsig/arcs.hpp"
#include "volsig/error.hpp"
#include "volsig/picture.hpp"
#include "volsig/request_options.hpp"
#include "volsig/session.hpp"
#include "volsig/statistics.hpp"

namespace volsig::cli {

namespace {

struct ArcsState {
  std::vector<std::string> inputs;
  InputOptions in;
  StatsOptions stats;
  int bins = 256;
  std::string range_y;
  std::optional<std::size_t> time;
  arcs::ArcOptions arcs;
  bool single_model = false;
  std::string output;
  bool json = false;
};

// Distinct colours for numbered arcs over viridis (which runs dark blue to yellow).
constexpr Rgb8 kArcColours[] = {{255, 64, 64},   {255, 255, 255}, {255, 140, 0},  {0, 230, 255},
                                {255, 0, 255},   {160, 255, 90},  {255, 200, 200}, {120, 160, 255}};

nlohmann::json arc_json(const arcs::Arc& a) {
  const arcs::BoundaryCurve& c = a.curve;
  nlohmann::json j = {{"v1", c.v1},
                      {"v2", c.v2},
                      {"sigma", c.sigma()},
                      {"confidence", a.confidence},
                      {"samples", a.samples},
                      {"model", std::string(arcs::model_name(c.model))},
                      {"height", c.height},
                      {"width", c.width()}};
  if (c.model == arcs::BoundaryModel::one_sided) j["sharp_side"] = c.sharp_high ? "high" : "low";
  j["residuals"] = {{"blurred_step", a.residual[0]}, {"ramp", a.residual[1]}, {"one_sided", a.residual[2]}};
  return j;
}

void run_arcs(const ArcsState& st, bool quiet) {
  if (!st.output.empty() && std::filesystem::path(st.output).extension() != ".png")
    throw Error("", "--output", "expected a .png file, got '" + st.output + "'");
  if (st.bins < 16 || st.bins > hist::kMaxBins)
    throw Error("", "--bins", "expected 16 to " + std::to_string(hist::kMaxBins) + " bins per axis");
  if (!(st.arcs.min_confidence >= 0 && st.arcs.min_confidence <= 1))
    throw Error("", "--min-confidence", "expected a fraction in [0, 1]");
  if (st.arcs.max_arcs < 1 || st.arcs.max_arcs > 64) throw Error("", "--max-arcs", "expected 1 to 64");
  stats::HistogramRequest request;
  request.x = Quantity::value;
  request.y = Quantity::gradmag;
  request.bins_x = request.bins_y = st.bins;
  request.range_y = hist::parse_range(st.range_y, "--range-y");
  request.estimator = to_estimator(st.stats);
  request.time_step = st.time;
  auto t0 = std::chrono::steady_clock::now();
  const auto session = Session::open(read_input(st.inputs, st.in, quiet));
  const double read_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  stats::HistogramResult res;
  {
    Progress p("computing the histogram", quiet);
    res = session->histogram(request);
  }
  t0 = std::chrono::steady_clock::now();
  arcs::ArcOptions options = st.arcs;
  options.fit_models = !st.single_model;
  const std::vector<arcs::Arc> found = arcs::detect_arcs(res.histogram, options);
  const double detect_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  if (!st.output.empty()) {
    picture::HistogramPictureOptions po;
    po.title = std::filesystem::path(st.inputs.front()).filename().string() + ": " + std::to_string(found.size()) +
               (found.size() == 1 ? " arc" : " arcs") + " (" + res.gradient + ")";
    for (std::size_t i = 0; i < found.size(); ++i)
      po.curves.push_back({arcs::curve_points(found[i].curve), kArcColours[i % std::size(kArcColours)],
                           std::to_string(i + 1)});
    picture::write_png(picture::render_histogram(res.histogram, po), st.output);
  }
  if (st.json) {
    nlohmann::json j;
    j["arcs"] = nlohmann::json::array();
    for (const auto& a : found) j["arcs"].push_back(arc_json(a));
    const auto& h = res.histogram;
    j["histogram"] = {{"bins", {h.axes[0].bins, h.axes[1].bins}},
                      {"range_x", {h.axes[0].min, h.axes[0].max}},
                      {"range_y", {h.axes[1].min, h.axes[1].max}},
                      {"samples", h.samples},
                      {"gradient", res.gradient}};
    j["timings"] = {{"read", read_s}, {"histogram", res.timings.compute()}, {"detect", detect_s}};
    std::cout << j.dump(2) << "\n";
    return;
  }
  for (std::size_t i = 0; i < found.size(); ++i) {
    const arcs::Arc& a = found[i];
    char line[256];
    std::snprintf(line, sizeof line, "%2zu  v1 %-10.5g v2 %-10.5g sigma %-10.4g %-13s confidence %.2f  %llu samples\n",
                  i + 1, a.curve.v1, a.curve.v2, a.curve.sigma(), std::string(arcs::model_name(a.curve.model)).c_str(),
                  a.confidence, static_cast<unsigned long long>(a.samples));
    std::cout << line;
  }
  if (!quiet)
    std::cerr << "volsig: " << found.size() << (found.size() == 1 ? " arc" : " arcs") << " above confidence "
              << options.min_confidence << (st.output.empty() ? "" : ", overlay " + st.output) << "\n";
}

}  // namespace

void register_arcs(CLI::App& app, const GlobalOptions& global) {
  auto st = std::make_shared<ArcsState>();
  CLI::App* cmd = app.add_subcommand("arcs", "Boundaries (arcs) in the value × |∇f| histogram, with their model and width");
  cmd->add_option("FILE", st->inputs, "Input file or folder (DICOM series, OpenFOAM case)")->required();
  add_input_options(cmd, st->in);
  add_stats_options(cmd, st->stats);
  cmd->add_option("--outlier", st->stats.outlier, registry::summary("outlier"));
  cmd->add_option("--bins", st->bins, "Bins per axis of the value × |∇f| histogram")->capture_default_str();
  cmd->add_option("--range-y", st->range_y, registry::summary("range_y"));
  cmd->add_option("--time", st->time, registry::summary("step") + " (default 0)");
  cmd->add_option("--min-confidence", st->arcs.min_confidence,
                  "Smallest confidence reported (the fraction of the curve's columns that support it)")
      ->capture_default_str();
  cmd->add_option("--max-arcs", st->arcs.max_arcs, "Most arcs reported")->capture_default_str();
  cmd->add_flag("--blurred-step-only", st->single_model, "Fit only the blurred-step model (no ramp or one-sided edge)");
  cmd->add_option("-o,--output", st->output, "Overlay picture (.png): the histogram with the arcs drawn and numbered");
  cmd->add_flag("--json", st->json, "Print {\"arcs\": [{v1, v2, sigma, confidence, samples, model, ...}]}");
  cmd->callback([st, &global] { run_arcs(*st, global.quiet); });
}

}  // namespace volsig::cli
