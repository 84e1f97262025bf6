// SPDX-License-Identifier: MIT
// volsig: dispatches to one subcommand per file (cmd_*.cpp). Exit codes: 0 success,
// 2 bad usage or bad input (one line "volsig: error: ..." on stderr), 1 internal error.
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <iostream>

#include "cli_common.hpp"
#include "field_flags.hpp"
#include "volsig/atomic_file.hpp"
#include "volsig/dist.hpp"
#include "volsig/error.hpp"

namespace {

extern "C" void on_signal(int sig) {
  volsig::remove_pending_temporaries();  // no partial outputs after Ctrl-C
  static const char msg[] = "\nvolsig: interrupted\n";
  [[maybe_unused]] auto n = ::write(2, msg, sizeof msg - 1);
  ::_exit(128 + sig);
}

int fail(int code, const std::string& message) {
  // One line, whatever the message contained.
  std::string line = message;
  for (char& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  // Under mpirun every rank meets the same error (dist.hpp agrees on it): rank 0 says it.
  if (volsig::dist::rank() == 0) std::cerr << "volsig: error: " << line << "\n";
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  // Under an MPI launcher: MPI for the life of main (finalised after the last command).
  const volsig::dist::World world(argc, argv);

  CLI::App app{"volsig: transfer-function design from function statistics of volume data"};
  app.set_version_flag("--version", std::string("volsig ") + VOLSIG_VERSION);
  app.require_subcommand(1);
  app.fallthrough();  // --quiet is accepted after the subcommand too (inherited)
  volsig::cli::GlobalOptions global;
  app.add_flag("-q,--quiet", global.quiet, "No progress display on stderr");

  volsig::cli::register_info(app, global);
  volsig::cli::register_convert(app, global);
  volsig::cli::register_synth(app, global);
  volsig::cli::register_hist(app, global);
  volsig::cli::register_arcs(app, global);
  volsig::cli::register_simplify(app, global);
  volsig::cli::register_derive(app, global);
  volsig::cli::register_smooth(app, global);
  volsig::cli::register_demo(app, global);
  volsig::cli::register_study(app, global);
  volsig::cli::register_tf(app, global);
  volsig::cli::register_render(app, global);
  volsig::cli::register_methods(app, global);
  volsig::cli::register_serve(app, global);
  // Only hist, derive and render run distributed: under mpirun with several ranks the
  // other commands would each do the whole work once per rank.
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    if (sub->get_name() != "hist" && sub->get_name() != "derive" && sub->get_name() != "render")
      sub->preparse_callback([name = sub->get_name()](std::size_t) {
        if (volsig::dist::ranks() > 1)
          throw volsig::Error("", "", "volsig " + name +
                                          " does not run distributed; run it without mpirun (volsig hist, derive "
                                          "and render do)");
      });

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(2, e.what() + std::string(" (see volsig --help)"));
  } catch (const volsig::Error& e) {
    return fail(2, volsig::cli::with_flag(e).what());  // library fields → this CLI's flags
  } catch (const std::bad_alloc&) {
    return fail(1, "out of memory");
  } catch (const std::exception& e) {
    return fail(1, std::string("internal error: ") + e.what());
  }
  return 0;
}
