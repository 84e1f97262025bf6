// SPDX-License-Identifier: MIT
// Time series (one geometry, several steps), printf-style patterns, and the format
// dispatch of io::read / io::write (extensions, content sniffing, clear errors), and
// cancelled reads: every reader path volsig drives (series, raw chunks, VTK XML slabs,
// conversion blocks) stops with volsig::Cancelled, only on the thread whose scope was
// cancelled, and reads as before when nothing is cancelled.
#include <algorithm>
#include <atomic>
#include <fstream>
#include <functional>
#include <thread>

#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/io.hpp"
#include "volsig/read_cancel.hpp"

namespace volsig::test {
namespace {

Dataset grid_data(Index3 dims, float base, Vec3 spacing = {1, 1, 1}) {
  Dataset d;
  GridGeometry g;
  g.dims = dims;
  g.spacing = spacing;
  d.geometry = g;
  ScalarField f;
  f.name = "s";
  for (std::size_t i = 0; i < g.node_count(); ++i) f.values.push_back(base + static_cast<float>(i));
  update_stats(f);
  d.steps.push_back(f);
  return d;
}

Dataset mesh_data(double shift, float base) {
  Dataset d;
  TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1 + shift}};
  m.tets = {{0, 1, 2, 3}};
  d.geometry = m;
  d.steps.push_back(ScalarField{"s", {base, base + 1, base + 2, base + 3}});
  return d;
}

// Built by appending: GCC 12 gives a false -Wrestrict on "literal" + std::string.
std::string numbered(const std::string& prefix, int i, const std::string& suffix) {
  std::string s = prefix;
  s.append(std::to_string(i));
  s.append(suffix);
  return s;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SeriesPattern, ExpandsFromZeroOrOne) {
  TempDir dir;
  for (int i = 0; i < 3; ++i) write_text(dir / numbered("a_00", i, ".off"), "x");
  write_text(dir / "a_004.off", "x");  // after the gap: not part of the series
  const auto files = io::expand_pattern((dir / "a_%03d.off").string());
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[2], dir / "a_002.off");
  for (int i = 1; i <= 12; ++i) write_text(dir / numbered("b", i, ".nrrd"), "x");
  const auto from_one = io::expand_pattern((dir / "b%d.nrrd").string());
  ASSERT_EQ(from_one.size(), 12u);
  EXPECT_EQ(from_one.front(), dir / "b1.nrrd");
  EXPECT_EQ(from_one.back(), dir / "b12.nrrd");
  write_text(dir / "c  7%.vti", "x");
  write_text(dir / "c  8%.vti", "x");
  write_text(dir / "c  0%.vti", "x");
  EXPECT_EQ(io::expand_pattern((dir / "c%3d%%.vti").string()).size(), 1u);  // 0, then 1 missing
}

TEST(SeriesPattern, RejectsBadPatterns) {
  TempDir dir;
  const std::string none = (dir / "none_%d.vti").string();
  const std::string msg = error_of([&] { io::expand_pattern(none); });
  EXPECT_NE(msg.find(none), std::string::npos) << msg;
  EXPECT_NE(msg.find("no file matches"), std::string::npos) << msg;
  for (const std::string bad : {"plain.vti", "a%d_%d.vti", "a%s.vti", "a%f.vti", "a%", "a%-3d"}) {
    const std::string m = error_of([&] { io::expand_pattern(bad); });
    EXPECT_NE(m.find("integer conversion"), std::string::npos) << bad << ": " << m;
  }
}

TEST(SeriesRead, StepsShareTheFirstGeometry) {
  TempDir dir;
  for (int i = 0; i < 4; ++i)
    io::write(grid_data({3, 2, 2}, 10.0f * static_cast<float>(i), {0.5, 1, 2}),
              dir / numbered("step_", i, ".nrrd"));
  const Dataset s = io::read_series(io::expand_pattern((dir / "step_%d.nrrd").string()));
  ASSERT_EQ(s.steps.size(), 4u);
  EXPECT_EQ(s.grid().dims, (Index3{3, 2, 2}));
  EXPECT_EQ(s.grid().spacing, (Vec3{0.5, 1, 2}));
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(s.steps[i].time, i);
    EXPECT_EQ(s.steps[i].values[0], 10.0f * static_cast<float>(i));
  }
}

TEST(SeriesRead, MismatchNamesTheOffendingFile) {
  TempDir dir;
  io::write(grid_data({3, 2, 2}, 0), dir / "g0.nrrd");
  io::write(grid_data({3, 2, 2}, 1), dir / "g1.nrrd");
  io::write(grid_data({3, 3, 2}, 2), dir / "g2.nrrd");
  io::write(grid_data({3, 2, 2}, 3, {1, 1, 1.5}), dir / "g3.nrrd");
  io::write(mesh_data(0, 0), dir / "m0.off");
  io::write(mesh_data(0, 1), dir / "m1.off");
  io::write(mesh_data(0.25, 2), dir / "m2.off");
  auto mismatch = [&](const std::vector<std::string>& names, const std::string& bad,
                      const std::string& field) {
    std::vector<fs::path> files;
    for (const auto& n : names) files.push_back(dir / n);
    try {
      io::read_series(files);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const Error& e) {
      EXPECT_EQ(e.file(), (dir / bad).string()) << e.what();
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  mismatch({"g0.nrrd", "g1.nrrd", "g2.nrrd"}, "g2.nrrd", "dims");
  mismatch({"g0.nrrd", "g3.nrrd"}, "g3.nrrd", "spacing");
  mismatch({"g0.nrrd", "m0.off"}, "m0.off", "geometry");
  mismatch({"m0.off", "m1.off", "m2.off"}, "m2.off", "points");
  const Dataset ok = io::read_series({dir / "m0.off", dir / "m1.off"});
  EXPECT_EQ(ok.steps.size(), 2u);
  EXPECT_EQ(ok.steps[1].values[0], 1.0f);
  EXPECT_THROW(io::read_series({}), Error);
}

TEST(IoDispatch, ExtensionTables) {
  const auto r = io::readable_extensions(), w = io::writable_extensions();
  for (const char* e : {".nrrd", ".nhdr", ".vtk", ".vti", ".vtu", ".vts", ".pvd", ".mhd", ".mha",
                        ".slc", ".off", ".xyz", ".bin"})
    EXPECT_NE(std::find(r.begin(), r.end(), e), r.end()) << e;
  EXPECT_EQ(w, (std::vector<std::string>{".nrrd", ".vti", ".vtu", ".off"}));
}

TEST(IoDispatch, ClearErrorsForFilesThatCannotBeRead) {
  TempDir dir;
  const std::string missing = error_of([&] { io::read(dir / "nothing.nrrd"); });
  EXPECT_NE(missing.find("nothing.nrrd: no such file"), std::string::npos) << missing;
  EXPECT_NE(error_of([&] { io::read(dir.path()); }).find("directory"), std::string::npos);
  write_text(dir / "empty.vti", "");
  EXPECT_NE(error_of([&] { io::read(dir / "empty.vti"); }).find("empty file"), std::string::npos);
  write_text(dir / "notes.txt", "hello, these are notes\n");
  const std::string unknown = error_of([&] { io::read(dir / "notes.txt"); });
  EXPECT_NE(unknown.find("notes.txt: unknown format: expected one of .nrrd .nhdr"),
            std::string::npos) << unknown;
  EXPECT_NE(unknown.find("--dims/--type"), std::string::npos);
  write_text(dir / "page.html", "<?xml version=\"1.0\"?>\n<html/>\n");
  EXPECT_NE(error_of([&] { io::read(dir / "page.html"); }).find("XML"), std::string::npos);
  write_text(dir / "surface", "OFF\n4 4 6\n");
  EXPECT_NE(error_of([&] { io::read(dir / "surface"); }).find("Geomview"), std::string::npos);
  io::ReadOptions q;
  q.q_file = dir / "no_q.bin";
  write_text(dir / "grid.bin", "xyz");
  EXPECT_NE(error_of([&] { io::read(dir / "grid.bin", q); }).find("no_q.bin: no such file"),
            std::string::npos);
}

TEST(IoDispatch, SniffsContentWhenTheExtensionSaysNothing) {
  TempDir dir;
  io::write(grid_data({2, 2, 2}, 5), dir / "g.nrrd");
  fs::copy_file(dir / "g.nrrd", dir / "volume.dat");
  EXPECT_EQ(io::read(dir / "volume.dat").steps[0].values[0], 5.0f);
  fs::copy_file(dir / "g.nrrd", dir / "UPPER.NRRD");
  EXPECT_EQ(io::read(dir / "UPPER.NRRD").grid().dims, (Index3{2, 2, 2}));
  io::write(mesh_data(0, 7), dir / "m.off");
  fs::copy_file(dir / "m.off", dir / "mesh.tets");
  EXPECT_EQ(io::read(dir / "mesh.tets").steps[0].values[0], 7.0f);
  EXPECT_EQ(io::read(dir / "mesh.tets").source, (dir / "mesh.tets").string());
}

TEST(IoDispatch, WriteRefusesUnknownExtensionsAndFolders) {
  TempDir dir;
  const Dataset d = grid_data({2, 2, 2}, 0);
  const std::string msg = error_of([&] { io::write(d, dir / "out.png"); });
  EXPECT_NE(msg.find("writable formats are .nrrd .vti .vtu .off"), std::string::npos) << msg;
  EXPECT_NE(error_of([&] { io::write(d, dir / "out.nhdr"); }).find("writable"), std::string::npos);
  EXPECT_NE(error_of([&] { io::write(d, dir / "no" / "dir" / "out.nrrd"); }).find("does not exist"),
            std::string::npos);
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

// One file for each reader path volsig drives.
struct Files {
  TempDir dir;
  std::vector<std::filesystem::path> series;
  std::filesystem::path raw, vti;
  Files() {
    for (int i = 0; i < 3; ++i) {
      series.push_back(dir / ("step_" + std::to_string(i) + ".nrrd"));
      io::write(grid_data({4, 3, 2}, 10.0f * static_cast<float>(i)), series.back());
    }
    // The last step is broken: a read that went on past a cancel would fail on it.
    write_text(series.back(), "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 3 2\nencoding: raw\n\n");
    raw = dir / "volume.raw";
    std::ofstream(raw, std::ios::binary).write(std::string(4 * 3 * 2, '\x07').data(), 24);
    vti = dir / "volume.vti";
    io::write(grid_data({4, 3, 2}, 0), vti);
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
