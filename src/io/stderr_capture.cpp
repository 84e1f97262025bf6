// SPDX-License-Identifier: MIT
// See stderr_capture.hpp. While a capture is active, anything another thread writes to
// stderr lands in the temporary too; it is written back when the capture ends, unless
// the caller took it, so nothing is lost in the common case of a read that succeeds.
#include "io/stderr_capture.hpp"

#include <unistd.h>

#include <cstdio>
#include <iostream>

namespace volsig::io::detail {

namespace {
std::mutex& capture_mutex() {
  static std::mutex m;
  return m;
}
}  // namespace

StderrCapture::StderrCapture() : lock_(capture_mutex()) {
  std::cerr.flush();
  std::fflush(stderr);
  std::FILE* tmp = std::tmpfile();
  if (tmp == nullptr) return;  // no capture: the text goes to stderr as before
  saved_ = ::dup(2);
  if (saved_ < 0 || ::dup2(::fileno(tmp), 2) < 0) {
    if (saved_ >= 0) ::close(saved_);
    saved_ = -1;
    std::fclose(tmp);
    return;
  }
  file_ = tmp;
}

std::string StderrCapture::finish() {
  if (file_ == nullptr) return {};
  std::fflush(stderr);
  ::dup2(saved_, 2);
  ::close(saved_);
  saved_ = -1;
  auto* tmp = static_cast<std::FILE*>(file_);
  file_ = nullptr;
  std::string text;
  std::rewind(tmp);
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, tmp)) > 0;) text.append(buffer, n);
  std::fclose(tmp);
  return text;
}

std::string StderrCapture::take() { return finish(); }

StderrCapture::~StderrCapture() {
  const std::string text = finish();
  if (!text.empty()) std::fwrite(text.data(), 1, text.size(), stderr);
}

}  // namespace volsig::io::detail
