// SPDX-License-Identifier: MIT
// volsig info FILE [--json]: kind, sizes, bounds, spacing, scalar, range, steps, edges.
#include <cmath>
#include <iomanip>
#include <iostream>

#include "cli_common.hpp"
#include "volsig/summary.hpp"

namespace volsig::cli {

namespace {

void print_text(const DatasetSummary& s, const std::string& file) {
  auto& o = std::cout;
  o << std::setprecision(7);
  const auto row = [&](const char* key) -> std::ostream& {
    return o << std::left << std::setw(12) << key;
  };
  row("file") << file << "\n";
  row("kind") << kind_name(s.kind) << "\n";
  if (s.dims) row("dims") << (*s.dims)[0] << " x " << (*s.dims)[1] << " x " << (*s.dims)[2] << "\n";
  row("points") << s.points << "\n";
  row(s.dims ? "cells" : "tetrahedra") << s.cells << "\n";
  if (s.spacing) row("spacing") << (*s.spacing)[0] << " " << (*s.spacing)[1] << " " << (*s.spacing)[2] << "\n";
  if (s.origin) row("origin") << (*s.origin)[0] << " " << (*s.origin)[1] << " " << (*s.origin)[2] << "\n";
  if (s.direction && *s.direction != std::array<double, 9>{1, 0, 0, 0, 1, 0, 0, 0, 1}) {
    const auto& m = *s.direction;
    row("direction") << m[0] << " " << m[3] << " " << m[6] << ", " << m[1] << " " << m[4] << " "
                     << m[7] << ", " << m[2] << " " << m[5] << " " << m[8] << " (axes)\n";
  }
  row("bounds") << "[" << s.bounds[0] << ", " << s.bounds[1] << "] x [" << s.bounds[2] << ", "
                << s.bounds[3] << "] x [" << s.bounds[4] << ", " << s.bounds[5] << "]\n";
  row("array") << s.array << " (" << scalar_type_name(s.original_type)
               << (s.association == Association::point ? ", point data" : ", cell data averaged to points")
               << ")\n";
  row("range") << s.range.min << " .. " << s.range.max << "  (mean " << s.range.mean << ")\n";
  if (s.original_type != ScalarType::f32)
    row("original") << s.original_range.min << " .. " << s.original_range.max << "\n";
  row("nonfinite") << s.range.nonfinite << (s.range.nonfinite ? " (NaN/Inf samples, excluded from ranges)" : "") << "\n";
  row("time steps") << s.time_steps;
  if (s.time_steps > 1) o << "  (t = " << s.times.front() << " .. " << s.times.back() << ")";
  o << "\n";
  row("mean edge") << s.edges.mean << "\n";
  row("max edge") << s.edges.max << "\n";
}

}  // namespace

void register_info(CLI::App& app, const GlobalOptions& global) {
  struct State {
    std::vector<std::string> inputs;
    InputOptions in;
    bool json = false;
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd = app.add_subcommand("info", "Describe a dataset: kind, sizes, bounds, scalar range, time steps, edges");
  cmd->add_option("FILE", st->inputs, "Input file or folder (DICOM series, OpenFOAM case), file pattern (step_%03d.vti) or list of files (a time series)")
      ->required();
  add_input_options(cmd, st->in);
  cmd->add_flag("--json", st->json, "Print one JSON object instead of text");
  cmd->callback([st, &global] {
    const Dataset data = read_input(st->inputs, st->in, global.quiet);
    const DatasetSummary s = summarize(data);
    const std::string file = st->inputs.size() == 1 ? st->inputs.front() : data.source;
    if (st->json)
      std::cout << summary_json(s, file) << "\n";
    else
      print_text(s, file);
  });
}

}  // namespace volsig::cli
