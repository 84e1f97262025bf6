// SPDX-License-Identifier: MIT
#pragma once
// Internal: runs a library's reader once in a child process first, where its crash
// cannot take volsig down (docs/FORMATS.md, "Readers that crash"). Debian builds GDCM
// with its assertions on, so a truncated DICOM file aborts the process inside GDCM;
// VTK's EnSight and MetaImage readers crash on some damaged files. A dry run in a fork
// tells whether the real read is safe: it costs the read once more.
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

namespace volsig::io::detail {

// Forks; the child runs `dry_run` with stderr silenced and exits. `progress(i)` may be
// called by the dry run to say which input it is on (sent to the parent over a pipe),
// so that the Error names the file that crashed it. Throws Error(file, field, ...) when
// the child died of a signal, or did not finish within dry_run_time_limit(bytes) (it is
// killed; `bytes`: what the read will go through); returns normally when it exited.
// Exceptions inside the child are its own business (the real read reports them), but
// for running out of memory: the child may fill `memory` bytes (the read's --max-memory;
// 0: what the machine has available), and a reader that asks for more (a damaged length
// it trusts) is an Error, not a dry run that passed and a real read that fills the RAM.
using Progress = std::function<void(int)>;
// 5 s plus 1 s per 10 MB: the readers go through their files at well over 10 MB/s even
// under a sanitizer, and a loop on damaged data is stopped soon enough to be no hang.
std::chrono::milliseconds dry_run_time_limit(std::uint64_t bytes);
void dry_run_isolated(const std::string& file, const std::string& field, std::uint64_t bytes, std::uint64_t memory,
                      const std::function<void(const Progress&)>& dry_run,
                      const std::function<std::string(int)>& name_of_input = {});

}  // namespace volsig::io::detail
