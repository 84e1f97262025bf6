// SPDX-License-Identifier: MIT
#pragma once
// Internal: some libraries under VTK's readers (the Exodus II library) print their
// errors straight to the process's stderr, whatever their options say, which would put
// raw multi-line text before volsig's one-line message. StderrCapture points file
// descriptor 2 at a temporary file for as long as it lives (one capture at a time,
// process-wide), and hands back what was written.
#include <mutex>
#include <string>

namespace volsig::io::detail {

class StderrCapture {
 public:
  StderrCapture();
  ~StderrCapture();  // restores stderr and writes back what was captured
  StderrCapture(const StderrCapture&) = delete;
  StderrCapture& operator=(const StderrCapture&) = delete;

  // Restores stderr and returns the captured text, which is then not written back:
  // the caller reports it (or drops a library's noise about a failure it reports).
  std::string take();

 private:
  std::string finish();
  std::unique_lock<std::mutex> lock_;
  int saved_ = -1;
  void* file_ = nullptr;  // the std::FILE* of the temporary
};

}  // namespace volsig::io::detail
