// SPDX-License-Identifier: MIT
// The automatic boundary TF (METHODS.md §7, Kindlmann & Durkin) on the blurred sphere of
// METHODS.md §9, whose g(v), h(v), σ and p(v) are known in closed form:
//
//   f = (1 + erf(t))/2, t = 12 (r − R)/b, k = 12/b
//   f'  = k e^{−t²}/√π                       (largest at t = 0:  g_max = k/√π)
//   f'' = −2t k² e^{−t²}/√π                  (|f''| largest at t = ±1/√2:
//                                              |h|_max = √2 k² e^{−1/2}/√π)
//   σ = g_max / (√e |h|_max) = (k/√π) / (√e · √2 k² e^{−1/2}/√π) = 1/(√2 k) = b/(12√2)
//
// which is the standard deviation s of the Gaussian that blurs the step (erf(x/(s√2)) with
// x = r − R gives 1/(s√2) = k). And p = −σ² f''/f' = σ² · 2t k = √2 σ t = r − R: the signed
// distance to the boundary, so p/σ = √2 t with t = erfinv(2v − 1). Below v = 1/2 (inside,
// t < 0) f'' > 0 and p < 0; above it f'' < 0 and p > 0.
//
// Two histogram volumes: one of the analytic f, |∇f|, f'' at boundary-refined points (so
// only binning separates it from the formulas: tolerances from the bin widths), and one
// computed by the pipeline from a 96³ grid (estimator error on top: looser, stated).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "volsig/error.hpp"
#include "volsig/statistics.hpp"
#include "volsig/synth.hpp"
#include "volsig/tf/auto_boundary.hpp"

namespace volsig::tf {
namespace {

constexpr int kValueBins = 128, kGradBins = 128, kD2Bins = 64;

double analytic_sigma(const synth::BlurredSphere& s) { return s.width / (12 * std::sqrt(2.0)); }
double analytic_t(double v) {  // erfinv(2v − 1), by bisection on erf (monotone)
  double lo = -10, hi = 10;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::erf(mid) < 2 * v - 1 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The histogram volume of the analytic sphere at 2·10⁵ boundary-refined points.
hist::Histogram analytic_volume(const synth::BlurredSphere& s) {
  const auto pts = synth::sphere_points(s, synth::PointDistribution::boundary, 200000, 7);
  std::vector<float> f, g, h;
  for (const Vec3& p : pts) {
    f.push_back(static_cast<float>(s.value(p)));
    g.push_back(static_cast<float>(s.gradient_magnitude(p)));
    h.push_back(static_cast<float>(s.second_derivative(p)));
  }
  const std::vector<hist::Axis> axes{hist::make_axis(Quantity::value, kValueBins, {}, f),
                                     hist::make_axis(Quantity::gradmag, kGradBins, {}, g),
                                     hist::make_axis(Quantity::d2, kD2Bins, {}, h)};
  return hist::histogram(axes, {f, g, h});
}

hist::Histogram grid_volume(const synth::BlurredSphere& s, int n, int value_bins) {
  stats::HistogramRequest r;
  r.x = Quantity::value;
  r.y = Quantity::gradmag;
  r.z = Quantity::d2;
  r.bins_x = value_bins;
  r.bins_y = kGradBins;
  r.bins_z = kD2Bins;
  return stats::compute_histogram(synth::sphere_grid(s, n), r).histogram;
}

int argmax_opacity(const Curve1D& c) {
  int best = 0;
  for (std::size_t i = 0; i < c.opacity.size(); ++i)
    if (c.opacity[i].a > c.opacity[best].a) best = static_cast<int>(i);
  return best;
}

TEST(AutoBoundary, AnalyticSphereGivesTheClosedForms) {
  const synth::BlurredSphere sphere;
  const hist::Histogram vol = analytic_volume(sphere);
  const BoundaryAnalysis b = analyse_boundaries(vol);
  const double k = 12 / sphere.width;
  const double dv = (vol.axes[0].max - vol.axes[0].min) / kValueBins;
  const double dg = (vol.axes[1].max - vol.axes[1].min) / kGradBins;
  const double dh = (vol.axes[2].max - vol.axes[2].min) / kD2Bins;
  int checked = 0;
  for (int i = 0; i < kValueBins; ++i) {
    const double v = b.value[i];
    if (b.count[i] < 20 || v < 0.05 || v > 0.95) continue;  // tails: few samples, steep t(v)
    const double t = analytic_t(v);
    // A bin's mean differs from the value at its centre by at most half a gradmag (d2)
    // bin of quantisation plus the change of g (h) over half a value bin:
    // |dg/dv| = |f''/f'| = 2|t|k, |dh/dv| = |f'''/f'| = 2k²|1 − 2t²|.
    const double g_tol = 0.5 * dg + 0.5 * dv * 2 * std::abs(t) * k + 1e-9;
    const double h_tol = 0.5 * dh + 0.5 * dv * 2 * k * k * std::abs(1 - 2 * t * t) + 1e-9;
    EXPECT_NEAR(b.g[i], sphere.gradient_magnitude_at_value(v), g_tol) << "v = " << v;
    EXPECT_NEAR(b.h[i], -2 * t * k * k * std::exp(-t * t) / std::sqrt(M_PI), h_tol) << "v = " << v;
    // h changes sign at v = 1/2: positive inside (low values), negative outside.
    if (v < 0.5 - dv) {
      EXPECT_GT(b.h[i], 0) << "v = " << v;
    }
    if (v > 0.5 + dv) {
      EXPECT_LT(b.h[i], 0) << "v = " << v;
    }
    ++checked;
  }
  EXPECT_GT(checked, 100);
  // σ: g_max and |h|_max are means over bins, off by quantisation of a few per cent at most
  // (half a d2 bin is 1/64 of |h|_max for a symmetric d2 range).
  EXPECT_NEAR(b.sigma, analytic_sigma(sphere), 0.03 * analytic_sigma(sphere));
  EXPECT_NEAR(b.g_max, k / std::sqrt(M_PI), 0.02 * k / std::sqrt(M_PI));
  // p/σ = √2 t: the distance to the boundary in σ (σ-relative errors of a few per cent).
  for (int i = 0; i < kValueBins; ++i) {
    const double v = b.value[i];
    if (b.count[i] < 20 || v < 0.1 || v > 0.9) continue;
    const double want = std::sqrt(2.0) * analytic_t(v);
    EXPECT_NEAR(b.p[i] / b.sigma, want, 0.08 * std::abs(want) + 0.05) << "v = " << v;
  }
}

TEST(AutoBoundary, OpacityPeaksAtTheBoundaryValue) {
  const synth::BlurredSphere sphere;
  const hist::Histogram vol = analytic_volume(sphere);
  const Document doc = automatic_boundary_tf(vol, parse_emphasis("tent:1"), 1);
  ASSERT_EQ(doc.output, "boundary");
  const auto& curve = std::get<Curve1D>(doc.find_tf("boundary")->body);
  ASSERT_EQ(curve.opacity.size(), static_cast<std::size_t>(kValueBins));
  const double peak_v = curve.opacity[argmax_opacity(curve)].x;
  const double dv = (vol.axes[0].max - vol.axes[0].min) / kValueBins;
  EXPECT_NEAR(peak_v, 0.5, 1.01 * dv);
  // tent:1 is 1 − |p/σ| = 1 − √2|t|: zero once |t| ≥ 1/√2, i.e. v ≤ 0.159 or v ≥ 0.841.
  for (const OpacityPoint& p : curve.opacity) {
    if (p.x < 0.12 || p.x > 0.88) {
      EXPECT_EQ(p.a, 0.0f) << "v = " << p.x;
    }
    if (p.x > 0.4 && p.x < 0.6) {
      EXPECT_GT(p.a, 0.6f) << "v = " << p.x;
    }
  }
}

TEST(AutoBoundary, GradientsBelowTheFlatnessThresholdAreTransparent) {
  const synth::BlurredSphere sphere;
  const hist::Histogram vol = analytic_volume(sphere);
  const BoundaryAnalysis a = analyse_boundaries(vol);
  const Document doc = automatic_boundary_tf(vol, parse_emphasis("gaussian:1"), 2);
  const auto& sampled = std::get<SampledTF>(doc.find_tf("boundary-2d")->body);
  int below = 0, above = 0;
  for (int j = 0; j < kGradBins; ++j) {
    float row_max = 0;
    for (int i = 0; i < kValueBins; ++i) row_max = std::max(row_max, sampled.values[i + kValueBins * j].a);
    if (vol.axes[1].centre(j) < kDefaultMinGradient * a.g_max) {
      EXPECT_EQ(row_max, 0.0f) << "row " << j;
      ++below;
    } else if (vol.axes[1].centre(j) > 1.2 * kDefaultMinGradient * a.g_max) {
      EXPECT_GT(row_max, 0.5f) << "row " << j;
      ++above;
    }
  }
  EXPECT_GT(below, 0);
  EXPECT_GT(above, 0);
  // 1D: value bins whose mean |∇f| is below the threshold carry no opacity either.
  for (std::size_t i = 0; i < a.g.size(); ++i) {
    if (a.count[i] > 0 && a.g[i] < kDefaultMinGradient * a.g_max) {
      EXPECT_TRUE(std::isnan(a.p[i])) << i;
    }
  }
  EXPECT_THROW(analyse_boundaries(vol, 1.0), Error);
}

TEST(AutoBoundary, TwoDimensionalOpacityPeaksAlongTheBoundaryValue) {
  const synth::BlurredSphere sphere;
  const hist::Histogram vol = analytic_volume(sphere);
  // A low flatness threshold, so that the rows from 10 % of the range up follow the formula.
  const Document doc = automatic_boundary_tf(vol, parse_emphasis("gaussian:1"), 2, "grey", 0.04);
  ASSERT_EQ(doc.output, "boundary-2d");
  const Space* s = doc.find_space("value-gradmag");
  ASSERT_NE(s, nullptr);
  ASSERT_EQ(s->dims(), 2);
  EXPECT_EQ(s->axes[1].quantity, Quantity::gradmag);
  EXPECT_EQ(s->axes[1].bins, kGradBins);
  EXPECT_DOUBLE_EQ(s->axes[1].max, vol.axes[1].max);
  const auto& sampled = std::get<SampledTF>(doc.find_tf("boundary-2d")->body);
  ASSERT_EQ(sampled.values.size(), static_cast<std::size_t>(kValueBins * kGradBins));
  const double dv = (vol.axes[0].max - vol.axes[0].min) / kValueBins;
  for (int j = kGradBins / 10; j < kGradBins; ++j) {  // rows with g > 10 % of the range
    int best = 0;
    for (int i = 0; i < kValueBins; ++i)
      if (sampled.values[i + kValueBins * j].a > sampled.values[best + kValueBins * j].a) best = i;
    EXPECT_NEAR(vol.axes[0].centre(best), 0.5, 1.01 * dv) << "row " << j;
    EXPECT_GT(sampled.values[best + kValueBins * j].a, 0.95f) << "row " << j;
  }
  // Along a row, p(v, g) = −σ² h(v)/g grows as g shrinks: lower rows have a narrower band.
  const auto band = [&](int j) {
    int n = 0;
    for (int i = 0; i < kValueBins; ++i) n += sampled.values[i + kValueBins * j].a > 0.5f;
    return n;
  };
  EXPECT_LT(band(kGradBins / 5), band(kGradBins - 1));
}

TEST(AutoBoundary, GridSphereThroughThePipeline) {
  // 96³: the boundary (s = b/(12√2) = 0.52 voxels) is narrower than the derivative
  // stencils, which smear it: |∇f| comes out low (a central difference over ±1 voxel
  // cannot exceed 1/(2·spacing) per axis) and f'' likewise, but in nearly the same ratio, so
  // σ stays within 15 % of the blur while g only follows the arc to within a factor of 2.
  const synth::BlurredSphere sphere;
  const hist::Histogram vol = grid_volume(sphere, 96, 64);
  const BoundaryAnalysis b = analyse_boundaries(vol);
  EXPECT_NEAR(b.sigma, analytic_sigma(sphere), 0.15 * analytic_sigma(sphere));
  for (std::size_t i = 0; i < b.value.size(); ++i) {
    const double v = b.value[i];
    if (b.count[i] == 0 || v < 0.2 || v > 0.8) continue;
    const double g = sphere.gradient_magnitude_at_value(v);
    EXPECT_GT(b.g[i], 0.5 * g) << "v = " << v;
    EXPECT_LT(b.g[i], 1.15 * g) << "v = " << v;
    if (v < 0.45) {
      EXPECT_GT(b.h[i], 0) << "v = " << v;
    }
    if (v > 0.55) {
      EXPECT_LT(b.h[i], 0) << "v = " << v;
    }
  }
  const Document doc = automatic_boundary_tf(vol, parse_emphasis("tent:1"));
  const auto& curve = std::get<Curve1D>(doc.find_tf("boundary")->body);
  const double dv = (vol.axes[0].max - vol.axes[0].min) / 64;
  EXPECT_NEAR(curve.opacity[argmax_opacity(curve)].x, 0.5, 2.01 * dv);
}

TEST(AutoBoundary, DocumentShape) {
  const hist::Histogram vol = analytic_volume(synth::BlurredSphere{});
  const Document doc = automatic_boundary_tf(vol, parse_emphasis("box:2"), 1, "grey");
  EXPECT_EQ(doc.name, "automatic boundary TF (Kindlmann–Durkin)");
  const Space* value = doc.find_space("value");
  ASSERT_NE(value, nullptr);
  ASSERT_EQ(value->dims(), 1);
  EXPECT_EQ(value->axes[0].bins, kValueBins);
  EXPECT_DOUBLE_EQ(value->axes[0].min, vol.axes[0].min);
  EXPECT_DOUBLE_EQ(value->axes[0].max, vol.axes[0].max);
  const TransferFunction* tf = doc.find_tf("boundary");
  ASSERT_NE(tf, nullptr);
  EXPECT_EQ(tf->space, "value");
  const auto& curve = std::get<Curve1D>(tf->body);
  for (int i = 0; i < kValueBins; ++i) {
    EXPECT_DOUBLE_EQ(curve.opacity[i].x, vol.axes[0].centre(i));
    // box:2 is 0 or 1 only, and 0 where the value bin is empty (no p).
    EXPECT_TRUE(curve.opacity[i].a == 0.0f || curve.opacity[i].a == 1.0f);
  }
  // The grey preset: r = g = b, darker at the low end than at the high end.
  ASSERT_FALSE(curve.colour.empty());
  for (const ColourPoint& c : curve.colour) {
    EXPECT_EQ(c.r, c.g);
    EXPECT_EQ(c.g, c.b);
  }
  EXPECT_LT(curve.colour.front().r, curve.colour.back().r);
  EXPECT_THROW(automatic_boundary_tf(vol, Emphasis{}, 3), Error);
}

TEST(AutoBoundary, RejectsEmptyAndWrongHistograms) {
  hist::Histogram empty;
  empty.axes = {{.quantity = Quantity::value, .bins = 4, .min = 0, .max = 1},
                {.quantity = Quantity::gradmag, .bins = 4, .min = 0, .max = 1},
                {.quantity = Quantity::d2, .bins = 4, .min = -1, .max = 1}};
  empty.counts.assign(64, 0);
  try {
    analyse_boundaries(empty);
    ADD_FAILURE() << "no error for an empty histogram";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no sample"), std::string::npos) << e.what();
  }
  hist::Histogram wrong = empty;
  wrong.axes[2].quantity = Quantity::cov;
  wrong.counts[5] = 3;
  try {
    analyse_boundaries(wrong);
    ADD_FAILURE() << "no error for value × gradmag × cov";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("value × gradmag × cov"), std::string::npos) << e.what();
  }
  hist::Histogram two = empty;
  two.axes.pop_back();
  two.counts.assign(16, 1);
  EXPECT_THROW(analyse_boundaries(two), Error);
  EXPECT_THROW(automatic_boundary_tf(empty, Emphasis{}), Error);
}

TEST(Emphasis, ShapesByHand) {
  const Emphasis tent = parse_emphasis("tent:2");
  EXPECT_EQ(tent.kind, Emphasis::Kind::tent);
  EXPECT_DOUBLE_EQ(tent(0), 1);
  EXPECT_DOUBLE_EQ(tent(1), 0.5);
  EXPECT_DOUBLE_EQ(tent(-1.5), 0.25);
  EXPECT_DOUBLE_EQ(tent(3), 0);
  const Emphasis box = parse_emphasis("box:1:0.5:0.8");
  EXPECT_DOUBLE_EQ(box(1.5), 0.8);   // |1.5 − 0.5| = 1 ≤ w: inside
  EXPECT_DOUBLE_EQ(box(-0.4), 0.8);
  EXPECT_DOUBLE_EQ(box(-0.6), 0);
  const Emphasis gauss = parse_emphasis("gaussian:2:-1");
  EXPECT_DOUBLE_EQ(gauss(-1), 1);
  EXPECT_DOUBLE_EQ(gauss(1), std::exp(-0.5));  // one width from the offset
  EXPECT_DOUBLE_EQ(gauss.peak, 1);
  EXPECT_DOUBLE_EQ(tent(std::numeric_limits<double>::quiet_NaN()), 0);
}

TEST(Emphasis, ParseErrorsNameTheOption) {
  for (const char* bad : {"", "tent", "tent:", "tent:0", "tent:-1", "blob:1", "tent:x",
                          "tent:1:y", "tent:1:0:1.5", "tent:1:0:0", "tent:1:0:1:2", "tent:inf",
                          " tent:1", "tent: 1"}) {
    try {
      parse_emphasis(bad, "--emphasis");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), "--emphasis") << bad;
    }
  }
}

}  // namespace
}  // namespace volsig::tf
