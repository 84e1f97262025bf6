// SPDX-License-Identifier: MIT
// The memory a read may take (ReadOptions::max_memory, the CLI's --max-memory). Readers
// compare the samples a header claims with sample_limit() before they allocate; the
// default is the memory available when the read starts, so a header asking for more than
// the machine can give is one error line instead of an out-of-memory kill.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <string>

#include "volsig/error.hpp"
#include "volsig/io.hpp"

namespace volsig::io {

std::uint64_t available_memory() {
  // MemAvailable counts the page cache the kernel would give back, as `free` does; the
  // free pages alone would refuse a file that fits once the cache is dropped.
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  std::uint64_t kib = 0;
  std::string unit;
  while (meminfo >> key >> kib >> unit)
    if (key == "MemAvailable:") return kib * 1024;
  const long pages = ::sysconf(_SC_AVPHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages > 0 && page > 0) return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
  return std::uint64_t{1} << 40;  // unknown: the sample limit alone applies
}

std::uint64_t memory_limit(const ReadOptions& options) {
  return options.max_memory != 0 ? options.max_memory : available_memory();
}

std::uint64_t sample_limit(const ReadOptions& options) {
  return std::max<std::uint64_t>(1, std::min(options.max_samples, memory_limit(options) / sizeof(float)));
}

std::uint64_t parse_memory_size(const std::string& text, const std::string& field) {
  const auto bad = [&] {
    return Error("", field,
                 "expected a size in bytes or with K, M, G or T (e.g. 512M, 8G), got '" + text + "'");
  };
  std::size_t used = 0;
  double number = 0;
  try {
    number = std::stod(text, &used);
  } catch (const std::exception&) {
    throw bad();
  }
  std::string unit = text.substr(used);
  if (!unit.empty() && (unit.back() == 'B' || unit.back() == 'b')) unit.pop_back();
  if (unit.size() == 2 && (unit[1] == 'i' || unit[1] == 'I')) unit.pop_back();  // "GiB"
  double scale = 1;
  if (unit.size() == 1) {
    const auto at = std::string("KMGT").find(static_cast<char>(std::toupper(static_cast<unsigned char>(unit[0]))));
    if (at == std::string::npos) throw bad();
    scale = std::pow(1024.0, static_cast<double>(at + 1));
  } else if (!unit.empty()) {
    throw bad();
  }
  const double bytes = number * scale;
  if (!(bytes >= 1) || bytes > 1.8e19) throw bad();
  return static_cast<std::uint64_t>(bytes);
}

}  // namespace volsig::io
