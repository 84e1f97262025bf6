// SPDX-License-Identifier: MIT
// The readers whose input is more than one file's bytes, chosen at compile time:
//  - VOLSIG_FUZZ_RAW: a headerless raw volume and its layout (the CLI's --dims, --type,
//    --endian, --header-bytes): the first 8 bytes are the layout, the rest the file;
//  - VOLSIG_FUZZ_PLOT3D: a PLOT3D grid and its solution (--q): the input is split at its
//    first "\n--q--\n" into the .xyz and the .q file.
// io::read must read them or throw volsig::Error.
#include <cstdint>
#include <string_view>

#include "fuzz_support.hpp"
#include "volsig/error.hpp"
#include "volsig/io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  volsig::io::ReadOptions options;
  options.max_samples = volsig::fuzz::kMaxSamples;
  std::filesystem::path path;
#if defined(VOLSIG_FUZZ_RAW)
  if (size < 8) return 0;
  volsig::io::RawLayout raw;
  // Sizes 1..256 per axis (each byte + 1), so every layout is reachable; types in order.
  for (int a = 0; a < 3; ++a) raw.dims[a] = std::int64_t{data[a]} + 1;
  raw.type = static_cast<volsig::ScalarType>(data[3] % 10);  // u8 … f64
  raw.endian = data[4] & 1 ? volsig::io::Endian::big : volsig::io::Endian::little;
  raw.header_bytes = std::uint64_t{data[5]} | std::uint64_t{data[6]} << 8;
  raw.spacing = {1.0 + data[7] % 4, 1, 1};
  options.raw = raw;
  path = volsig::fuzz::as_file(data + 8, size - 8, "input.raw");
#elif defined(VOLSIG_FUZZ_PLOT3D)
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  const auto cut = all.find("\n--q--\n");
  const std::string_view xyz = all.substr(0, cut);
  const std::string_view q = cut == std::string_view::npos ? std::string_view() : all.substr(cut + 7);
  path = volsig::fuzz::as_file(reinterpret_cast<const std::uint8_t*>(xyz.data()), xyz.size(), "input.xyz");
  options.q_file = volsig::fuzz::as_file(reinterpret_cast<const std::uint8_t*>(q.data()), q.size(), "input.q");
#else
#error "VOLSIG_FUZZ_RAW or VOLSIG_FUZZ_PLOT3D"
#endif
  try {
    const volsig::Dataset d = volsig::io::read(path, options);
    (void)d;
  } catch (const volsig::Error&) {
  }
  return 0;
}
