// SPDX-License-Identifier: MIT
#include "cli_common.hpp"

#include <unistd.h>

#include <cstdio>
#include <sstream>

#include "volsig/error.hpp"
#include "volsig/request_options.hpp"

namespace volsig::cli {

void add_input_options(CLI::App* cmd, InputOptions& in) {
  cmd->add_option("--array", in.array, registry::summary("array") + " (default: the first scalar array)");
  cmd->add_option("--q", in.q_file, registry::summary("q_file"));
  cmd->add_option("--max-memory", in.max_memory, registry::summary("max_memory"));
  cmd->add_option("--dims", in.dims, "Read as a headerless raw volume of these sizes: NXxNYxNZ");
  cmd->add_option("--type", in.type, "Raw volume scalar type (uint8, int16, float32, ...)");
  cmd->add_option("--endian", in.endian, "Raw volume byte order: little or big")
      ->check(CLI::IsMember({"little", "big"}));
  cmd->add_option("--spacing", in.spacing, "Raw volume spacing: SX,SY,SZ");
  cmd->add_option("--header-bytes", in.header_bytes, "Raw volume: bytes to skip at the start");
}

std::array<double, 3> parse_triple(const std::string& text, const std::string& option) {
  std::string s = text;
  for (char& c : s)
    if (c == 'x' || c == 'X' || c == ',') c = ' ';
  std::istringstream ss(s);
  std::array<double, 3> v{};
  for (double& d : v)
    if (!(ss >> d)) throw Error("", option, "expected three numbers, got '" + text + "'");
  std::string rest;
  if (ss >> rest) throw Error("", option, "expected three numbers, got '" + text + "'");
  return v;
}

io::ReadOptions to_read_options(const InputOptions& in) {
  io::ReadOptions r;
  r.array = in.array;
  r.q_file = in.q_file;
  if (!in.max_memory.empty()) r.max_memory = io::parse_memory_size(in.max_memory, "--max-memory");
  if (!in.dims.empty()) {
    io::RawLayout raw;
    const auto d = parse_triple(in.dims, "--dims");
    for (int a = 0; a < 3; ++a) {
      if (d[a] < 1 || d[a] != static_cast<double>(static_cast<std::int64_t>(d[a])))
        throw Error("", "--dims", "expected three positive integers, got '" + in.dims + "'");
      raw.dims[a] = static_cast<std::int64_t>(d[a]);
    }
    const auto t = parse_scalar_type(in.type);
    if (!t) throw Error("", "--type", "unknown scalar type '" + in.type + "'");
    raw.type = *t;
    raw.endian = in.endian == "big" ? io::Endian::big : io::Endian::little;
    if (!in.spacing.empty()) {
      raw.spacing = parse_triple(in.spacing, "--spacing");
      for (double s : raw.spacing)
        if (!(s > 0)) throw Error("", "--spacing", "expected positive spacings, got '" + in.spacing + "'");
    }
    raw.header_bytes = in.header_bytes;
    r.raw = raw;
  } else if (!in.spacing.empty()) {
    throw Error("", "--spacing", "only applies to raw volumes (give --dims and --type too)");
  }
  return r;
}

Dataset read_input(const std::vector<std::string>& inputs, const InputOptions& in, bool quiet) {
  const io::ReadOptions options = to_read_options(in);
  if (inputs.empty()) throw Error("", "FILE", "expected an input file");
  Progress progress("reading " + inputs.front(), quiet);
  return io::read_inputs(inputs, options);
}

std::vector<std::filesystem::path> input_files(const std::vector<std::string>& inputs) {
  if (inputs.size() == 1 && inputs[0].find('%') != std::string::npos && !std::filesystem::exists(inputs[0]))
    return io::expand_pattern(inputs[0]);
  return {inputs.begin(), inputs.end()};
}

std::optional<std::int64_t> synthetic_sphere(const std::vector<std::string>& inputs) {
  static const std::string prefix = "synth:sphere:";
  if (inputs.size() != 1 || inputs[0].rfind(prefix, 0) != 0) return std::nullopt;
  const std::string n = inputs[0].substr(prefix.size());
  std::size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(n, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != n.size() || v < 2) throw Error("", "FILE", "expected synth:sphere:N with N ≥ 2, got '" + inputs[0] + "'");
  return v;
}

std::variant<dist::GridSource, dist::MeshSource> distributed_source(const std::vector<std::string>& inputs,
                                                                    const InputOptions& in) {
  if (const auto n = synthetic_sphere(inputs)) return dist::sphere_source({}, *n);
  return dist::open_source(input_files(inputs), to_read_options(in));
}

dist::GridSource distributed_grid(const std::vector<std::string>& inputs, const InputOptions& in,
                                  const std::string& command) {
  auto source = distributed_source(inputs, in);
  if (auto* grid = std::get_if<dist::GridSource>(&source)) return std::move(*grid);
  throw Error(std::get<dist::MeshSource>(source).name, "",
              "volsig " + command + " runs distributed on grids; this file holds a tetrahedral mesh");
}

Progress::Progress(std::string label, bool quiet) : label_(std::move(label)) {
  if (quiet || !::isatty(2)) return;
  thread_ = std::thread([this] {
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    static const char spin[] = "|/-\\";
    int tick = 0;
    while (!done_.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      const double s = std::chrono::duration<double>(clock::now() - start).count();
      if (s < 1.0 || done_.load()) continue;
      std::fprintf(stderr, "\r%c %s … %.1f s ", spin[tick++ % 4], label_.c_str(), s);
      std::fflush(stderr);
      shown_ = true;
    }
  });
}

Progress::~Progress() {
  done_.store(true);
  if (thread_.joinable()) thread_.join();
  if (shown_) std::fprintf(stderr, "\r\033[K");
}

}  // namespace volsig::cli
