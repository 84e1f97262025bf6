// SPDX-License-Identifier: MIT
#pragma once
// What the fuzz targets share: the input as a file (every reader reads files), in a
// private folder that lives as long as the process, and the size limit that keeps a
// header's claims from allocating without bound (ReadOptions::max_samples).
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace volsig::fuzz {

inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("volsig-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// Writes the input to scratch()/name and returns its path.
inline std::filesystem::path as_file(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const auto p = scratch() / name;
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                              static_cast<std::streamsize>(size));
  return p;
}

// 2²² samples (16 MiB of floats): no seed needs more, and a header that claims more must
// be refused before anything is allocated.
inline constexpr std::uint64_t kMaxSamples = std::uint64_t{1} << 22;

}  // namespace volsig::fuzz
