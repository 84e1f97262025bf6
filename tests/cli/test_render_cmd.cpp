// SPDX-License-Identifier: MIT
// `volsig render` and `volsig animate` end to end: the synthetic fields with their
// automatic TFs, the highlight on grids and meshes, a time series with a key-framed TF,
// and every dataset of ../shared/data.
#include <sstream>

#include "cli/manifest.hpp"
#include "support/test_support.hpp"
#include "volsig/io.hpp"

namespace volsig {
namespace {

using test::run_cli;
using test::TempDir;

// PNG width and height from the IHDR chunk.
std::pair<int, int> png_size(const std::string& png) {
  if (png.size() < 24 || png.substr(1, 3) != "PNG") return {0, 0};
  const auto be32 = [&](int o) {
    return (static_cast<unsigned char>(png[o]) << 24) | (static_cast<unsigned char>(png[o + 1]) << 16) |
           (static_cast<unsigned char>(png[o + 2]) << 8) | static_cast<unsigned char>(png[o + 3]);
  };
  return {be32(16), be32(20)};
}

void ok(const std::vector<std::string>& args) {
  const auto r = run_cli(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

TEST(RenderCommand, SphereGridAndMeshWithAutomaticTfAndHighlight) {
  TempDir dir;
  const std::string grid = (dir / "sphere.nrrd").string(), mesh = (dir / "sphere.vtu").string();
  const std::string tf = (dir / "auto.json").string();
  ok({"synth", "sphere", "--grid", "32", "-o", grid, "-q"});
  ok({"synth", "sphere", "--points", "8000", "--distribution", "boundary", "-o", mesh, "-q"});
  ok({"tf", "auto", grid, "--bins", "64x64x16", "-o", tf, "-q"});
  for (const std::string& input : {grid, mesh}) {
    const std::string out = (dir / "r.png").string();
    const auto r = run_cli({"render", input, "--tf", tf, "--size", "80x60", "--highlight",
                            "value=0.4:0.6,gradmag=1:inf", "-o", out});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(png_size(test::read_text(out)), std::make_pair(80, 60));
    // "…, N samples highlighted)": the number before the words.
    const auto at = r.err.find(" samples highlighted");
    ASSERT_NE(at, std::string::npos) << r.err;
    const auto start = r.err.find_last_of(' ', at - 1) + 1;
    EXPECT_GT(std::stoul(r.err.substr(start, at - start)), 0u) << r.err;
    std::filesystem::remove(out);
  }
}

TEST(RenderCommand, BadInputExitsTwoWithoutOutput) {
  TempDir dir;
  const std::string grid = (dir / "s.nrrd").string(), tf = (dir / "t.json").string();
  const std::string out = (dir / "o.png").string();
  ok({"synth", "sphere", "--grid", "12", "-o", grid, "-q"});
  ok({"tf", "new", "-o", tf, "-q"});
  for (const auto& extra : std::vector<std::vector<std::string>>{
           {"--size", "0x10"}, {"--step", "-1"}, {"--elevation", "95"}, {"--highlight", "value=a:b"},
           {"--tf", (dir / "missing.json").string()}}) {
    std::vector<std::string> args{"render", grid, "--tf", tf, "-o", out, "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << extra[0] << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

TEST(RenderCommand, AnimateWritesOneFramePerStep) {
  TempDir dir;
  const std::string series = (dir / "pulse.pvd").string();
  ok({"synth", "pulse", "--grid", "24", "--steps", "3", "-o", series, "-q"});
  const std::string a = (dir / "a.json").string(), b = (dir / "b.json").string();
  const std::string timeline = (dir / "timeline.json").string();
  ok({"tf", "new", "-o", a, "-q"});
  ok({"tf", "new", "--preset", "inferno", "-o", b, "-q"});
  ok({"tf", "keyframe", "--key", "0:" + a, "--key", "2:" + b, "--curve", "ease-in-out", "-o", timeline, "-q"});
  const std::string frames = (dir / "frames").string();
  ok({"animate", series, "--tf", timeline, "--size", "48x48", "-o", frames, "-q"});
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(frames)) {
    EXPECT_EQ(png_size(test::read_text(e.path())), std::make_pair(48, 48)) << e.path();
    ++n;
  }
  EXPECT_EQ(n, 3);
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(frames) / "frame_0000.png"));
}

// A real series: Hurricane Isabel's 12 steps, with a timeline from the grey ramp to
// inferno over its range, one frame per step.
TEST(RenderCommand, AnimatesTheIsabelSeries) {
  VOLSIG_REQUIRE_SHARED_DATA();
  TempDir dir;
  std::vector<std::string> series;
  for (const test::Expected& e : test::manifest())
    if (std::string(e.name) == "isabel") series = test::input_args(e, test::shared_data());
  ASSERT_EQ(series.size(), 12u);
  const std::string a = (dir / "a.json").string(), b = (dir / "b.json").string();
  const std::string timeline = (dir / "t.json").string(), frames = (dir / "frames").string();
  std::vector<std::string> na{"tf", "new", "--from", series[0], "-o", a, "-q"};
  std::vector<std::string> nb{"tf", "new", "--from", series[0], "--preset", "inferno", "-o", b, "-q"};
  ok(na);
  ok(nb);
  ok({"tf", "keyframe", "--key", "0:" + a, "--key", "11:" + b, "-o", timeline, "-q"});
  std::vector<std::string> anim{"animate"};
  anim.insert(anim.end(), series.begin(), series.end());
  for (const std::string& s : {std::string("--tf"), timeline, std::string("--size"), std::string("40x30"),
                               std::string("-o"), frames, std::string("-q")})
    anim.push_back(s);
  ok(anim);
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(frames)) {
    EXPECT_EQ(png_size(test::read_text(entry.path())), std::make_pair(40, 30)) << entry.path();
    ++n;
  }
  EXPECT_EQ(n, 12);
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(frames) / "frame_0011.png"));
}

// Every dataset of ../shared/data renders, with the default TF over its range (`tf new
// --from`: a grey ramp) and with its automatic boundary TF, to pictures that are not
// empty: some pixel differs from the black background. One automatic TF is known to show
// (almost) nothing: on the LOX post's Energy the boundary emphasis falls on the 60 samples
// below 0.9 and the 948 above 4.2 (of 109,744), a few pixels at this size.
TEST(RenderCommand, EverySharedDatasetRenders) {
  VOLSIG_REQUIRE_SHARED_DATA();
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  std::vector<std::string> pictures, labels;
  std::vector<bool> must_show;
  const auto render = [&](const std::vector<std::string>& input, const std::string& tf,
                          const std::string& label, bool show) {
    std::string name = "r";
    name += std::to_string(pictures.size());
    name += ".png";
    const std::string out = (dir / name).string();
    std::vector<std::string> r{"render"};
    r.insert(r.end(), input.begin(), input.end());
    for (const char* s : {"--tf", tf.c_str(), "--size", "64x48", "-o", out.c_str(), "-q"}) r.push_back(s);
    const auto rr = run_cli(r);
    ASSERT_EQ(rr.exit_code, 0) << label << ": " << rr.err;
    EXPECT_EQ(png_size(test::read_text(out)), std::make_pair(64, 48)) << label;
    pictures.push_back(out);
    labels.push_back(label);
    must_show.push_back(show);
  };
  for (const test::Expected& e : test::manifest()) {
    SCOPED_TRACE(e.name);
    const auto input = test::input_args(e, test::shared_data());
    const std::string ramp = (dir / "ramp.json").string(), automatic = (dir / "auto.json").string();
    std::vector<std::string> n{"tf", "new", "--from"}, a{"tf", "auto"};
    n.insert(n.end(), input.begin(), input.end());
    a.insert(a.end(), input.begin(), input.end());
    for (const char* s : {"-o", ramp.c_str(), "-q"}) n.push_back(s);
    for (const char* s : {"--bins", "64x64x16", "-o", automatic.c_str(), "-q"}) a.push_back(s);
    for (const auto& cmd : {n, a}) {
      const auto r = run_cli(cmd);
      ASSERT_EQ(r.exit_code, 0) << r.err;
    }
    render(input, ramp, std::string(e.name) + " (ramp)", true);
    render(input, automatic, std::string(e.name) + " (automatic)", std::string(e.name) != "loxpost energy");
  }
  // VTK's PNG reader as the independent decoder.
  const auto py = test::run_python(R"(
import sys, vtk
from vtk.util.numpy_support import vtk_to_numpy
for p in sys.argv[1:]:
    r = vtk.vtkPNGReader(); r.SetFileName(p); r.Update()
    print(int(vtk_to_numpy(r.GetOutput().GetPointData().GetScalars()).max()))
)", pictures);
  ASSERT_EQ(py.exit_code, 0) << py.err;
  std::istringstream in(py.out);
  for (std::size_t i = 0; i < pictures.size(); ++i) {
    int max = -1;
    in >> max;
    if (must_show[i]) {
      EXPECT_GT(max, 0) << labels[i] << ": the rendering is all background";
    }
  }
}

}  // namespace
}  // namespace volsig
