// SPDX-License-Identifier: MIT
#include "volsig/error.hpp"

namespace volsig {

namespace {
std::string join(const std::string& file, const std::string& field, const std::string& msg) {
  std::string out;
  for (const std::string* part : {&file, &field, &msg}) {
    if (part->empty()) continue;
    if (!out.empty()) out += ": ";
    out += *part;
  }
  return out;
}
}  // namespace

Error::Error(std::string file, std::string field, const std::string& message)
    : std::runtime_error(join(file, field, message)),
      file_(std::move(file)),
      field_(std::move(field)),
      detail_(message) {}

Error Error::with_file(const std::string& file) const {
  if (!file_.empty()) return *this;
  return Error(file, field_, detail_);
}

const char* Cancelled::what() const noexcept { return "cancelled"; }

}  // namespace volsig
