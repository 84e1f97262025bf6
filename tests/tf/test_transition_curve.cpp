// SPDX-License-Identifier: MIT
// Key-frame transition curves (METHODS.md §7): presets at s = 0, ½, 1; the monotone curve
// against scipy.interpolate.PchipInterpolator, monotone and through its points for random
// monotone control points; validation and names.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/tf.hpp"

namespace volsig::tf {
namespace {

using Points = std::vector<std::pair<double, double>>;
using Kind = TransitionCurve::Kind;

TransitionCurve monotone(Points p) { return TransitionCurve{.kind = Kind::monotone, .points = std::move(p)}; }

TEST(TransitionCurve, Presets) {
  const TransitionCurve linear{}, ease{.kind = Kind::ease_in_out, .points = {}},
      hold{.kind = Kind::hold, .points = {}};
  EXPECT_DOUBLE_EQ(linear(0), 0);
  EXPECT_DOUBLE_EQ(linear(0.5), 0.5);
  EXPECT_DOUBLE_EQ(linear(1), 1);
  EXPECT_DOUBLE_EQ(ease(0), 0);
  EXPECT_DOUBLE_EQ(ease(0.5), 0.5);
  EXPECT_DOUBLE_EQ(ease(1), 1);
  EXPECT_DOUBLE_EQ(ease(0.25), 3.0 / 16 - 2.0 / 64);  // 3s² − 2s³
  EXPECT_DOUBLE_EQ(hold(0), 0);
  EXPECT_DOUBLE_EQ(hold(0.5), 0);
  EXPECT_DOUBLE_EQ(hold(0.999), 0);
  EXPECT_DOUBLE_EQ(hold(1), 1);
  EXPECT_DOUBLE_EQ(linear(-2), 0);  // s clamped
  EXPECT_DOUBLE_EQ(ease(3), 1);
}

// scipy's PchipInterpolator through each point set, at n + 1 evenly spaced s (one
// Python run: importing scipy is the slow part).
std::vector<std::vector<double>> scipy_pchip(const std::vector<Points>& sets, int n) {
  std::vector<std::string> args{std::to_string(n)};
  for (const Points& p : sets) {
    std::ostringstream arg;
    arg.precision(17);
    for (const auto& [x, y] : p) arg << x << ":" << y << ",";
    args.push_back(arg.str());
  }
  const auto r = volsig::test::run_python(R"(
import sys, numpy as np
from scipy.interpolate import PchipInterpolator
s = np.linspace(0, 1, int(sys.argv[1]) + 1)
for a in sys.argv[2:]:
    pts = [tuple(map(float, q.split(":"))) for q in a.split(",") if q]
    x, y = zip(*pts)
    print(*("%.17g" % v for v in PchipInterpolator(x, y)(s)))
)",
                                          args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::vector<double>> out;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream in(line);
    out.emplace_back();
    for (double v; in >> v;) out.back().push_back(v);
  }
  return out;
}

TEST(TransitionCurve, MonotoneMatchesScipyPchip) {
  const std::vector<Points> sets = {
      {{0, 0}, {1, 1}},
      {{0, 0}, {0.3, 0.6}, {1, 1}},
      {{0, 0}, {0.2, 0.1}, {0.5, 0.5}, {0.6, 0.5}, {1, 1}},  // a flat stretch
      {{0, 0}, {0.1, 0.5}, {0.15, 0.55}, {0.9, 0.6}, {1, 1}},  // steep, then slow
      {{0, 0}, {0.05, 0.01}, {0.5, 0.02}, {0.95, 0.98}, {1, 1}},
  };
  constexpr int n = 200;
  const auto want = scipy_pchip(sets, n);
  ASSERT_EQ(want.size(), sets.size());
  for (std::size_t k = 0; k < sets.size(); ++k) {
    const TransitionCurve c = monotone(sets[k]);
    ASSERT_NO_THROW(c.validate());
    ASSERT_EQ(want[k].size(), static_cast<std::size_t>(n + 1));
    for (int i = 0; i <= n; ++i)
      EXPECT_NEAR(c(i / static_cast<double>(n)), want[k][i], 1e-12) << "set " << k << ", s " << i;
  }
}

TEST(TransitionCurve, MonotoneAndThroughItsPointsForRandomControlPoints) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 50; ++trial) {
    const int inner = 1 + trial % 6;
    std::vector<double> xs, ys;
    for (int i = 0; i < inner; ++i) {
      xs.push_back(u(rng));
      // Every third trial has repeated y values (flat stretches).
      ys.push_back(trial % 3 == 0 ? std::round(u(rng) * 3) / 3 : u(rng));
    }
    std::sort(xs.begin(), xs.end());
    std::sort(ys.begin(), ys.end());
    Points p{{0, 0}};
    for (int i = 0; i < inner; ++i)
      if (xs[i] > p.back().first + 1e-6 && xs[i] < 1 - 1e-6) p.emplace_back(xs[i], ys[i]);
    p.emplace_back(1, 1);
    const TransitionCurve c = monotone(p);
    ASSERT_NO_THROW(c.validate());
    for (const auto& [x, y] : p) EXPECT_NEAR(c(x), y, 1e-12) << "trial " << trial;
    double last = 0;
    for (int i = 0; i <= 5000; ++i) {
      const double w = c(i / 5000.0);
      EXPECT_GE(w, last - 1e-14) << "trial " << trial << " s " << i / 5000.0;
      EXPECT_GE(w, -1e-14);
      EXPECT_LE(w, 1 + 1e-14);
      last = w;
    }
  }
}

TEST(TransitionCurve, Validation) {
  const auto field_of = [](const TransitionCurve& c) -> std::string {
    try {
      c.validate("timeline.curves[0]");
    } catch (const Error& e) {
      return e.field();
    }
    return "(valid)";
  };
  EXPECT_EQ(field_of(monotone({{0, 0}, {0.5, 0.3}, {1, 1}})), "(valid)");
  EXPECT_EQ(field_of(monotone({})), "timeline.curves[0].points");
  EXPECT_EQ(field_of(monotone({{0, 0}})), "timeline.curves[0].points");
  EXPECT_EQ(field_of(monotone({{0, 0.1}, {1, 1}})), "timeline.curves[0].points[0]");
  EXPECT_EQ(field_of(monotone({{0, 0}, {1, 0.9}})), "timeline.curves[0].points[1]");
  EXPECT_EQ(field_of(monotone({{0, 0}, {0.9, 0.5}, {0.95, 1}})), "timeline.curves[0].points[2]");
  EXPECT_EQ(field_of(monotone({{0, 0}, {0.5, 0.6}, {0.4, 0.7}, {1, 1}})),
            "timeline.curves[0].points[2]");  // x decreases
  EXPECT_EQ(field_of(monotone({{0, 0}, {0.4, 0.6}, {0.6, 0.5}, {1, 1}})),
            "timeline.curves[0].points[2]");  // y decreases
  EXPECT_EQ(field_of(TransitionCurve{.kind = Kind::hold, .points = {{0, 0}, {1, 1}}}),
            "timeline.curves[0].points");
  EXPECT_EQ(field_of(TransitionCurve{.kind = Kind::ease_in_out, .points = {}}), "(valid)");
}

TEST(TransitionCurve, Names) {
  for (const auto k : {Kind::linear, Kind::ease_in_out, Kind::hold, Kind::monotone})
    EXPECT_EQ(parse_curve_kind(curve_kind_name(k)), k);
  EXPECT_STREQ(curve_kind_name(Kind::ease_in_out), "ease-in-out");
  EXPECT_FALSE(parse_curve_kind("ease_in_out"));
  EXPECT_FALSE(parse_curve_kind("cubic"));
}

}  // namespace
}  // namespace volsig::tf
