// SPDX-License-Identifier: MIT
#pragma once
// Output files are written to a temporary name beside the target and renamed into place
// only when complete, so a failure or Ctrl-C never leaves a partial file at the target.
#include <filesystem>
#include <string>

namespace volsig {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();  // removes the temporary unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Where the writer should write: "<dir>/.<name>.volsig-tmp-<pid>-<n><ext>" (the
  // extension is kept, since some writers, VTK's among them, look at it).
  const std::filesystem::path& temporary() const { return temporary_; }
  const std::filesystem::path& target() const { return target_; }
  // Renames the temporary onto the target (atomic on one file system). Throws on failure.
  void commit();

 private:
  std::filesystem::path target_, temporary_;
  bool committed_ = false;
  int slot_ = -1;
};

// Writes a whole text (or byte) file through an AtomicFile; volsig::Error naming the path
// when it cannot be written.
void write_file_atomically(const std::filesystem::path& path, const std::string& contents);

// Deletes every temporary that is still being written. Async-signal-safe: the CLI calls
// it from its SIGINT/SIGTERM handler. (The only process-wide state in the library: a
// fixed table of pending temporary paths, needed because a signal cannot unwind.)
void remove_pending_temporaries() noexcept;

}  // namespace volsig
