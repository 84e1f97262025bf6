// SPDX-License-Identifier: MIT
#pragma once
// The session's background jobs: a few threads taking jobs in order. A job's own loops run
// on oneTBB (every library kernel is parallel), so these threads only sequence the work;
// a job never holds a session lock while it computes, so edits are never blocked.
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace volsig::session {

class JobRunner {
 public:
  explicit JobRunner(int threads);
  ~JobRunner();  // runs the queued jobs' cancellation path: jobs still queued are dropped
  JobRunner(const JobRunner&) = delete;
  JobRunner& operator=(const JobRunner&) = delete;

  // `job` runs on a job thread; `drop` instead, if the runner stops before it started.
  void submit(std::function<void()> job, std::function<void()> drop);

 private:
  struct Task {
    std::function<void()> job, drop;
  };
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Task> queue_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace volsig::session
