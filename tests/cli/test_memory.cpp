// SPDX-License-Identifier: MIT
// "A grid loads in at most 1.1× its float size plus the file's size while reading"
//. Measured as the peak resident memory of `volsig info` on a large grid minus
// that of the same command on a tiny grid (the program, VTK and Teem themselves).
#include "support/test_support.hpp"

namespace volsig {
namespace {

using test::run_cli;
using test::TempDir;

long peak_kb(const std::string& file) {
  const auto r = run_cli({"info", "--quiet", file});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.max_rss_kb;
}

class GridMemory : public ::testing::TestWithParam<const char*> {};

TEST_P(GridMemory, PeakWithinFloatSizeTimes1Point1PlusFileSize) {
  if (test::kSanitized) GTEST_SKIP() << "memory is not measurable under AddressSanitizer";
  TempDir dir;
  const std::string ext = GetParam();
  const auto small = (dir / ("small" + ext)).string(), big = (dir / ("big" + ext)).string();
  // Files are made by volsig itself in child processes: a spawned child's peak RSS starts
  // from its parent's high-water mark (vfork and exec keep it), so the test process must
  // never hold the volume.
  ASSERT_EQ(run_cli({"synth", "sphere", "--grid", "4", "-o", small, "-q"}).exit_code, 0);
  const auto vti = (dir / "big_source.vti").string();
  ASSERT_EQ(run_cli({"synth", "sphere", "--grid", "256", "-o", vti, "-q"}).exit_code, 0);
  // Uncompressed NRRD: the file is as big as the floats. Compressed .vti: a small file, so
  // only slab-by-slab streaming keeps the bound.
  if (ext == ".vti") std::filesystem::rename(vti, big);
  else ASSERT_EQ(run_cli({"convert", vti, "-o", big, "--no-compress", "-q"}).exit_code, 0);
  const std::size_t samples = std::size_t{256} * 256 * 256;
  const double float_kb = double(samples) * 4 / 1024;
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

TEST(HistMemory, ValueGradientHistogramOf256CubedWithin1Point3FloatSizes) {
  // The bound: the 256³ histogram run peaks at most 1.3× the volume's float size
  // (beyond what the program needs for a tiny volume). The fused path keeps no gradient
  // volume; the compressed .vti is read slab by slab.
  if (test::kSanitized) GTEST_SKIP() << "memory is not measurable under AddressSanitizer";
  TempDir dir;
  const auto small = (dir / "small.vti").string(), big = (dir / "big.vti").string();
  ASSERT_EQ(run_cli({"synth", "sphere", "--grid", "4", "-o", small, "-q"}).exit_code, 0);
  ASSERT_EQ(run_cli({"synth", "sphere", "--grid", "256", "-o", big, "-q"}).exit_code, 0);
  const auto hist = [&](const std::string& f) {
    const auto r = run_cli({"hist", f, "--bins", "256x256", "-o", (dir / "h.png").string(), "-q"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.max_rss_kb;
  };
  const double used = double(hist(big) - hist(small));
  const double float_kb = 256.0 * 256 * 256 * 4 / 1024;
  EXPECT_LE(used, 1.3 * float_kb) << "used " << used << " KiB for " << float_kb << " KiB of floats";
}

}  // namespace
}  // namespace volsig
