// SPDX-License-Identifier: MIT
#include "job_runner.hpp"

#include <algorithm>

namespace volsig::session {

JobRunner::JobRunner(int threads) {
  for (int i = 0; i < std::max(1, threads); ++i)
    threads_.emplace_back([this] {
      for (;;) {
        Task t;
        {
          std::unique_lock lock(mutex_);
          wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
          if (queue_.empty()) return;  // stopping, nothing left
          t = std::move(queue_.front());
          queue_.pop_front();
          if (stopping_) {
            lock.unlock();
            t.drop();
            continue;
          }
        }
        t.job();
      }
    });
}

JobRunner::~JobRunner() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void JobRunner::submit(std::function<void()> job, std::function<void()> drop) {
  {
    std::lock_guard lock(mutex_);
    if (!stopping_) {
      queue_.push_back({std::move(job), std::move(drop)});
      wake_.notify_one();
      return;
    }
  }
  drop();
}

}  // namespace volsig::session
