// SPDX-License-Identifier: MIT
#pragma once
// Shared by all test executables: where the real data is, temporary folders, running
// the volsig CLI and Debian's /usr/bin/python3 (which has python3-vtk9 and numpy).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace volsig::test {

namespace fs = std::filesystem;

// The repository root of the tree this test was built from.
fs::path source_dir();
// The volsig CLI built with this test.
const std::string& cli_path();
// ../shared/data relative to the repository root; empty when absent (a user's clone).
fs::path shared_data();
// GTEST_SKIP()s the calling test with a clear message when ../shared/data is absent.
#define VOLSIG_REQUIRE_SHARED_DATA()                                                   \
  do {                                                                                 \
    if (::volsig::test::shared_data().empty())                                         \
      GTEST_SKIP() << "../shared/data is absent (a user's clone): real-data test skipped"; \
  } while (0)

// A fresh empty folder under the build's temp area, removed when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

struct RunResult {
  int exit_code = -1;
  std::string out, err;
  long max_rss_kb = 0;  // peak resident memory of the child (getrusage via wait4)
};
// Runs a program with arguments (no shell), capturing stdout and stderr.
RunResult run(const std::vector<std::string>& argv, const std::string& stdin_text = {});
// Runs the volsig CLI built with this test.
RunResult run_cli(const std::vector<std::string>& args);
// Runs Debian's python3 (python3-vtk9, numpy) on a script given as text.
RunResult run_python(const std::string& script, const std::vector<std::string>& args = {});
bool python_vtk_available();
#define VOLSIG_REQUIRE_PYTHON_VTK()                                                    \
  do {                                                                                 \
    if (!::volsig::test::python_vtk_available())                                       \
      GTEST_SKIP() << "/usr/bin/python3 with python3-vtk9 is absent";                   \
  } while (0)

// True in the ASan/UBSan build, where memory figures are not the program's own.
constexpr bool kSanitized =
#ifdef VOLSIG_SANITIZED
    true;
#else
    false;
#endif

std::string read_text(const fs::path& p);
void write_text(const fs::path& p, const std::string& text);
void write_bytes(const fs::path& p, const std::vector<unsigned char>& bytes);

}  // namespace volsig::test
