// SPDX-License-Identifier: MIT
// The memory limit of a read (ReadOptions::max_memory, --max-memory): sizes are parsed as
// a person writes them, a header whose samples need more than the limit is refused
// before anything is allocated, and a series is refused as soon as its first file shows
// that the whole cannot fit.
#include <unistd.h>

#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/io.hpp"

namespace volsig::test {
namespace {

Dataset cube(int n, float base) {
  Dataset d;
  GridGeometry g;
  g.dims = {n, n, n};
  d.geometry = g;
  ScalarField f;
  f.name = "s";
  for (std::size_t i = 0; i < g.node_count(); ++i) f.values.push_back(base + static_cast<float>(i % 7));
  update_stats(f);
  d.steps.push_back(std::move(f));
  return d;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

TEST(MemoryLimit, SizesParseAsWritten) {
  EXPECT_EQ(io::parse_memory_size("100", "m"), 100u);
  EXPECT_EQ(io::parse_memory_size("1K", "m"), 1024u);
  EXPECT_EQ(io::parse_memory_size("512M", "m"), 512u << 20);
  EXPECT_EQ(io::parse_memory_size("8G", "m"), std::uint64_t{8} << 30);
  EXPECT_EQ(io::parse_memory_size("8GiB", "m"), std::uint64_t{8} << 30);
  EXPECT_EQ(io::parse_memory_size("2t", "m"), std::uint64_t{2} << 40);
  EXPECT_EQ(io::parse_memory_size("1.5G", "m"), std::uint64_t{3} << 29);
  for (const char* bad : {"", "G", "abc", "-1", "0", "5X", "1.5GG", "nan", "inf", "1e30"})
    EXPECT_NE(error_of([&] { io::parse_memory_size(bad, "--max-memory"); }).find("--max-memory"),
              std::string::npos)
        << bad;
}

TEST(MemoryLimit, TheLimitIsTheSmallerOfSamplesAndMemory) {
  io::ReadOptions o;
  o.max_memory = 4000;  // bytes: 1000 floats
  EXPECT_EQ(io::sample_limit(o), 1000u);
  o.max_samples = 10;
  EXPECT_EQ(io::sample_limit(o), 10u);
  // The default is what the machine has available, which the kernel bounds by its RAM.
  const auto ram = static_cast<std::uint64_t>(::sysconf(_SC_PHYS_PAGES)) *
                   static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));
  EXPECT_GT(io::available_memory(), 0u);
  EXPECT_LE(io::available_memory(), ram);
  EXPECT_EQ(io::sample_limit(io::ReadOptions{}),
            std::min<std::uint64_t>(io::ReadOptions{}.max_samples, io::available_memory() / 4));
}

TEST(MemoryLimit, AHeaderNeedingMoreIsRefusedNamingItsField) {
  TempDir dir;
  const fs::path p = dir / "c.nrrd";
  io::write(cube(16, 0), p);  // 4096 samples: 16 KiB as floats
  io::ReadOptions o;
  o.max_memory = 16 * 1024;
  EXPECT_EQ(io::read(p, o).sample_count(), 4096u);
  o.max_memory = 16 * 1024 - 1;
  const std::string e = error_of([&] { io::read(p, o); });
  EXPECT_NE(e.find(p.string()), std::string::npos) << e;
  EXPECT_NE(e.find("sizes"), std::string::npos) << e;
  EXPECT_NE(e.find("--max-memory"), std::string::npos) << e;
  EXPECT_NE(e.find("refused before allocating"), std::string::npos) << e;
}

TEST(MemoryLimit, AnImpossibleHeaderIsRefusedWhateverTheLimit) {
  // Sizes whose product overflows 64 bits (a raw layout's: no library checks them first),
  // under a limit far above 2^32 samples, where multiplying two sizes before comparing
  // would wrap around to a small number.
  TempDir dir;
  const fs::path p = dir / "huge.raw";
  write_text(p, "x");
  io::ReadOptions o;
  o.max_samples = std::uint64_t{1} << 62;
  o.max_memory = std::uint64_t{1} << 62;
  io::RawLayout raw;
  raw.dims = {std::int64_t{1} << 32, std::int64_t{1} << 32, std::int64_t{1} << 32};
  o.raw = raw;
  const std::string e = error_of([&] { io::read(p, o); });
  EXPECT_NE(e.find("over 2^64 samples"), std::string::npos) << e;
  EXPECT_NE(e.find("refused before allocating"), std::string::npos) << e;
}

TEST(MemoryLimit, ASeriesThatCannotFitIsRefusedAfterItsFirstFile) {
  TempDir dir;
  std::vector<fs::path> files;
  for (const char* name : {"s0.nrrd", "s1.nrrd", "s2.nrrd"}) files.push_back(dir / name);
  io::write(cube(8, 0), files[0]);  // 512 samples a step
  // The later files are not even data: a refusal that names them would mean they were read.
  write_text(files[1], "not a file");
  write_text(files[2], "not a file");
  io::ReadOptions o;
  o.max_memory = 2 * 512 * 4;  // two steps, not three
  const std::string e = error_of([&] { io::read_series(files, o); });
  EXPECT_NE(e.find("steps"), std::string::npos) << e;
  EXPECT_NE(e.find(files[0].string()), std::string::npos) << e;
  EXPECT_EQ(e.find("not a file"), std::string::npos) << e;
  // With room for three, the series is read (and now the broken files are named).
  for (int i = 1; i < 3; ++i) io::write(cube(8, float(i)), files[static_cast<std::size_t>(i)]);
  o.max_memory = 3 * 512 * 4;
  EXPECT_EQ(io::read_series(files, o).steps.size(), 3u);
}

}  // namespace
}  // namespace volsig::test
