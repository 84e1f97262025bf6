// SPDX-License-Identifier: MIT
#pragma once
// Shared by the `volsig tf …` subcommands: the dataset options of commands that histogram
// a file, and parsers for sizes, lists and point pairs.
#include <CLI/CLI.hpp>

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cli_common.hpp"
#include "stats_options.hpp"
#include "volsig/session.hpp"
#include "volsig/statistics.hpp"
#include "volsig/tf.hpp"

namespace volsig::cli {

// A dataset to histogram (tf auto FILE, --over FILE, --histogram-of FILE, --from FILE):
// the file's reading options, the derivative options and the time step.
struct DataOptions {
  InputOptions in;
  StatsOptions stats;
  std::optional<std::size_t> step;
};
void add_data_options(CLI::App* cmd, DataOptions& o);
stats::HistogramRequest base_request(const DataOptions& o);
// A session over the inputs with the options' estimator (no background warm-up: a
// command computes only what it asks for).
std::unique_ptr<Session> open_session(const std::vector<std::string>& inputs, const DataOptions& o,
                                      bool quiet);

// "256", "256x128", "128x128x64" → sizes (each 1 … 4096); throws Error(option).
std::vector<int> parse_sizes(const std::string& text, const std::string& option);
// One finite number, the whole text; throws Error(option).
double parse_number(const std::string& text, const std::string& option);
// "1,0.5,2" → numbers; throws Error(option).
std::vector<double> parse_numbers(const std::string& text, const std::string& option);
// "0:0,0.5:0.8,1:1" → (x, y) pairs; throws Error(option).
std::vector<std::pair<double, double>> parse_pairs(const std::string& text, const std::string& option);
// "linear", "ease-in-out", "hold", "monotone:0:0,0.4:0.7,1:1"; validated.
tf::TransitionCurve parse_curve(const std::string& text, const std::string& option);

// Reads a TF document (the file name goes into errors).
tf::Document load_tf(const std::string& path);
// "volsig: wrote PATH (what)" on stderr unless quiet.
void report_written(const std::string& path, const std::string& what, bool quiet);

void register_tf_design(CLI::App* tf, const GlobalOptions& global);  // new auto combine keyframe range-map edit check
void register_tf_output(CLI::App* tf, const GlobalOptions& global);  // bake plot export import presets

}  // namespace volsig::cli
