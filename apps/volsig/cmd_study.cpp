// SPDX-License-Identifier: MIT
// volsig study sphere -o DIR: the sampling and reconstruction study of METHODS.md §9–§10
// as a report folder: index.html, summary.json and images/ (docs/STUDY.md).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "cli_common.hpp"
#include "volsig/error.hpp"
#include "volsig/io.hpp"
#include "volsig/report.hpp"
#include "volsig/study.hpp"

namespace volsig::cli {

namespace {

namespace fs = std::filesystem;

struct StudyState {
  std::string subject;
  std::string output;
  bool quick = false;
  std::uint64_t seed = 1;
  std::string only;
  std::string data, real, real_mesh, reference_case;
  int bins = 0;  // 0: 512, or 256 with --quick
};

// "1,5" / "1 5" → {1, 5}; every entry an integer section number 1..11.
std::vector<int> parse_sections(const std::string& text) {
  std::string t = text;
  for (char& c : t)
    if (c == ',') c = ' ';
  std::istringstream in(t);
  std::vector<int> sections;
  for (std::string word; in >> word;) {
    std::size_t used = 0;
    int n = 0;
    try {
      n = std::stoi(word, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != word.size() || n < 1 || n > 11)
      throw Error("", "--only", "expected section numbers 1 to 11 (e.g. 1,5), got '" + word + "'");
    sections.push_back(n);
  }
  if (sections.empty()) throw Error("", "--only", "expected section numbers 1 to 11 (e.g. 1,5)");
  return sections;
}

// The shared data folder: $VOLSIG_DATA, else ../shared/data relative to the current
// directory; empty when neither exists.
fs::path data_folder() {
  std::error_code ec;
  if (const char* env = std::getenv("VOLSIG_DATA"); env && *env && fs::is_directory(env, ec))
    return env;
  const fs::path shared = fs::path("..") / "shared" / "data";
  if (fs::is_directory(shared, ec)) return shared;
  return {};
}

std::string default_file(const fs::path& folder, const char* relative) {
  std::error_code ec;
  if (folder.empty() || !fs::is_regular_file(folder / relative, ec)) return {};
  return (folder / relative).string();
}

void require_file(const std::string& path, const std::string& option) {
  std::error_code ec;
  if (!path.empty() && !fs::is_regular_file(path, ec) && !io::is_dataset_folder(path))
    throw Error(path, option, "no such file");
}

// One updating line on stderr: "study: <stage> [NN%] 12.3 s", cleared when done.
class StageLine {
 public:
  explicit StageLine(bool quiet) : on_(!quiet && ::isatty(2)), start_(clock::now()) {}
  ~StageLine() {
    if (shown_) std::fprintf(stderr, "\r\033[K");
  }
  StageLine(const StageLine&) = delete;
  StageLine& operator=(const StageLine&) = delete;
  void show(const std::string& stage, double fraction) {
    if (!on_) return;
    const int percent = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 100.0 + 0.5);
    const double s = std::chrono::duration<double>(clock::now() - start_).count();
    std::fprintf(stderr, "\rstudy: %s [%d%%] %.1f s\033[K", stage.c_str(), percent, s);
    std::fflush(stderr);
    shown_ = true;
  }

 private:
  using clock = std::chrono::steady_clock;
  bool on_;
  bool shown_ = false;
  clock::time_point start_;
};

void run(const StudyState& st, bool quiet) {
  if (st.subject.empty() && st.data.empty())
    throw Error("", "SUBJECT", "expected 'sphere' (or --data FILE)");
  if (!st.subject.empty() && st.subject != "sphere")
    throw Error("", "SUBJECT", "unknown study subject '" + st.subject + "': expected 'sphere'");
  if (st.bins != 0 && (st.bins < 16 || st.bins > hist::kMaxBins))
    throw Error("", "--bins", "expected 16 ≤ N ≤ " + std::to_string(hist::kMaxBins));
  std::error_code ec;
  if (fs::exists(st.output, ec) && !fs::is_directory(st.output, ec))
    throw Error(st.output, "--output", "exists and is not a folder");

  study::StudyOptions options;
  options.quick = st.quick;
  options.seed = st.seed;
  if (!st.only.empty()) options.only = parse_sections(st.only);
  options.bins = st.bins;  // 0: the library's default for the mode
  options.data_file = st.data;
  require_file(st.data, "--data");
  const fs::path folder = data_folder();
  options.real_data = !st.real.empty() ? st.real : default_file(folder, "tooth/tooth.nrrd");
  options.real_mesh = !st.real_mesh.empty() ? st.real_mesh : default_file(folder, "loxpost_tets/post.vtk");
  require_file(options.real_data, "--real");
  require_file(options.real_mesh, "--real-mesh");
  options.reference_case = !st.reference_case.empty()
                               ? st.reference_case
                               : default_file(folder, "openfoam_flange/flange.foam");
  require_file(options.reference_case, "--reference-case");

  study::StudyResult result;
  {
    StageLine line(quiet);
    options.progress = [&line](const std::string& stage, double fraction) { line.show(stage, fraction); };
    result = study::run_study(options);
    line.show("writing the report", 1.0);
    study::write_report(result, st.output);
  }
  if (!quiet)
    std::cerr << "volsig: study of " << result.subject << ": " << result.sections.size()
              << " sections in " << static_cast<int>(result.seconds + 0.5) << " s\n";
  std::cout << (fs::path(st.output) / "index.html").string() << "\n";
}

}  // namespace

void register_study(CLI::App& app, const GlobalOptions& global) {
  auto st = std::make_shared<StudyState>();
  CLI::App* cmd = app.add_subcommand(
      "study", "The sampling and reconstruction study (blurred sphere) as an HTML report");
  cmd->add_option("SUBJECT", st->subject, "What to study: sphere (may be left out with --data)");
  cmd->add_option("-o,--output", st->output, "Report folder (index.html, summary.json, images/)")
      ->required();
  cmd->add_flag("--quick", st->quick, "Smaller sizes: finishes in under a minute");
  cmd->add_option("--seed", st->seed, "Random seed (the study is deterministic for a seed)")
      ->capture_default_str();
  cmd->add_option("--only", st->only, "Run only these sections, e.g. 1,5 (1 to 11)");
  cmd->add_option("--data", st->data, "Run sections 5-9 on this dataset instead of the sphere");
  cmd->add_option("--real", st->real,
                  "Real dataset for sections 8-9 (default: $VOLSIG_DATA or ../shared/data tooth/tooth.nrrd)");
  cmd->add_option("--real-mesh", st->real_mesh,
                  "Real mesh for section 9 (default: $VOLSIG_DATA or ../shared/data loxpost_tets/post.vtk)");
  cmd->add_option("--reference-case", st->reference_case,
                  "OpenFOAM case with gradTx/gradTy/gradTz for section 11 (default: $VOLSIG_DATA or "
                  "../shared/data openfoam_flange/flange.foam)");
  cmd->add_option("--bins", st->bins, "Histogram bins per axis (default 512, 256 with --quick)");
  cmd->callback([st, &global] { run(*st, global.quiet); });
}

}  // namespace volsig::cli
