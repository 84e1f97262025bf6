// SPDX-License-Identifier: MIT
// volsig convert IN -o OUT: any readable format to any writable one. A structured grid
// written as .vtu/.off is tetrahedralised; a series goes to a pattern or a .pvd.
#include <iostream>

#include "cli_common.hpp"
#include "volsig/error.hpp"

namespace volsig::cli {

void register_convert(CLI::App& app, const GlobalOptions& global) {
  struct State {
    std::vector<std::string> inputs;
    std::string output;
    InputOptions in;
    std::size_t step = 0;
    bool no_compress = false;
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd = app.add_subcommand(
      "convert", "Convert between formats (.nrrd .vti .vtu .off; series: pattern with %03d or .pvd)");
  cmd->add_option("IN", st->inputs, "Input file or folder (DICOM series, OpenFOAM case), pattern or list of files")->required();
  cmd->add_option("-o,--output", st->output, "Output file (pattern with %03d or .pvd for every step)")
      ->required();
  add_input_options(cmd, st->in);
  cmd->add_option("--step", st->step, "Time step to write to a single-step output (default 0)");
  cmd->add_flag("--no-compress", st->no_compress, "Write uncompressed data");
  cmd->callback([st, &global] {
    const Dataset data = read_input(st->inputs, st->in, global.quiet);
    io::WriteOptions w;
    w.compress = !st->no_compress;
    Progress progress("writing " + st->output, global.quiet);
    const bool series = st->output.find('%') != std::string::npos ||
                        std::filesystem::path(st->output).extension() == ".pvd";
    if (series) {
      io::write_series(data, st->output, w);
    } else {
      if (st->step >= data.steps.size())
        throw Error("", "--step", "expected a step below " + std::to_string(data.steps.size()) +
                                      ", got " + std::to_string(st->step));
      w.step = st->step;
      io::write(data, st->output, w);
    }
    if (!global.quiet) std::cerr << "volsig: wrote " << st->output << "\n";
  });
}

}  // namespace volsig::cli
