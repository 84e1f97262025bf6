// SPDX-License-Identifier: MIT
// A cancelled read stops with volsig::Cancelled on every reader path that volsig drives
// (series, raw chunks, VTK XML slabs, conversion blocks), only on the thread whose scope was
// cancelled, and reads as before when nothing is cancelled.
#include <atomic>
#include <fstream>
#include <thread>

#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/io.hpp"
#include "volsig/read_cancel.hpp"

namespace volsig::test {
namespace {

Dataset ramp(Index3 dims, float base) {
  Dataset d;
  GridGeometry g;
  g.dims = dims;
  d.geometry = g;
  ScalarField f;
  f.name = "s";
  for (std::size_t i = 0; i < g.node_count(); ++i) f.values.push_back(base + static_cast<float>(i));
  update_stats(f);
  d.steps.push_back(f);
  return d;
}

struct Files {
  TempDir dir;
  std::vector<std::filesystem::path> series;
  std::filesystem::path raw, vti;
  Files() {
    for (int i = 0; i < 3; ++i) {
      series.push_back(dir / ("step_" + std::to_string(i) + ".nrrd"));
      io::write(ramp({4, 3, 2}, 10.0f * static_cast<float>(i)), series.back());
    }
    // The last step is broken: a read that went on past a cancel would fail on it.
    write_text(series.back(), "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 3 2\nencoding: raw\n\n");
    raw = dir / "volume.raw";
    std::ofstream(raw, std::ios::binary).write(std::string(4 * 3 * 2, '\x07').data(), 24);
    vti = dir / "volume.vti";
    io::write(ramp({4, 3, 2}, 0), vti);
  }
  io::ReadOptions raw_options() const {
    io::ReadOptions o;
    o.raw = io::RawLayout{.dims = {4, 3, 2}};
    return o;
  }
};

TEST(ReadCancel, ACancelledScopeStopsEveryReaderPath) {
  const Files f;
  std::atomic<bool> cancel{true};
  const io::ReadCancelScope scope(cancel);
  EXPECT_THROW(io::read_series(f.series), Cancelled);  // not the broken last step's Error
  EXPECT_THROW(io::read(f.series.front()), Cancelled);
  EXPECT_THROW(io::read(f.raw, f.raw_options()), Cancelled);
  EXPECT_THROW(io::read(f.vti), Cancelled);
}

TEST(ReadCancel, AnUncancelledScopeReadsAsWithoutOne) {
  const Files f;
  std::atomic<bool> cancel{false};
  const Dataset plain = io::read(f.vti);
  const io::ReadCancelScope scope(cancel);
  const Dataset scoped = io::read(f.vti);
  EXPECT_EQ(scoped.steps[0].values, plain.steps[0].values);
  EXPECT_EQ(io::read(f.raw, f.raw_options()).steps[0].values[5], 7.0f);
  EXPECT_THROW(io::read_series(f.series), Error);  // it reaches the broken step
}

TEST(ReadCancel, OnlyTheScopesThreadIsCancelled) {
  const Files f;
  std::atomic<bool> cancel{true};
  {
    const io::ReadCancelScope scope(cancel);
    std::thread other([&] { EXPECT_EQ(io::read(f.vti).sample_count(), 24u); });
    other.join();
  }
  // The scope has ended: this thread reads again.
  EXPECT_EQ(io::read(f.vti).sample_count(), 24u);
}

TEST(ReadCancel, AnInnerScopeGivesBackTheOuterOne) {
  const Files f;
  std::atomic<bool> outer{true}, inner{false};
  const io::ReadCancelScope a(outer);
  {
    const io::ReadCancelScope b(inner);
    EXPECT_EQ(io::read(f.vti).sample_count(), 24u);
  }
  EXPECT_THROW(io::read(f.vti), Cancelled);
}

}  // namespace
}  // namespace volsig::test
