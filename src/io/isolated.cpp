// SPDX-License-Identifier: MIT
// See isolated.hpp. The child only runs the third-party reader (no TBB, no volsig
// threads): after fork() it holds one thread, and glibc's allocator is fork-safe.
#include "io/isolated.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/resource.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <cstdio>
#include <cstring>
#include <new>

#include "volsig/error.hpp"
#include "volsig/io.hpp"

// Sanitizer builds (the fuzz targets) report a child's crash as their own and write it
// down as a finding; the child must die quietly instead. Null outside them.
extern "C" void __sanitizer_set_death_callback(void (*callback)(void)) __attribute__((weak));

namespace volsig::io::detail {

namespace {

constexpr int kOutOfMemory = 3;  // the child's exit status when the reader ran out of memory

// This process's data memory, as RLIMIT_DATA counts it (VmData of /proc/self/status:
// the heap and private writable mappings); 0 when unknown.
std::uint64_t data_bytes_now() {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (f == nullptr) return 0;
  char line[256];
  unsigned long long kb = 0;
  while (std::fgets(line, sizeof line, f) != nullptr)
    if (std::sscanf(line, "VmData: %llu kB", &kb) == 1) break;
  std::fclose(f);
  return static_cast<std::uint64_t>(kb) * 1024;
}

}  // namespace

std::chrono::milliseconds dry_run_time_limit(std::uint64_t bytes) {
  return std::chrono::milliseconds(5000 + static_cast<long long>(bytes / 10'000));
}

void dry_run_isolated(const std::string& file, const std::string& field, std::uint64_t bytes, std::uint64_t memory,
                      const std::function<void(const Progress&)>& dry_run,
                      const std::function<std::string(int)>& name_of_input) {
  const std::uint64_t limit_bytes = memory > 0 ? memory : available_memory();
  // The cap counts what the child inherits too (the parent's heap: a server may hold a
  // dataset larger than the machine now has free), so it is that plus the limit.
  const std::uint64_t inherited = data_bytes_now();
  int fds[2];
  if (::pipe(fds) != 0) return;  // no isolation possible: the real read goes ahead
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return;
  }
  if (pid == 0) {
    ::close(fds[0]);
    // The parent's crash handlers (libFuzzer's, a sanitizer's) are not the child's.
    for (const int sig : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL, SIGTRAP})
      ::signal(sig, SIG_DFL);
    if (__sanitizer_set_death_callback != nullptr) __sanitizer_set_death_callback(nullptr);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) ::dup2(null, 2);
    const Progress progress = [fd = fds[1]](int i) {
      [[maybe_unused]] const ssize_t n = ::write(fd, &i, sizeof i);
    };
    // The heap and private mappings capped (RLIMIT_DATA covers both since Linux 4.7).
    // Not under a sanitizer, whose shadow memory is such a mapping: the fuzz targets cap
    // allocations themselves (-malloc_limit_mb).
    // The sum saturates: a limit of "any" (UINT64_MAX) must not wrap to a cap below what
    // the child already holds.
    if (__sanitizer_set_death_callback == nullptr && limit_bytes > 0) {
      const std::uint64_t sum = limit_bytes > UINT64_MAX - inherited ? UINT64_MAX : inherited + limit_bytes;
      const rlim_t bytes = sum >= static_cast<std::uint64_t>(RLIM_INFINITY) ? RLIM_INFINITY : static_cast<rlim_t>(sum);
      const rlimit cap{bytes, bytes};
      ::setrlimit(RLIMIT_DATA, &cap);
    }
    try {
      dry_run(progress);
    } catch (const std::bad_alloc&) {
      ::_exit(kOutOfMemory);
    } catch (...) {
    }
    ::_exit(0);
  }
  ::close(fds[1]);
  // A reader that loops forever on a damaged file would hang the real read too: the dry
  // run is stopped at its time limit and the file refused.
  const auto limit = std::chrono::steady_clock::now() + dry_run_time_limit(bytes);
  int last = -1, value = 0;
  bool timed_out = false;
  while (true) {
    pollfd p{fds[0], POLLIN, 0};
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(limit - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      timed_out = true;
      break;
    }
    const int ready = ::poll(&p, 1, static_cast<int>(std::min<long long>(left, 1000)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    const ssize_t n = ::read(fds[0], &value, sizeof value);
    if (n == static_cast<ssize_t>(sizeof value)) {
      last = value;
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    break;  // the child closed its end: it has finished
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out) {
    const std::string where = last >= 0 && name_of_input ? name_of_input(last) : file;
    throw Error(where, field, "the reader did not finish on this file (it loops on damaged data)");
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  const std::string where = last >= 0 && name_of_input ? name_of_input(last) : file;
  if (WIFEXITED(status) && WEXITSTATUS(status) == kOutOfMemory)
    throw Error(where, field,
                "the reader asked for more than the " + std::to_string(limit_bytes >> 20) +
                    " MiB a read may fill (--max-memory): the file is damaged, or needs a larger limit");
  const std::string how = WIFSIGNALED(status) ? std::string(strsignal(WTERMSIG(status)))
                                              : "exit " + std::to_string(WEXITSTATUS(status));
  throw Error(where, field,
              "the reader crashed on this file (" + how + "): it is damaged or truncated");
}

}  // namespace volsig::io::detail
