// SPDX-License-Identifier: MIT
// run_study in quick mode: the internal consistency the issue asks of the summary
// (metric bounds, counts, LS = WLS on the 6-neighbour stencil, gap fraction falling with
// sample count), determinism and option validation. One quick run is shared by the suite.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <string>

#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/study.hpp"

namespace volsig::study {
namespace {

const StudyResult& quick_result() {
  static const StudyResult r = [] {
    StudyOptions o;
    o.quick = true;
    o.seed = 7;
    return run_study(o);
  }();
  return r;
}

const Section* find_section(const StudyResult& r, int n) {
  for (const Section& s : r.sections)
    if (s.number == n) return &s;
  return nullptr;
}

double value(const Section& s, const std::string& key) {
  for (const Value& v : s.values)
    if (v.key == key) return v.value;
  ADD_FAILURE() << "no value " << key << " in section " << s.number;
  return 0;
}

TEST(StudyQuick, RunsEverySectionInOrder) {
  const StudyResult& r = quick_result();
  ASSERT_EQ(r.sections.size(), 10u);
  for (int n = 1; n <= 10; ++n) EXPECT_EQ(r.sections[static_cast<std::size_t>(n - 1)].number, n);
  EXPECT_FALSE(r.conclusions.empty());
  std::map<std::string, int> ids;
  for (const Section& s : r.sections)
    for (const Figure& f : s.figures) EXPECT_EQ(++ids[f.id], 1) << "duplicate figure id " << f.id;
  std::printf("quick study: %.1f s\n", r.seconds);
}

TEST(StudyQuick, MetricBoundsAndCountsAddUp) {
  const Section* s7 = find_section(quick_result(), 7);
  ASSERT_NE(s7, nullptr);
  ASSERT_EQ(s7->metrics.size(), 7u);
  for (const MethodMetrics& m : s7->metrics) {
    SCOPED_TRACE(m.method);
    EXPECT_GT(m.samples, 0u);
    EXPECT_GE(m.dp.min, -1.0);
    EXPECT_LE(m.dp.max, 1.0);
    EXPECT_GE(m.dm.min, 0.0);
    EXPECT_GE(m.ldv.min, 0.0);
    EXPECT_GT(m.rm.min, 0.0);
    for (const Summary* x : {&m.dm, &m.rm, &m.ldv, &m.dp}) {
      EXPECT_EQ(x->count + x->excluded, m.samples);
      EXPECT_LE(x->min, x->median);
      EXPECT_LE(x->median, x->p99);
      EXPECT_LE(x->p99, x->max);
    }
    EXPECT_EQ(m.dm.excluded, 0u);  // DM is defined everywhere
    EXPECT_FALSE(m.d2_error.empty());
  }
}

TEST(StudyQuick, LsAndWlsCoincideOnTheSixNeighbourStencil) {
  const Section* s5 = find_section(quick_result(), 5);
  ASSERT_NE(s5, nullptr);
  EXPECT_LT(value(*s5, "max_abs_difference_ls6_central"), 1e-3);
  EXPECT_LT(value(*s5, "max_abs_difference_wls6_ls6"), 1e-3);
}

TEST(StudyQuick, GapFractionFallsWithSampleCount) {
  const Section* s1 = find_section(quick_result(), 1);
  ASSERT_NE(s1, nullptr);
  const double g1 = value(*s1, "gap_fraction_mc_1e5"), g4 = value(*s1, "gap_fraction_mc_4e5");
  EXPECT_GT(g1, 0.0);
  EXPECT_LT(g4, g1);
  for (const Value& v : s1->values) {
    EXPECT_GE(v.value, 0.0);
    EXPECT_LE(v.value, 1.0);
  }
}

TEST(StudyQuick, SameSeedGivesIdenticalResults) {
  StudyOptions o;
  o.quick = true;
  o.seed = 7;
  o.only = {1, 6};
  const StudyResult again = run_study(o);
  ASSERT_EQ(again.sections.size(), 2u);
  const Section& a1 = again.sections[0];
  const Section& b1 = *find_section(quick_result(), 1);
  ASSERT_EQ(a1.values.size(), b1.values.size());
  for (std::size_t i = 0; i < a1.values.size(); ++i)
    EXPECT_EQ(a1.values[i].value, b1.values[i].value);
  for (std::size_t i = 0; i < a1.figures.size(); ++i)
    EXPECT_EQ(a1.figures[i].histogram.counts, b1.figures[i].histogram.counts);
  const Section& a6 = again.sections[1];
  const Section& b6 = *find_section(quick_result(), 6);
  ASSERT_EQ(a6.metrics.size(), b6.metrics.size());
  for (std::size_t i = 0; i < a6.metrics.size(); ++i) {
    EXPECT_EQ(a6.metrics[i].dm.mean, b6.metrics[i].dm.mean);
    EXPECT_EQ(a6.metrics[i].dp.median, b6.metrics[i].dp.median);
    EXPECT_EQ(a6.metrics[i].ldv.max, b6.metrics[i].ldv.max);
  }
}

TEST(StudyQuick, MetricsTableMatchesTheReport) {
  StudyOptions o;
  o.quick = true;
  o.seed = 7;
  const std::vector<MethodMetrics> table = metrics_table(o);
  const Section& s7 = *find_section(quick_result(), 7);
  ASSERT_EQ(table.size(), s7.metrics.size());
  for (std::size_t i = 0; i < table.size(); ++i) {
    EXPECT_EQ(table[i].method, s7.metrics[i].method);
    EXPECT_EQ(table[i].dm.median, s7.metrics[i].dm.median);
    EXPECT_EQ(table[i].rm.p99, s7.metrics[i].rm.p99);
  }
}

TEST(StudyQuick, OnlyRunsTheChosenSection) {
  // Section 7 alone recomputes the reconstructions of 5–6 without reporting them; its
  // progress must still rise monotonically to 1.
  for (const int n : {1, 7}) {
    StudyOptions o;
    o.quick = true;
    o.only = {n};
    double last = -1;
    o.progress = [&](const std::string& stage, double f) {
      EXPECT_GE(f, last) << stage;
      last = f;
    };
    const StudyResult r = run_study(o);
    ASSERT_EQ(r.sections.size(), 1u);
    EXPECT_EQ(r.sections[0].number, n);
    EXPECT_EQ(r.sections[0].id, n == 1 ? "sampling" : "metrics");
    EXPECT_DOUBLE_EQ(last, 1.0);
  }
}

TEST(StudyQuick, ExplicitBinCountIsKeptInQuickMode) {
  // Regression: quick mode used to turn an explicit 512 into its default of 256.
  for (const int bins : {0, 512, 96}) {
    StudyOptions o;
    o.quick = true;
    o.only = {1};
    o.bins = bins;
    const StudyResult r = run_study(o);
    const int want = bins == 0 ? 256 : bins;
    EXPECT_EQ(r.options.bins, want);
    ASSERT_FALSE(r.sections[0].figures.empty());
    EXPECT_EQ(r.sections[0].figures[0].histogram.axes[0].bins, want);
  }
}

TEST(StudyQuick, BadOptionsThrow) {
  StudyOptions o;
  o.quick = true;
  o.only = {12};
  EXPECT_THROW(run_study(o), Error);
  o.only = {11};  // section 11 needs a solver's gradients to compare with
  try {
    run_study(o);
    ADD_FAILURE() << "section 11 ran without a reference case";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("reference_case"), std::string::npos) << e.what();
  }
  o.only = {0};
  EXPECT_THROW(run_study(o), Error);
  o.only = {1};
  o.data_file = "/nonexistent/volume.nrrd";
  EXPECT_THROW(run_study(o), Error);
}

}  // namespace
}  // namespace volsig::study
