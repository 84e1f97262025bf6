// SPDX-License-Identifier: MIT
#pragma once
// The designer's page (web/designer/), built into the binary by cmake/embed_files.cmake.
#include <cstddef>

namespace volsig::server::detail {

struct EmbeddedFile {
  const char* path;  // relative to web/designer/, with '/' separators
  const unsigned char* data;
  std::size_t size;
};
extern const EmbeddedFile kEmbeddedFiles[];
extern const std::size_t kEmbeddedFileCount;

}  // namespace volsig::server::detail
