// SPDX-License-Identifier: MIT
// The distributed grid histogram against the single-process one (stats::compute_histogram
// on the whole file), bit for bit: every grid estimator, every f'' path, smoothing, every
// range kind, 1D/2D/3D, files read by offset and files decoded whole, as many blocks as
// ranks and more (an odd number), arrays kept and computed again. CTest runs this file
// under mpirun with 1, 2, 3, 4 and 8 ranks, and once with the ghost layers turned off
// (VOLSIG_TEST_GHOST_LAYERS=0), where the comparison must fail.
#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include <unistd.h>

#include "rippled_field.hpp"
#include "support/histogram_checks.hpp"
#include "support/test_support.hpp"
#include "volsig/dist.hpp"
#include "volsig/error.hpp"
#include "volsig/io.hpp"
#include "volsig/statistics.hpp"
#include "volsig/synth.hpp"

namespace volsig::test {
namespace {

Dataset field() { return rippled_field(true); }

// The same field quantised to big-endian int16, a NRRD written by hand (box reads that
// convert and swap).
void write_be_short(const Dataset& d, const fs::path& p) {
  const GridGeometry& g = d.grid();
  std::ostringstream h;
  h.precision(17);
  h << "NRRD0004\ntype: short\ndimension: 3\nspace dimension: 3\nsizes: 37 29 23\nspace directions:";
  for (int a = 0; a < 3; ++a)
    h << " (" << g.direction[a] * g.spacing[a] << "," << g.direction[3 + a] * g.spacing[a] << ","
      << g.direction[6 + a] * g.spacing[a] << ")";
  h << "\nspace origin: (" << g.origin[0] << "," << g.origin[1] << "," << g.origin[2]
    << ")\nencoding: raw\nendian: big\n\n";
  std::string bytes = h.str();
  for (const float v : d.steps[0].values) {
    const auto q = static_cast<std::uint16_t>(static_cast<std::int16_t>(std::isfinite(v) ? std::lround(v * 20000) : 0));
    bytes.push_back(static_cast<char>(q >> 8));
    bytes.push_back(static_cast<char>(q & 0xff));
  }
  write_text(p, bytes);
}

// Named requests with the given bins, each edited from the defaults.
struct RequestList {
  int bins_x, bins_y;
  std::vector<std::pair<std::string, stats::HistogramRequest>> out;
  template <class Edit>
  void add(std::string name, Edit&& edit) {
    stats::HistogramRequest r;
    r.bins_x = bins_x;
    r.bins_y = bins_y;
    edit(r);
    out.emplace_back(std::move(name), r);
  }
};

std::vector<std::pair<std::string, stats::HistogramRequest>> requests() {
  RequestList list{37, 19};
  const auto add = [&](std::string name, auto&& edit) { list.add(std::move(name), edit); };
  add("value x gradmag (the fused path)", [](auto&) {});
  for (const auto& g : deriv::gradient_registry())
    if (g.for_grids) add("gradient " + std::string(g.name), [&](auto& r) { r.estimator.gradient = g.id; });
  for (const auto& s : deriv::second_derivative_registry())
    if (s.for_grids)
      add("value x d2, " + std::string(s.name), [&](auto& r) {
        r.y = Quantity::d2;
        r.estimator.second = s.id;
      });
  add("value x d2, central + hessian", [](auto& r) {
    r.y = Quantity::d2;
    r.estimator.gradient = deriv::Gradient::central;
  });
  add("value x d2, ls26 + twice", [](auto& r) {
    r.y = Quantity::d2;
    r.estimator.gradient = deriv::Gradient::ls26;
    r.estimator.second = deriv::SecondDerivative::twice;
  });
  add("smoothed twice", [](auto& r) { r.estimator.smooth_levels = 2; });
  add("smoothed, value x d2", [](auto& r) {
    r.estimator.smooth_levels = 1;
    r.y = Quantity::d2;
  });
  add("histogram volume", [](auto& r) {
    r.z = Quantity::d2;
    r.bins_z = 11;
  });
  add("exact gradmag range", [](auto& r) { r.range_y.kind = hist::RangeSpec::Kind::exact; });
  add("given ranges (edge rows)", [](auto& r) {
    r.range_x = {.kind = hist::RangeSpec::Kind::given, .a = 0.1, .b = 0.7};
    r.range_y = {.kind = hist::RangeSpec::Kind::given, .a = 0.0, .b = 0.2};
  });
  add("percentile gradmag", [](auto& r) { r.range_y = {.kind = hist::RangeSpec::Kind::percentile, .a = 2, .b = 98}; });
  add("1D value, percentiles", [](auto& r) {
    r.y.reset();
    r.range_x = {.kind = hist::RangeSpec::Kind::percentile, .a = 0, .b = 100};
  });
  add("1D gradmag, percentiles", [](auto& r) {
    r.x = Quantity::gradmag;
    r.y.reset();
    r.range_x = {.kind = hist::RangeSpec::Kind::percentile, .a = 5, .b = 95.5};
  });
  add("1D d2 (robust range)", [](auto& r) {
    r.x = Quantity::d2;
    r.y.reset();
  });
  add("outlier filter, 2 sigmas", [](auto& r) { r.estimator.outlier_sigmas = 2; });
  add("outlier filter on value x d2, percentile d2", [](auto& r) {
    r.y = Quantity::d2;
    r.estimator.outlier_sigmas = 1.5;
    r.range_y = {.kind = hist::RangeSpec::Kind::percentile, .a = 1, .b = 99};
  });
  return list.out;
}

dist::Options options(int blocks) {
  dist::Options o;
  o.blocks = blocks;
  if (const char* g = std::getenv("VOLSIG_TEST_GHOST_LAYERS")) o.ghost_layers = std::atoi(g);
  return o;
}

// Every request over `source`, with one block per rank and with 2·ranks + 1 blocks.
void expect_serial_counts(const dist::GridSource& source, const Dataset& whole, bool also_recompute) {
  const int ranks = dist::ranks();
  for (const auto& [name, request] : requests()) {
    SCOPED_TRACE(name);
    const stats::HistogramResult serial = stats::compute_histogram(whole, request);
    if (request.estimator.outlier_sigmas) {
      EXPECT_GT(serial.outliers, 0u) << "the filter must have samples to drop";
    }
    for (const int blocks : {ranks, 2 * ranks + 1}) {
      for (const bool recompute : {false, true}) {
        if (recompute && !also_recompute) continue;
        dist::Options o = options(blocks);
        if (recompute) o.keep_bytes = 1;
        dist::Report report;
        const stats::HistogramResult got = dist::histogram(source, request, o, &report);
        EXPECT_EQ(report.blocks, blocks);
        EXPECT_EQ(report.kept, !recompute);
        if (dist::rank() != 0) {
          EXPECT_TRUE(got.histogram.counts.empty());
          continue;
        }
        EXPECT_EQ(histogram_difference(got.histogram, serial.histogram), "")
            << "distributed counts differ from the serial ones (" << ranks << " ranks, " << blocks
            << " blocks, " << (recompute ? "computed again" : "kept") << ", " << report.ghost_layers
            << " ghost layers)";
        EXPECT_EQ(got.gradient, serial.gradient);
        EXPECT_EQ(got.outliers, serial.outliers);
        EXPECT_EQ(got.fused, serial.fused);  // the one-pass kernel where one process takes it
      }
    }
  }
}

TEST(DistributedGridHistogram, BoxReadsOfARawNrrdGiveTheSerialCounts) {
  TempDir dir;
  const Dataset d = field();
  io::write(d, dir / "f.nrrd", {.compress = false});
  const dist::GridSource source = dist::file_source(dir / "f.nrrd");
  ASSERT_EQ(source.access, "box reads");
  expect_serial_counts(source, io::read(dir / "f.nrrd"), true);
}

TEST(DistributedGridHistogram, ConvertedBigEndianShortsGiveTheSerialCounts) {
  TempDir dir;
  write_be_short(field(), dir / "s.nrrd");
  const dist::GridSource source = dist::file_source(dir / "s.nrrd");
  ASSERT_EQ(source.access, "box reads");
  expect_serial_counts(source, io::read(dir / "s.nrrd"), false);
}

TEST(DistributedGridHistogram, WholeReadsOfAGzipNrrdGiveTheSerialCounts) {
  TempDir dir;
  io::write(field(), dir / "z.nrrd", {.compress = true});
  const dist::GridSource source = dist::file_source(dir / "z.nrrd");
  ASSERT_EQ(source.access, "whole file");
  expect_serial_counts(source, io::read(dir / "z.nrrd"), false);
}

// The sphere made box by box is synth::sphere_grid's sphere, node for node.
TEST(DistributedGridHistogram, TheSphereMadeBoxByBoxIsTheSynthSphere) {
  const synth::BlurredSphere sphere;
  const dist::GridSource source = dist::sphere_source(sphere, 33);
  const Dataset whole = synth::sphere_grid(sphere, 33);
  stats::HistogramRequest r;
  r.y = Quantity::d2;
  const stats::HistogramResult serial = stats::compute_histogram(whole, r);
  const stats::HistogramResult got = dist::histogram(source, r, options(3 * dist::ranks()));
  if (dist::rank() == 0) {
    EXPECT_EQ(histogram_difference(got.histogram, serial.histogram), "") << "distributed counts differ from the serial ones";
  }
}

std::vector<std::pair<std::string, stats::HistogramRequest>> series_requests() {
  RequestList list{41, 23};
  const auto add = [&](std::string name, auto&& edit) { list.add(std::move(name), edit); };
  add("1D cov", [](auto& r) {
    r.x = Quantity::cov;
    r.y.reset();
  });
  add("value x cov", [](auto& r) { r.y = Quantity::cov; });
  add("value x cov, smoothed, percentile cov", [](auto& r) {
    r.y = Quantity::cov;
    r.estimator.smooth_levels = 1;
    r.range_y = {.kind = hist::RangeSpec::Kind::percentile, .a = 1, .b = 99};
  });
  add("time histogram", [](auto& r) { r.y = Quantity::time; });
  add("time histogram, smoothed, percentile values", [](auto& r) {
    r.y = Quantity::time;
    r.estimator.smooth_levels = 1;
    r.range_x = {.kind = hist::RangeSpec::Kind::percentile, .a = 3, .b = 97};
  });
  add("all steps pooled, value x gradmag", [](auto& r) { r.all_steps = true; });
  add("step 3, value x d2", [](auto& r) {
    r.time_step = 3;
    r.y = Quantity::d2;
  });
  return list.out;
}

void expect_serial_series_counts(const dist::GridSource& source, const Dataset& whole) {
  for (const auto& [name, request] : series_requests()) {
    SCOPED_TRACE(name);
    const stats::HistogramResult serial = stats::compute_histogram(whole, request);
    for (const int blocks : {dist::ranks(), 2 * dist::ranks() + 1}) {
      const stats::HistogramResult got = dist::histogram(source, request, options(blocks));
      EXPECT_EQ(got.undefined_cov, serial.undefined_cov);
      if (dist::rank() != 0) continue;
      EXPECT_EQ(histogram_difference(got.histogram, serial.histogram), "")
          << "distributed counts differ from the serial ones (" << blocks << " blocks)";
      ASSERT_EQ(got.dynamics.has_value(), serial.dynamics.has_value());
      if (got.dynamics) {
        EXPECT_EQ(got.dynamics->max_row_distance, serial.dynamics->max_row_distance);
        EXPECT_EQ(got.dynamics->is_static, serial.dynamics->is_static);
      }
    }
  }
}

// Series: CoV and value × CoV over blocks (every step of each), the time histogram and
// pooled steps over (step, block) pairs; the pulse made box by box is synth's pulse.
TEST(DistributedGridHistogram, TheSeriesStatisticsGiveTheSerialCounts) {
  const synth::Pulse pulse{.grid = 23, .steps = 6};
  expect_serial_series_counts(dist::pulse_source(pulse), synth::pulse_series(pulse));
}

// A series of files, one per step, read by offset (a raw NRRD per step).
TEST(DistributedGridHistogram, ASeriesOfFilesGivesTheSerialCounts) {
  TempDir dir;
  const Dataset pulse = synth::pulse_series({.grid = 19, .steps = 5});
  io::write_series(pulse, (dir / "step_%02d.nrrd").string(), {.compress = false});
  const std::vector<fs::path> files = io::expand_pattern((dir / "step_%02d.nrrd").string());
  ASSERT_EQ(files.size(), 5u);
  const dist::GridSource source = dist::file_source(files);
  EXPECT_EQ(source.steps, 5u);
  EXPECT_EQ(source.access, "box reads");
  expect_serial_series_counts(source, io::read_series(files));
}

// A failure on one rank reaches every rank as the same Error, so none waits in a
// collective; requests the distributed path cannot do are refused on every rank.
TEST(DistributedGridHistogram, ErrorsAreAgreedByEveryRank) {
  dist::GridSource source = dist::sphere_source({}, 17);
  const int failing = dist::ranks() - 1;
  auto read = source.read;
  source.read = [read, failing](std::size_t step, const Index3& lo, const Index3& hi, std::span<float> out) {
    if (dist::rank() == failing) throw Error("disk.raw", "data", "the disk failed on rank " + std::to_string(failing));
    read(step, lo, hi, out);
  };
  try {
    dist::histogram(source, {});
    ADD_FAILURE() << "no error on rank " << dist::rank();
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), "disk.raw");
    EXPECT_EQ(e.field(), "data");
    EXPECT_EQ(e.detail(), "the disk failed on rank " + std::to_string(failing));
  }
  stats::HistogramRequest bad;
  bad.estimator.outlier_sigmas = -1;
  try {
    dist::histogram(dist::sphere_source({}, 17), bad);
    ADD_FAILURE() << "a negative outlier filter ran";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "estimator/outlier_sigmas");
  }
  EXPECT_THROW(dist::histogram(dist::sphere_source({}, 3), {}, {.blocks = 28}), Error);  // 27 nodes
}

// The ghost layers each request's stencils need (dist::ghost_layers): fewer give other
// counts on some request (the comparison above can fail).
TEST(DistributedGridHistogram, GhostLayersFollowTheStencils) {
  stats::HistogramRequest r;
  EXPECT_EQ(dist::ghost_layers(r), 1);
  r.y = Quantity::d2;
  EXPECT_EQ(dist::ghost_layers(r), 2);
  r.estimator.smooth_levels = 2;
  EXPECT_EQ(dist::ghost_layers(r), 2 + 2 * 3);  // the Gaussian's cut-off is 3 samples
  r.y.reset();
  EXPECT_EQ(dist::ghost_layers(r), 0 + 2 * 3);
}

// VTK reads a .vti into raw float32 files, one per array, and prints its geometry.
constexpr const char* kDumpVti = R"(
import sys
from vtkmodules.vtkIOXML import vtkXMLImageDataReader
from vtkmodules.util.numpy_support import vtk_to_numpy
r = vtkXMLImageDataReader()
r.SetFileName(sys.argv[1])
r.Update()
img = r.GetOutput()
pd = img.GetPointData()
for i in range(pd.GetNumberOfArrays()):
    a = pd.GetArray(i)
    vtk_to_numpy(a).astype('float32').tofile(sys.argv[2] + '/' + a.GetName() + '.f32')
m = img.GetDirectionMatrix()
print(' '.join(repr(v) for v in list(img.GetOrigin()) + list(img.GetSpacing()) + [m.GetElement(i // 3, i % 3) for i in range(9)]))
)";

std::vector<float> floats_in(const fs::path& p) {
  const std::string bytes = read_text(p);
  std::vector<float> v(bytes.size() / sizeof(float));
  std::memcpy(v.data(), bytes.data(), v.size() * sizeof(float));
  return v;
}

// `derive` over the ranks: the .vti every rank wrote its blocks into, read by VTK, holds the
// single-process arrays (stats::derive) bit for bit, and the grid's geometry.
TEST(DistributedDerive, VtkReadsTheSerialArraysBitForBit) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  const Dataset d = field();
  io::write(d, dir / "f.nrrd", {.compress = false});
  const Dataset whole = io::read(dir / "f.nrrd");
  const dist::GridSource source = dist::file_source(dir / "f.nrrd");
  // One output for every rank: a folder named after the launcher's process, the ranks' parent.
  const fs::path shared = fs::temp_directory_path() / ("volsig-dist-derive-" + std::to_string(::getppid()));
  fs::create_directories(shared);
  std::vector<stats::DeriveRequest> requests(3);
  requests[1].estimator.gradient = deriv::Gradient::central;
  requests[1].estimator.second = deriv::SecondDerivative::twice;
  requests[1].estimator.smooth_levels = 1;
  requests[2].estimator.second = deriv::SecondDerivative::none;
  for (std::size_t q = 0; q < requests.size(); ++q) {
    SCOPED_TRACE("request " + std::to_string(q));
    const fs::path out = shared / ("d" + std::to_string(q) + ".vti");
    dist::derive(source, requests[q], out, options(2 * dist::ranks() + 1));
    if (dist::rank() != 0) continue;
    const stats::DeriveResult serial = stats::derive(whole, requests[q]);
    const RunResult py = run_python(kDumpVti, {out.string(), dir.path().string()});
    ASSERT_EQ(py.exit_code, 0) << py.err;
    const GridGeometry& g = whole.grid();  // as the NRRD gave it (spacings from its directions)
    std::istringstream geometry(py.out);
    for (const double expected : {g.origin[0], g.origin[1], g.origin[2], g.spacing[0], g.spacing[1], g.spacing[2]}) {
      double v = 0;
      geometry >> v;
      EXPECT_EQ(v, expected);
    }
    for (const double expected : g.direction) {
      double v = 0;
      geometry >> v;
      EXPECT_EQ(v, expected);
    }
    const auto same_bits = [](const std::vector<float>& a, const std::vector<float>& b) {
      return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
    };
    const deriv::Derivatives& dv = serial.derivatives;
    EXPECT_TRUE(same_bits(floats_in(dir / "rippled.f32"), serial.values)) << "distributed values differ from the serial ones";
    EXPECT_TRUE(same_bits(floats_in(dir / "gradmag.f32"), dv.gradmag)) << "distributed |∇f| differs from the serial one";
    std::vector<float> tuples;
    for (std::size_t i = 0; i < dv.gx.size(); ++i) tuples.insert(tuples.end(), {dv.gx[i], dv.gy[i], dv.gz[i]});
    EXPECT_TRUE(same_bits(floats_in(dir / "gradient.f32"), tuples)) << "distributed gradients differ from the serial ones";
    EXPECT_EQ(fs::exists(dir / "d2.f32"), !dv.d2.empty());
    if (!dv.d2.empty()) {
      EXPECT_TRUE(same_bits(floats_in(dir / "d2.f32"), dv.d2)) << "distributed f'' differs from the serial one";
    }
    fs::remove(dir / "d2.f32");
  }
  if (dist::rank() == 0) fs::remove_all(shared);
}

}  // namespace
}  // namespace volsig::test
