// SPDX-License-Identifier: MIT
// The distributed grid render against the single-process GridRenderer over the whole grid
// with the channels render::make_channels makes there. With rays run to the end the images
// are equal up to the compositing's float rounding; with early termination at t they are
// within 1 − t. Cameras from several sides, perspective and orthographic, one with its eye
// inside the grid; shaded and unshaded; tables over value, value × |∇f|, f'' with smoothing
// and CoV; one block per rank, an odd number more, and many. CTest runs this file under
// mpirun with 1, 2, 3, 4 and 8 ranks, and once with the stencils' ghost layers left out
// (VOLSIG_TEST_GHOST_LAYERS=2: the sampling's two layers only), where the shaded images must
// differ.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "rippled_field.hpp"
#include "support/test_support.hpp"
#include "volsig/dist.hpp"
#include "volsig/error.hpp"
#include "volsig/render.hpp"
#include "volsig/synth.hpp"
#include "volsig/tf/bake.hpp"

namespace volsig::test {
namespace {

Dataset field() { return rippled_field(false); }

// A dataset held in memory as a source (each box copied out of it).
dist::GridSource memory_source(const Dataset& d) {
  dist::GridSource s;
  s.geometry = d.grid();
  s.steps = d.steps.size();
  s.name = "memory";
  s.access = "generated";
  s.read = [&d](std::size_t step, const Index3& lo, const Index3& hi, std::span<float> out) {
    const GridGeometry& g = d.grid();
    std::size_t at = 0;
    for (std::int64_t k = lo[2]; k < hi[2]; ++k)
      for (std::int64_t j = lo[1]; j < hi[1]; ++j)
        for (std::int64_t i = lo[0]; i < hi[0]; ++i) out[at++] = d.steps[step].values[g.index(i, j, k)];
  };
  return s;
}

tf::Table ramp_1d(tf::Quantity q, double lo, double hi, double peak, double width, double opacity) {
  const int bins = 96;
  tf::Table t = tf::make_table({tf::SpaceAxis{q, lo, hi, bins}});
  for (int i = 0; i < bins; ++i) {
    const double x = lo + (i + 0.5) / bins * (hi - lo), u = (i + 0.5) / bins;
    const double a = opacity * std::exp(-std::pow((x - peak) / width, 2));
    // Zero away from the peak: macro-cells there are skipped.
    t.at(i) = tf::Rgba{float(u), float(1 - u), 0.5f, a > 0.01 * opacity ? float(a) : 0.0f};
  }
  return t;
}

tf::Table value_gradmag(double gmax) {
  tf::Table t = tf::make_table({tf::SpaceAxis{tf::Quantity::value, 0, 1, 24},
                                tf::SpaceAxis{tf::Quantity::gradmag, 0, gmax, 20}});
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 24; ++i) {
      const double g = (j + 0.5) / 20;
      t.at(i, j) = tf::Rgba{float(i / 23.0), 0.3f, float(g), g > 0.3 ? float(0.5 * g) : 0.0f};
    }
  return t;
}

struct Case {
  std::string name;
  tf::Table table;
  bool shading;
  stats::EstimatorOptions estimator;
};

render::RenderOptions view(int which, double termination) {
  render::RenderOptions o;
  o.camera.width = 48;
  o.camera.height = 40;
  o.step = 0.4;
  o.termination = termination;
  if (which == 0) o.camera.azimuth = 30, o.camera.elevation = 20;
  if (which == 1) o.camera.azimuth = 200, o.camera.elevation = -35, o.camera.orthographic = true;
  if (which == 2) o.camera.azimuth = 110, o.camera.elevation = 60, o.camera.zoom = 6;  // the eye inside
  return o;
}

double max_difference(const RgbaFloatImage& a, const RgbaFloatImage& b) {
  double m = 0;
  for (std::size_t p = 0; p < a.pixels.size(); ++p)
    for (std::size_t c = 0; c < 4; ++c) m = std::max(m, double(std::abs(a.pixels[p][c] - b.pixels[p][c])));
  return m;
}

double max_opacity(const RgbaFloatImage& a) {
  double m = 0;
  for (const RgbaFloat& p : a.pixels) m = std::max(m, double(p[3]));
  return m;
}

int ghost_layers_asked() {
  const char* g = std::getenv("VOLSIG_TEST_GHOST_LAYERS");
  return g ? std::atoi(g) : -1;
}

void expect_serial_images(const dist::GridSource& source, const Dataset& whole, const std::vector<Case>& cases,
                          std::size_t step) {
  const int ranks = dist::ranks();
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    dist::GridRequest request{.step = step, .needs = render::needs_for(c.table, c.shading), .estimator = c.estimator};
    const render::GridRenderer serial(whole.grid(), render::make_channels(whole, step, request.needs, c.estimator));
    std::size_t skipped = 0;
    for (const int camera : {0, 1, 2}) {
      for (const double termination : {2.0, 0.99}) {
        render::RenderOptions o = view(camera, termination);
        o.lighting.enabled = c.shading;
        render::RenderStats stats;
        const RgbaFloatImage expected = serial.render(c.table, o, &stats);
        ASSERT_GT(max_opacity(expected), 0.5) << "the picture must show something to compare";
        skipped += stats.skipped;
        for (const int blocks : {ranks, 2 * ranks + 1, 12}) {
          dist::Options opts;
          opts.blocks = blocks;
          opts.ghost_layers = ghost_layers_asked();
          dist::Report report;
          const RgbaFloatImage got = dist::render(source, c.table, o, request, opts, &report);
          EXPECT_EQ(report.blocks, blocks);
          if (dist::rank() != 0) {
            EXPECT_TRUE(got.pixels.empty());
            continue;
          }
          ASSERT_EQ(got.pixels.size(), expected.pixels.size());
          // Rays run to the end: the compositing's rounding only (a sample lost or counted
          // twice at a block's face, or blocks composited out of order, is 1e-2 or more).
          // Stopped at A ≥ t: a block never stops where the single process would.
          const double tolerance = termination >= 1 ? 2e-5 : (1 - termination) + 2e-5;
          EXPECT_LE(max_difference(got, expected), tolerance)
              << "the distributed image differs from the serial one (" << ranks << " ranks, " << blocks
              << " blocks, camera " << camera << ", termination " << termination << ", "
              << report.ghost_layers << " ghost layers)";
          if (blocks > 1) {
            EXPECT_GT(report.reduction_rounds, 0);
          }
        }
      }
    }
    EXPECT_GT(skipped, 0u) << "empty space skipping must take part";
  }
}

TEST(DistributedGridRender, TheImageIsTheSerialOneUpToCompositingRounding) {
  const Dataset d = field();
  stats::EstimatorOptions smoothed;
  smoothed.smooth_levels = 1;
  stats::EstimatorOptions central;
  central.gradient = deriv::Gradient::central;
  // The tables' ranges from the data's own channels.
  const render::SampleChannels ch = render::make_channels(d, 0, {.gradient = true, .d2 = true}, smoothed);
  const auto largest = [](const FloatBuffer& v) {
    double m = 0;
    for (const float x : v) m = std::max(m, double(std::abs(x)));
    return m;
  };
  const double gmax = largest(ch.gradmag), d2max = largest(ch.d2);
  std::vector<Case> cases;
  cases.push_back({"value, shaded", ramp_1d(tf::Quantity::value, 0, 1, 0.5, 0.12, 0.6), true, {}});
  cases.push_back({"value, unshaded", ramp_1d(tf::Quantity::value, 0, 1, 0.5, 0.12, 0.6), false, {}});
  cases.push_back({"value x gradmag, central, shaded", value_gradmag(gmax), true, central});
  cases.push_back({"d2, smoothed, unshaded", ramp_1d(tf::Quantity::d2, -d2max, d2max, 0.5 * d2max, 0.15 * d2max, 0.4),
                   false, smoothed});
  expect_serial_images(memory_source(d), d, cases, 0);
}

TEST(DistributedGridRender, CoVOfThePulseIsTheSerialImage) {
  const synth::Pulse pulse{.grid = 23, .steps = 6};
  const Dataset d = synth::pulse_series(pulse);
  std::vector<Case> cases;
  cases.push_back({"cov, shaded", ramp_1d(tf::Quantity::cov, 0, 1.5, 0.6, 0.2, 0.5), true, {}});
  expect_serial_images(dist::pulse_source(pulse), d, cases, 3);
}

TEST(DistributedGridRender, ACovTableOnOneStepIsRefusedOnEveryRank) {
  const Dataset d = field();
  const tf::Table t = ramp_1d(tf::Quantity::cov, 0, 1, 0.5, 0.1, 0.5);
  dist::GridRequest request{.needs = render::needs_for(t, true)};
  try {
    dist::render(memory_source(d), t, view(0, 2), request);
    FAIL() << "a CoV table on one step must be refused";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "render/table");
  }
}

}  // namespace
}  // namespace volsig::test
