// SPDX-License-Identifier: MIT
#pragma once
// The binary histogram of docs/SERVER.md ("Histogram request"), the same over HTTP and
// WebSocket: uint32 n, n bytes of space-padded JSON header (4 + n a multiple of 8), then
// from byte 4 + n the float64 counts, x fastest, all little-endian.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "server/client.hpp"
#include "volsig/histogram.hpp"
#include "volsig/quantity.hpp"

namespace volsig::test {

struct WireHistogram {
  Json header;
  std::vector<double> counts;
};

// Decodes and checks the layout itself (ADD_FAILURE on each violation).
inline WireHistogram decode_histogram(const std::string& bytes) {
  WireHistogram out;
  if (bytes.size() < 8) {
    ADD_FAILURE() << "histogram of " << bytes.size() << " bytes";
    return out;
  }
  auto byte = [&](std::size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])); };
  const std::uint32_t n = byte(0) | byte(1) << 8 | byte(2) << 16 | byte(3) << 24;
  const std::size_t start = 4 + static_cast<std::size_t>(n);
  EXPECT_EQ(start % 8, 0u) << "header length " << n << ": the counts are not 8-byte aligned";
  if (start > bytes.size()) {
    ADD_FAILURE() << "header length " << n << " beyond " << bytes.size() << " bytes";
    return out;
  }
  out.header = Json::parse(bytes.substr(4, n));  // the padding is JSON whitespace
  EXPECT_EQ((bytes.size() - start) % 8, 0u) << "counts are not whole float64s";
  out.counts.resize((bytes.size() - start) / 8);
  static_assert(sizeof(double) == 8);
  // x86 and arm64 are little-endian, as the format is.
  std::memcpy(out.counts.data(), bytes.data() + start, out.counts.size() * 8);
  return out;
}

// The wire histogram equals the library's, bin for bin, axis bounds exactly.
inline void expect_same_histogram(const WireHistogram& w, const hist::Histogram& h) {
  EXPECT_EQ(w.header.value("type", ""), "histogram") << w.header.dump();
  const Json& axes = w.header.at("axes");
  ASSERT_EQ(axes.size(), h.axes.size()) << w.header.dump();
  std::size_t cells = 1;
  for (std::size_t i = 0; i < h.axes.size(); ++i) {
    SCOPED_TRACE("axis " + std::to_string(i));
    EXPECT_EQ(axes[i].at("quantity").get<std::string>(), quantity_name(h.axes[i].quantity));
    EXPECT_EQ(axes[i].at("bins").get<int>(), h.axes[i].bins);
    EXPECT_EQ(axes[i].at("min").get<double>(), h.axes[i].min);
    EXPECT_EQ(axes[i].at("max").get<double>(), h.axes[i].max);
    cells *= static_cast<std::size_t>(h.axes[i].bins);
  }
  EXPECT_EQ(w.header.at("samples").get<std::uint64_t>(), h.samples);
  EXPECT_EQ(w.header.at("out_of_range").get<std::uint64_t>(), h.out_of_range);
  EXPECT_EQ(w.header.at("nonfinite").get<std::uint64_t>(), h.nonfinite);
  EXPECT_EQ(w.header.at("excluded").get<std::uint64_t>(), h.excluded);
  EXPECT_EQ(w.header.at("max_count").get<std::uint64_t>(), h.max_count());
  ASSERT_EQ(w.counts.size(), cells);
  ASSERT_EQ(h.counts.size(), cells);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < cells; ++i)
    if (w.counts[i] != static_cast<double>(h.counts[i])) ++differ;
  EXPECT_EQ(differ, 0u) << "bins differ of " << cells;
}

}  // namespace volsig::test
