// SPDX-License-Identifier: MIT
#include "tf/paraview_python.hpp"

#include <cstdlib>

namespace volsig::test {

namespace {
constexpr const char* kDistPackages = "usr/lib/python3/dist-packages";

bool holds_paraview(const fs::path& dir) {
  std::error_code ec;
  return !dir.empty() && fs::is_directory(dir / "paraview", ec);
}
}  // namespace

std::string paraview_pythonpath() {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("VOLSIG_PARAVIEW_PYTHONPATH"); env && *env)
    candidates.emplace_back(env);
  candidates.push_back(fs::path("/opt/volsig/paraview-python") / kDistPackages);
  if (const char* home = std::getenv("HOME"); home && *home)
    candidates.push_back(fs::path(home) / ".cache/volsig/paraview-python" / kDistPackages);
  for (const fs::path& c : candidates)
    if (holds_paraview(c)) return c.string();
  return {};
}

RunResult run_paraview_python(const std::string& script, const std::vector<std::string>& args) {
  TempDir home;
  // run() passes its own environment on; /usr/bin/env sets the variables for the child.
  std::vector<std::string> argv{"/usr/bin/env",
                                "PYTHONPATH=" + paraview_pythonpath(),
                                "HOME=" + home.path().string(),
                                "XDG_CONFIG_HOME=" + (home.path() / ".config").string(),
                                "/usr/bin/python3",
                                "-c",
                                script};
  argv.insert(argv.end(), args.begin(), args.end());
  return run(argv);
}

}  // namespace volsig::test
