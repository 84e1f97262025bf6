// SPDX-License-Identifier: MIT
// "A grid loads in at most 1.1× its float size plus the file's size while reading"
// (issue 2). Measured as the peak resident memory of `volsig info` on a large grid minus
// that of the same command on a tiny grid (the program, VTK and Teem themselves).
#include "support/test_support.hpp"
#include "volsig/io.hpp"

namespace volsig {
namespace {

using test::run_cli;
using test::TempDir;

long peak_kb(const std::string& file) {
  const auto r = run_cli({"info", "--quiet", file});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.max_rss_kb;
}

Dataset ramp(std::int64_t nx, std::int64_t ny, std::int64_t nz, ScalarType original) {
  Dataset d;
  GridGeometry g;
  g.dims = {nx, ny, nz};
  d.geometry = g;
  ScalarField f;
  f.name = "ramp";
  f.values.resize(g.node_count());
  for (std::size_t i = 0; i < f.values.size(); ++i) f.values[i] = float((i * 7919) % 251);
  f.original_type = original;
  update_stats(f);
  d.steps.push_back(std::move(f));
  return d;
}

class GridMemory : public ::testing::TestWithParam<const char*> {};

TEST_P(GridMemory, PeakWithinFloatSizeTimes1Point1PlusFileSize) {
  if (test::kSanitized) GTEST_SKIP() << "memory is not measurable under AddressSanitizer";
  TempDir dir;
  const std::string ext = GetParam();
  const auto small = (dir / ("small" + ext)).string(), big = (dir / ("big" + ext)).string();
  io::write(ramp(4, 4, 4, ScalarType::f32), small);
  const Dataset large = ramp(256, 256, 160, ScalarType::f32);  // 40 MiB of floats
  // Uncompressed NRRD: the file is as big as the floats. Compressed .vti: a small file,
  // so only slab-by-slab streaming keeps the bound.
  io::WriteOptions w;
  w.compress = ext == ".vti";
  io::write(large, big, w);
  const double float_kb = double(large.sample_count()) * 4 / 1024;
  const double file_kb = double(std::filesystem::file_size(big)) / 1024;
  const long base = peak_kb(small), peak = peak_kb(big);
  const double used = double(peak - base);
  RecordProperty("used_kb", std::to_string(used));
  EXPECT_LE(used, 1.1 * float_kb + file_kb)
      << ext << ": used " << used << " KiB for " << float_kb << " KiB of floats and a " << file_kb
      << " KiB file";
  EXPECT_GE(used, 0.9 * float_kb) << "the measurement does not see the volume at all";
}

INSTANTIATE_TEST_SUITE_P(Formats, GridMemory, ::testing::Values(".nrrd", ".vti"),
                         [](const auto& info) { return std::string(info.param + 1); });

}  // namespace
}  // namespace volsig
