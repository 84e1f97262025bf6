// SPDX-License-Identifier: MIT
// An output is all or nothing, even when volsig is stopped in the middle of writing it by
// SIGINT (Ctrl-C) or SIGTERM (a batch system's kill): the target is never partial and
// the temporary it was being written under is removed (volsig::AtomicFile and the CLI's
// signal handler). Each run is stopped once its temporary exists on disk, i.e. while the
// writer is writing; runs stopped at other moments must leave either nothing or the
// complete file, byte for byte.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "support/test_support.hpp"

extern char** environ;

namespace volsig {
namespace {

using test::run_cli;
using test::TempDir;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

pid_t spawn_cli(const std::vector<std::string>& args) {
  std::vector<std::string> argv{test::cli_path()};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> c;
  for (auto& a : argv) c.push_back(a.data());
  c.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  if (posix_spawn(&pid, c[0], &fa, nullptr, c.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

// The exit code, or 128 + the signal that ended the child without its handler.
int wait_for(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::vector<fs::path> temporaries(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".volsig-tmp-") != std::string::npos) out.push_back(e.path());
  return out;
}

// Polls until a temporary exists (true) or the child has ended (false).
bool temporary_appears(const fs::path& dir, pid_t pid) {
  const auto limit = Clock::now() + std::chrono::minutes(5);
  while (Clock::now() < limit) {
    if (!temporaries(dir).empty()) return true;
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      // Ended before writing: put the status back for wait_for's caller by failing here.
      ADD_FAILURE() << "the command ended before its temporary appeared";
      return false;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return false;
}

struct Outcome {
  int mid_write_stops = 0;  // runs stopped with the temporary on disk and no target
};

// Runs `args` (which write `target` in `dir`) and stops each run with `sig`: once as soon
// as the temporary exists, and at evenly spread moments of a full run.
void stop_and_check(const std::vector<std::string>& args, const fs::path& dir, const fs::path& target,
                    const std::string& complete, Outcome& outcome) {
  for (int sig : {SIGINT, SIGTERM}) {
    const pid_t pid = spawn_cli(args);
    ASSERT_GT(pid, 0);
    if (!temporary_appears(dir, pid)) {
      wait_for(pid);
      continue;
    }
    ::kill(pid, sig);
    EXPECT_EQ(wait_for(pid), 128 + sig) << "the handler exits with 128 + the signal";
    EXPECT_TRUE(temporaries(dir).empty()) << "signal " << sig << " left a temporary";
    if (fs::exists(target)) {
      // The write had finished between the check and the signal: it must be whole.
      EXPECT_EQ(test::read_text(target), complete) << "signal " << sig << " left a partial file";
      fs::remove(target);
    } else {
      ++outcome.mid_write_stops;
    }
  }
}

void stop_at_spread_moments(const std::vector<std::string>& args, const fs::path& dir,
                            const fs::path& target, const std::string& complete, double full_seconds) {
  for (int i = 1; i <= 6; ++i) {
    const pid_t pid = spawn_cli(args);
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::duration<double>(full_seconds * i / 6.0));
    ::kill(pid, i % 2 ? SIGTERM : SIGINT);
    const int code = wait_for(pid);
    EXPECT_TRUE(code == 0 || code == 128 + SIGINT || code == 128 + SIGTERM) << code;
    EXPECT_TRUE(temporaries(dir).empty()) << "stopped at " << i << "/6 of a run: a temporary is left";
    if (fs::exists(target)) {
      EXPECT_EQ(test::read_text(target), complete) << "stopped at " << i << "/6: a partial file";
      fs::remove(target);
    }
  }
}

void check_command(const std::vector<std::string>& args, const fs::path& dir, const fs::path& target) {
  const auto start = Clock::now();
  ASSERT_EQ(run_cli(args).exit_code, 0);
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  const std::string complete = test::read_text(target);
  ASSERT_FALSE(complete.empty());
  fs::remove(target);
  Outcome outcome;
  stop_and_check(args, dir, target, complete, outcome);
  EXPECT_GE(outcome.mid_write_stops, 1) << "no run was stopped while writing: the test tested nothing";
  stop_at_spread_moments(args, dir, target, complete, seconds);
}

TEST(InterruptedWrites, ConvertLeavesNoPartialFile) {
  TempDir in, out;
  const auto source = (in / "sphere.nrrd").string();
  ASSERT_EQ(run_cli({"synth", "sphere", "--grid", "160", "-o", source, "-q"}).exit_code, 0);
  const fs::path target = out / "sphere.vti";
  check_command({"convert", source, "-o", target.string(), "-q"}, out.path(), target);
}

TEST(InterruptedWrites, TfBakeLeavesNoPartialFile) {
  TempDir in, out;
  const auto doc = (in / "tf.json").string();
  ASSERT_EQ(run_cli({"tf", "new", "--space", "value-gradmag", "-o", doc, "-q"}).exit_code, 0);
  const fs::path target = out / "table.nrrd";
  check_command({"tf", "bake", doc, "--size", "2048x2048", "-o", target.string(), "-q"}, out.path(), target);
}

}  // namespace
}  // namespace volsig
