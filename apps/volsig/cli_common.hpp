// SPDX-License-Identifier: MIT
#pragma once
// Shared by the subcommands: input options, progress display, JSON output helpers.
// The CLI is a thin client of the library: it parses options, calls volsig::, prints.
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <optional>
#include <string>
#include <thread>
#include <variant>

#include "volsig/dist.hpp"
#include "volsig/io.hpp"

namespace volsig::cli {

// Options every command that reads a file accepts.
struct InputOptions {
  std::string array;       // --array NAME
  std::string q_file;      // --q FILE (PLOT3D solution)
  std::string max_memory;  // --max-memory 8G (empty: the available memory)
  std::string dims;        // --dims 64x64x93 (makes the input a headerless raw volume)
  std::string type = "uint8";
  std::string endian = "little";
  std::string spacing;     // --spacing 1,1,2.5 (raw volumes)
  std::uint64_t header_bytes = 0;
};
void add_input_options(CLI::App* cmd, InputOptions& in);
io::ReadOptions to_read_options(const InputOptions& in);

// The files the inputs name, as read_input takes them: one file, a printf pattern of a
// series ("step_%03d.vti", expanded), or several files (for the distributed readers).
std::vector<std::filesystem::path> input_files(const std::vector<std::string>& inputs);

// "synth:sphere:N": the blurred sphere on an N³ grid, made where it is used (under mpirun
// box by box, so that no process holds it whole); nullopt for other inputs.
std::optional<std::int64_t> synthetic_sphere(const std::vector<std::string>& inputs);
// The inputs as a distributed run reads them: the synthetic sphere, the files of a grid
// (a series), or a mesh file.
std::variant<dist::GridSource, dist::MeshSource> distributed_source(const std::vector<std::string>& inputs,
                                                                    const InputOptions& in);
// The same for a command that runs distributed on grids only (Error for a mesh).
dist::GridSource distributed_grid(const std::vector<std::string>& inputs, const InputOptions& in,
                                  const std::string& command);

// Reads a file, a file pattern ("step_%03d.vti") or several files as one series.
Dataset read_input(const std::vector<std::string>& inputs, const InputOptions& in,
                   bool quiet);

// Parses "64x64x93" / "64,64,93" / "64 64 93" into three numbers; throws Error(option,..).
std::array<double, 3> parse_triple(const std::string& text, const std::string& option);

// Shows "label … 3.2 s" on stderr for steps longer than a second, only when stderr is a
// terminal and --quiet is off. The library reports no progress itself, so this shows
// elapsed time; it is cleared when the step ends.
class Progress {
 public:
  Progress(std::string label, bool quiet);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

 private:
  std::string label_;
  std::atomic<bool> done_{false};
  std::thread thread_;
  bool shown_ = false;
};

// Global flags (--quiet) as parsed by main.
struct GlobalOptions {
  bool quiet = false;
};

void register_info(CLI::App& app, const GlobalOptions& global);
void register_convert(CLI::App& app, const GlobalOptions& global);
void register_synth(CLI::App& app, const GlobalOptions& global);
void register_demo(CLI::App& app, const GlobalOptions& global);
void register_hist(CLI::App& app, const GlobalOptions& global);
void register_arcs(CLI::App& app, const GlobalOptions& global);
void register_simplify(CLI::App& app, const GlobalOptions& global);
void register_derive(CLI::App& app, const GlobalOptions& global);
void register_smooth(CLI::App& app, const GlobalOptions& global);
void register_study(CLI::App& app, const GlobalOptions& global);
void register_tf(CLI::App& app, const GlobalOptions& global);
void register_render(CLI::App& app, const GlobalOptions& global);  // render, animate
void register_methods(CLI::App& app, const GlobalOptions& global);
void register_serve(CLI::App& app, const GlobalOptions& global);

}  // namespace volsig::cli
