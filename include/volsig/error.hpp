// SPDX-License-Identifier: MIT
#pragma once
// volsig::Error: the one exception type of the library for bad input. It carries the file
// and the field (header key, array name, option) the problem is about, so the CLI can
// print one line "FILE: FIELD: what was wrong" and exit with code 2. volsig::Cancelled:
// work stopped on request (RenderOptions::cancel).
#include <exception>
#include <stdexcept>
#include <string>

namespace volsig {

class Error : public std::runtime_error {
 public:
  // Any of file/field may be empty; what() joins the non-empty parts with ": ".
  Error(std::string file, std::string field, const std::string& message);
  explicit Error(const std::string& message) : Error({}, {}, message) {}

  const std::string& file() const noexcept { return file_; }
  const std::string& field() const noexcept { return field_; }
  const std::string& detail() const noexcept { return detail_; }

  // Same error with a file name filled in where it was missing (readers deep inside a
  // call chain may not know the user's path).
  Error with_file(const std::string& file) const;

 private:
  std::string file_, field_, detail_;
};

// Thrown by work that was cancelled (a render superseded by a newer one, a cancelled
// background job). Not an Error: nothing was wrong with the input.
class Cancelled : public std::exception {
 public:
  const char* what() const noexcept override;
};

}  // namespace volsig
