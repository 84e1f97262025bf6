// SPDX-License-Identifier: MIT
// volsig tf …: transfer functions. The subcommands live in cmd_tf_design.cpp
// (documents) and cmd_tf_output.cpp (tables, pictures, interchange).
#include "cli_common.hpp"
#include "tf_cli.hpp"

namespace volsig::cli {

void register_tf(CLI::App& app, const GlobalOptions& global) {
  CLI::App* tf = app.add_subcommand("tf", "Transfer functions: design, combine, key-frame, bake, plot, exchange");
  tf->require_subcommand(1);
  tf->fallthrough();
  register_tf_design(tf, global);
  register_tf_output(tf, global);
}

}  // namespace volsig::cli
