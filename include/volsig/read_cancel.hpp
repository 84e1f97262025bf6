// SPDX-License-Identifier: MIT
#pragma once
// Stopping a read from another thread (Ctrl+C in Python, a closed request). While a
// ReadCancelScope lives on the reading thread, the readers look at its flag between the
// files of a series, the chunks of raw data, the slabs of VTK XML data and the blocks of a
// conversion to float, and throw volsig::Cancelled once it is set. Teem's and VTK's parsing
// of one file cannot be interrupted: a cancel during it takes effect when it returns.
#include <atomic>

namespace volsig::io {

class ReadCancelScope {
 public:
  explicit ReadCancelScope(const std::atomic<bool>& cancel);
  ~ReadCancelScope();  // the thread's previous scope (if any) applies again
  ReadCancelScope(const ReadCancelScope&) = delete;
  ReadCancelScope& operator=(const ReadCancelScope&) = delete;

 private:
  const std::atomic<bool>* previous_;
};

// Throws volsig::Cancelled when this thread's scope has been cancelled; else nothing.
void check_read_cancelled();

}  // namespace volsig::io
