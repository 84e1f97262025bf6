// SPDX-License-Identifier: MIT
// `mpirun -np N volsig hist`, `derive` and `render` as a user runs them: the counts file byte for byte
// the serial command's, on a NRRD read by offset and on the sphere made box by box; the
// report of what was read and sent; derive's arrays the serial command's; render's picture
// the serial command's within early termination's 1 %; the other
// commands refused under several ranks; errors said once.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <cstring>

#include "volsig/io.hpp"

#include "server/png_decode.hpp"
#include "support/test_support.hpp"

namespace volsig::test {
namespace {

std::vector<std::string> mpirun(int np, std::vector<std::string> args) {
  std::vector<std::string> argv{VOLSIG_MPIEXEC, "--oversubscribe", "-np", std::to_string(np), cli_path()};
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

class CliUnderMpirun : public ::testing::Test {
 protected:
  void SetUp() override {
    // CI runs as root, where OpenMPI wants to be told that this is intended.
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    // OpenMPI leaves allocations behind at MPI_Finalize, in components it has unloaded
    // (tests/dist/CMakeLists.txt): the ranks' leak check is off, the other checks stay on.
    if (kSanitized) ::setenv("ASAN_OPTIONS", "detect_leaks=0:abort_on_error=0:halt_on_error=1", 1);
  }
};

TEST_F(CliUnderMpirun, CountsAreTheSerialCommandsByteForByte) {
  TempDir dir;
  const std::string f = (dir / "s.nrrd").string();
  ASSERT_EQ(run_cli({"synth", "sphere", "--grid", "45", "-o", (dir / "z.nrrd").string(), "-q"}).exit_code, 0);
  ASSERT_EQ(run_cli({"convert", (dir / "z.nrrd").string(), "-o", f, "--no-compress", "-q"}).exit_code, 0);
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{}, {"--y", "d2", "--smooth", "1"}, {"--range-y", "p1:p99", "--bins", "64x48"}}) {
    std::vector<std::string> serial{"hist", f, "-o", (dir / "a.png").string(), "--counts", (dir / "a.nrrd").string(), "-q"};
    serial.insert(serial.end(), extra.begin(), extra.end());
    ASSERT_EQ(run_cli(serial).exit_code, 0);
    std::vector<std::string> args{"hist", f, "-o", (dir / "b.png").string(), "--counts", (dir / "b.nrrd").string(),
                                  "--blocks", "7", "--json", "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = run(mpirun(3, args));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(read_text(dir / "a.nrrd"), read_text(dir / "b.nrrd"));
    const auto j = nlohmann::json::parse(r.out);  // one summary: rank 0's
    EXPECT_EQ(j["distributed"]["ranks"], 3);
    EXPECT_EQ(j["distributed"]["blocks"], 7);
    EXPECT_EQ(j["distributed"]["access"], "box reads");
    // Every node once, plus the ghost layers of the faces between blocks.
    EXPECT_GT(j["distributed"]["nodes_read"].get<std::uint64_t>(), 45u * 45u * 45u);
    // Every sample counted once: in a bin, out of the (robust or percentile) range, or not finite.
    EXPECT_EQ(j["samples"].get<std::uint64_t>() + j["out_of_range"].get<std::uint64_t>() +
                  j["nonfinite"].get<std::uint64_t>(),
              45u * 45u * 45u);
  }
}

TEST_F(CliUnderMpirun, TheSphereMadeBoxByBoxIsSynthsSphere) {
  TempDir dir;
  ASSERT_EQ(run_cli({"synth", "sphere", "--grid", "40", "-o", (dir / "s.nrrd").string(), "-q"}).exit_code, 0);
  ASSERT_EQ(run_cli({"hist", (dir / "s.nrrd").string(), "-o", (dir / "a.png").string(), "--counts",
                     (dir / "a.nrrd").string(), "-q"}).exit_code, 0);
  const RunResult r = run(mpirun(2, {"hist", "synth:sphere:40", "-o", (dir / "b.png").string(), "--counts",
                                     (dir / "b.nrrd").string(), "--blocks", "5", "-q"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_text(dir / "a.nrrd"), read_text(dir / "b.nrrd"));
}

// `mpirun volsig derive`: the .vti's arrays, read back, are the serial command's.
TEST_F(CliUnderMpirun, DeriveWritesTheSerialArrays) {
  TempDir dir;
  const std::string f = (dir / "s.nrrd").string();
  ASSERT_EQ(run_cli({"synth", "sphere", "--grid", "33", "-o", (dir / "z.nrrd").string(), "-q"}).exit_code, 0);
  ASSERT_EQ(run_cli({"convert", (dir / "z.nrrd").string(), "-o", f, "--no-compress", "-q"}).exit_code, 0);
  ASSERT_EQ(run_cli({"derive", f, "-o", (dir / "a.vti").string(), "--smooth", "1", "-q"}).exit_code, 0);
  const RunResult r = run(mpirun(3, {"derive", f, "-o", (dir / "b.vti").string(), "--smooth", "1", "--blocks", "5", "-q"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const std::string array : {"sphere", "gradmag", "d2"}) {
    SCOPED_TRACE(array);
    io::ReadOptions o;
    o.array = array;
    const Dataset a = io::read(dir / "a.vti", o), b = io::read(dir / "b.vti", o);
    ASSERT_EQ(a.steps[0].values.size(), b.steps[0].values.size());
    EXPECT_EQ(std::memcmp(a.steps[0].values.data(), b.steps[0].values.data(), a.steps[0].values.size() * 4), 0);
  }
}

// `mpirun volsig hist` on meshes: the counts byte for byte the serial command's, on a
// Delaunay mesh of the sphere and on Blunt Fin, whose boundary-layer cells make most k-NN
// fits ill-conditioned (the blocks gather the cells of their rings).
void expect_mesh_counts(const std::vector<std::string>& input, const TempDir& dir, bool widens) {
  std::vector<std::string> serial{"hist"};
  serial.insert(serial.end(), input.begin(), input.end());
  std::vector<std::string> args = serial;
  for (const std::string& s : std::vector<std::string>{"-o", (dir / "a.png").string(), "--counts", (dir / "a.nrrd").string(), "-q"})
    serial.push_back(s);
  ASSERT_EQ(run_cli(serial).exit_code, 0);
  for (const std::string& s : std::vector<std::string>{"-o", (dir / "b.png").string(), "--counts", (dir / "b.nrrd").string(), "--json",
                               "--blocks", "4", "-q"})
    args.push_back(s);
  const RunResult r = run(mpirun(3, args));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_text(dir / "a.nrrd"), read_text(dir / "b.nrrd"));
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["distributed"]["blocks"], 4);
  EXPECT_GT(j["distributed"]["ghost_points"].get<std::uint64_t>(), 0u);
  if (widens) {
    EXPECT_GT(j["widened"].get<std::uint64_t>(), 0u);
    EXPECT_GT(j["distributed"]["ghost_cells"].get<std::uint64_t>(), 0u);
  }
}

TEST_F(CliUnderMpirun, MeshCountsAreTheSerialCommandsByteForByte) {
  TempDir dir;
  const std::string f = (dir / "m.vtu").string();
  ASSERT_EQ(run_cli({"synth", "sphere", "--points", "6000", "-o", f, "-q"}).exit_code, 0);
  expect_mesh_counts({f}, dir, false);
}

TEST_F(CliUnderMpirun, BluntFinCountsAreTheSerialCommandsByteForByte) {
  VOLSIG_REQUIRE_SHARED_DATA();
  TempDir dir;
  const fs::path d = shared_data() / "bluntfin";
  expect_mesh_counts({(d / "bluntfinxyz.bin").string(), "--q", (d / "bluntfinq.bin").string()}, dir, true);
}

// `mpirun volsig render`: the picture of the sphere made box by box is the serial command's
// picture of the same sphere read from a file, within what early termination allows (rays
// stop at A ≥ 0.99 in one process; a block cannot know the opacity in front of it: 1 % of
// 255) plus the 8-bit rounding.
TEST_F(CliUnderMpirun, RenderDrawsTheSerialPicture) {
  TempDir dir;
  const std::string f = (dir / "s.nrrd").string(), doc = (dir / "tf.json").string();
  ASSERT_EQ(run_cli({"synth", "sphere", "--grid", "40", "-o", f, "-q"}).exit_code, 0);
  ASSERT_EQ(run_cli({"tf", "auto", f, "-o", doc, "-q"}).exit_code, 0);
  const std::vector<std::string> view{"--tf", doc, "--size", "64x56", "--azimuth", "35", "--elevation", "25", "-q"};
  std::vector<std::string> serial{"render", f, "-o", (dir / "a.png").string()};
  serial.insert(serial.end(), view.begin(), view.end());
  ASSERT_EQ(run_cli(serial).exit_code, 0);
  std::vector<std::string> args{"render", "synth:sphere:40", "-o", (dir / "b.png").string(), "--blocks", "5"};
  args.insert(args.end(), view.begin(), view.end());
  const RunResult r = run(mpirun(3, args));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const DecodedImage a = decode_png(read_text(dir / "a.png")), b = decode_png(read_text(dir / "b.png"));
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  int largest = 0;
  std::size_t drawn = 0;
  for (std::size_t i = 0; i < a.rgba.size(); ++i) {
    largest = std::max(largest, std::abs(int(a.rgba[i]) - int(b.rgba[i])));
    if (i % 4 != 3 && a.rgba[i] > 20) ++drawn;
  }
  EXPECT_GT(drawn, 500u) << "the picture must show the sphere";
  EXPECT_LE(largest, 4);
}

TEST_F(CliUnderMpirun, OtherCommandsAndBadInputAreOneLineFromRankZero) {
  TempDir dir;
  const RunResult render = run(mpirun(2, {"info", "synth:sphere:9"}));
  EXPECT_NE(render.exit_code, 0);
  EXPECT_NE(render.err.find("volsig: error: volsig info does not run distributed"), std::string::npos) << render.err;
  const RunResult missing = run(mpirun(3, {"hist", (dir / "none.nrrd").string(), "-o", (dir / "x.png").string()}));
  EXPECT_NE(missing.exit_code, 0);
  std::size_t lines = 0;
  for (std::size_t at = 0; (at = missing.err.find("volsig: error:", at)) != std::string::npos; ++at) ++lines;
  EXPECT_EQ(lines, 1u) << missing.err;
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

}  // namespace
}  // namespace volsig::test
