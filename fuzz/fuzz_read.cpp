// SPDX-License-Identifier: MIT
// One reader, chosen at compile time by VOLSIG_FUZZ_EXTENSION (".nii", ".vtk", ...): the
// input becomes a file of that extension and io::read must either read it or throw
// volsig::Error. Anything else (a crash, a sanitizer report, another exception, a hang,
// an allocation past libFuzzer's limit) is a finding.
#include <cstdint>

#include "fuzz_support.hpp"
#include "volsig/error.hpp"
#include "volsig/io.hpp"

#ifndef VOLSIG_FUZZ_EXTENSION
#error "VOLSIG_FUZZ_EXTENSION names the format"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = volsig::fuzz::as_file(data, size, std::string("input") + VOLSIG_FUZZ_EXTENSION);
  volsig::io::ReadOptions options;
  options.max_samples = volsig::fuzz::kMaxSamples;
  try {
    const volsig::Dataset d = volsig::io::read(path, options);
    (void)d;
  } catch (const volsig::Error&) {
  }
  return 0;
}
