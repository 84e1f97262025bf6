// SPDX-License-Identifier: MIT
// The study report writer (write_report, summary_json) on a StudyResult built here, so
// its layout, escaping and schema are checked independently of the study's numbers.
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "support/test_support.hpp"
#include "volsig/error.hpp"
#include "volsig/report.hpp"

namespace volsig {
namespace {

using nlohmann::json;
using test::read_text;
using test::TempDir;
namespace fs = std::filesystem;

// An arc y = 4x(1 − x) sampled at n points, as a 64 × 48 value × gradmag histogram.
hist::Histogram arc_histogram(int n) {
  std::vector<float> x(n), y(n);
  for (int i = 0; i < n; ++i) {
    x[i] = static_cast<float>(i) / static_cast<float>(n - 1);
    y[i] = 4.0f * x[i] * (1.0f - x[i]);
  }
  x.push_back(std::numeric_limits<float>::quiet_NaN());  // one non-finite sample
  y.push_back(0.5f);
  const std::vector<hist::Axis> axes{{Quantity::value, 64, 0.0, 1.0}, {Quantity::gradmag, 48, 0.0, 1.0}};
  return hist::histogram(axes, {x, y});
}

study::Summary summary(double lo, double hi, std::uint64_t count, std::uint64_t excluded) {
  return {.min = lo, .max = hi, .mean = (lo + hi) / 2, .median = (lo + hi) / 2, .p99 = hi,
          .count = count, .excluded = excluded};
}

study::StudyResult sample_result() {
  study::StudyResult r;
  r.options.seed = 7;
  r.options.quick = true;
  r.options.bins = 256;
  r.subject = "the blurred sphere <R=1/3> & \"friends\"";
  r.seconds = 12.5;
  study::Section s1;
  s1.number = 1;
  s1.id = "sampling";
  s1.title = "Sampling, analytic values";
  s1.text = "Monte Carlo with 10^5 samples; f' < 100 & more.";
  s1.values = {{"gap_fraction_mc_1e5", "Gap fraction, 10^5 samples", 0.25},
               {"undefined", "Not measured", std::numeric_limits<double>::quiet_NaN()}};
  s1.figures = {{"s1_arc", "Arc <1>", "An arc of 1000 points.", arc_histogram(1000)},
                {"s1_sparse", "Sparse arc", "Only 50 points.", arc_histogram(50)}};
  s1.seconds = 1.25;
  study::Section s5;
  s5.number = 5;
  s5.id = "grid_reconstruction";
  s5.title = "Reconstruction on grids";
  study::MethodMetrics m;
  m.method = "prewitt";
  m.data_kind = "grid";
  m.samples = 1000;
  m.dm = summary(0, 2, 1000, 0);
  m.rm = summary(0.5, 1.5, 990, 10);
  m.ldv = summary(0, 3, 1000, 0);
  m.dp = summary(-0.25, 1, 990, 10);
  m.d2_error = {{"laplacian", summary(0, 9, 1000, 0)}, {"hessian", summary(0, 4, 1000, 0)}};
  s5.metrics = {m};
  s5.figures = {{"s5_prewitt", "Prewitt", "", arc_histogram(200)}};
  study::Section s10;
  s10.number = 10;
  s10.id = "conclusions";
  s10.title = "Conclusions";
  r.sections = {s1, s5, s10};
  r.conclusions = {"LS approximates magnitude better on grids (mean DM 0.1 < 0.2).",
                   "The Hessian path beats twice-applied Prewitt for f''."};
  return r;
}

TEST(StudyReport, WritesEveryFileAtomically) {
  TempDir dir;
  const auto out = dir / "report";  // does not exist yet: created with images/
  study::write_report(sample_result(), out);
  for (const char* f : {"index.html", "summary.json", "images/s1_arc.png", "images/s1_sparse.png",
                        "images/s5_prewitt.png"}) {
    ASSERT_TRUE(fs::is_regular_file(out / f)) << f;
    EXPECT_GT(fs::file_size(out / f), 0u) << f;
  }
  const std::string png = read_text(out / "images/s1_arc.png");
  EXPECT_EQ(png.substr(1, 3), "PNG");
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find("volsig-tmp"), std::string::npos) << e.path();
}

TEST(StudyReport, SummaryJsonFollowsTheSchema) {
  const auto r = sample_result();
  const json j = json::parse(study::summary_json(r));
  EXPECT_EQ(j["subject"], r.subject);
  EXPECT_EQ(j["seed"], 7);
  EXPECT_EQ(j["quick"], true);
  EXPECT_EQ(j["bins"], 256);
  EXPECT_EQ(j["real_data"], "");
  EXPECT_DOUBLE_EQ(j["seconds"].get<double>(), 12.5);
  ASSERT_EQ(j["sections"].size(), 3u);
  const json& s1 = j["sections"][0];
  EXPECT_EQ(s1["number"], 1);
  EXPECT_EQ(s1["id"], "sampling");
  EXPECT_DOUBLE_EQ(s1["values"]["gap_fraction_mc_1e5"].get<double>(), 0.25);
  EXPECT_TRUE(s1["values"]["undefined"].is_null());  // NaN has no JSON number
  ASSERT_EQ(s1["figures"].size(), 2u);
  const json& f = s1["figures"][0];
  EXPECT_EQ(f["file"], "images/s1_arc.png");
  EXPECT_EQ(f["samples"], 1000);
  EXPECT_EQ(f["nonfinite"], 1);
  EXPECT_EQ(f["axes"], json({"value", "gradmag"}));
  EXPECT_EQ(f["bins"], json({64, 48}));
  EXPECT_EQ(f["ranges"], json({{0.0, 1.0}, {0.0, 1.0}}));
  const json& m = j["sections"][1]["metrics"][0];
  EXPECT_EQ(m["method"], "prewitt");
  EXPECT_EQ(m["data_kind"], "grid");
  EXPECT_EQ(m["samples"], 1000);
  for (const char* k : {"dm", "rm", "ldv", "dp"})
    for (const char* field : {"min", "max", "mean", "median", "p99", "count", "excluded"})
      EXPECT_TRUE(m[k].contains(field)) << k << "." << field;
  EXPECT_EQ(m["rm"]["count"].get<int>() + m["rm"]["excluded"].get<int>(), 1000);
  EXPECT_DOUBLE_EQ(m["dp"]["min"].get<double>(), -0.25);
  EXPECT_DOUBLE_EQ(m["d2_error"]["hessian"]["max"].get<double>(), 4.0);
  EXPECT_EQ(j["conclusions"].size(), 2u);
}

TEST(StudyReport, HtmlIsEscapedSelfContainedAndComplete) {
  TempDir dir;
  study::write_report(sample_result(), dir.path());
  const std::string html = read_text(dir / "index.html");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("the blurred sphere &lt;R=1/3&gt; &amp; &quot;friends&quot;"), std::string::npos);
  EXPECT_NE(html.find("f&#39; &lt; 100 &amp; more"), std::string::npos);
  EXPECT_EQ(html.find("<R=1/3>"), std::string::npos);
  for (const char* external : {"http://", "https://", "<script", "<link", "@import", "url("})
    EXPECT_EQ(html.find(external), std::string::npos) << external;
  for (const char* id : {"id=\"s1\"", "id=\"s5\"", "id=\"s10\"", "href=\"#s1\"", "href=\"#s5\"",
                         "href=\"#s10\""})
    EXPECT_NE(html.find(id), std::string::npos) << id;
  for (const char* img : {"src=\"images/s1_arc.png\" alt=\"Arc &lt;1&gt;\"", "src=\"images/s1_sparse.png\"",
                          "src=\"images/s5_prewitt.png\""})
    EXPECT_NE(html.find(img), std::string::npos) << img;
  EXPECT_NE(html.find("gap_fraction_mc_1e5"), std::string::npos);
  EXPECT_NE(html.find("<td>0.25</td>"), std::string::npos);
  EXPECT_NE(html.find("n/a"), std::string::npos);  // the NaN value
  EXPECT_NE(html.find("<td class=\"l\">RM</td>"), std::string::npos);
  EXPECT_NE(html.find("hessian"), std::string::npos);
  EXPECT_NE(html.find("<li>The Hessian path beats twice-applied Prewitt for f&#39;&#39;.</li>"),
            std::string::npos);
  EXPECT_NE(html.find("Seed 7"), std::string::npos);
  EXPECT_NE(html.find("quick run"), std::string::npos);
  EXPECT_NE(html.find("No real dataset was given"), std::string::npos);
}

TEST(StudyReport, ConclusionsWithoutTheirSectionStillAppear) {
  auto r = sample_result();
  r.sections.pop_back();  // no section 10
  TempDir dir;
  study::write_report(r, dir.path());
  const std::string html = read_text(dir / "index.html");
  EXPECT_NE(html.find("id=\"conclusions\""), std::string::npos);
  EXPECT_NE(html.find("href=\"#conclusions\""), std::string::npos);
}

TEST(StudyReport, HeaderNamesTheRealDatasets) {
  auto r = sample_result();
  r.options.real_data = "data/tooth <1>.nrrd";
  TempDir dir;
  study::write_report(r, dir.path());
  const std::string html = read_text(dir / "index.html");
  EXPECT_NE(html.find("Real dataset: data/tooth &lt;1&gt;.nrrd"), std::string::npos);
  EXPECT_NE(html.find("real mesh: none"), std::string::npos);
  EXPECT_EQ(json::parse(read_text(dir / "summary.json"))["real_data"], r.options.real_data);
}

TEST(StudyReport, SameResultGivesIdenticalFiles) {
  TempDir a, b;
  study::write_report(sample_result(), a.path());
  study::write_report(sample_result(), b.path());
  for (const char* f : {"index.html", "summary.json", "images/s1_arc.png"})
    EXPECT_EQ(read_text(a / f), read_text(b / f)) << f;
}

TEST(StudyReport, RejectsUnsafeOrDuplicateFigureIds) {
  TempDir dir;
  auto bad = sample_result();
  bad.sections[0].figures[0].id = "../escape";
  EXPECT_THROW(study::write_report(bad, dir.path()), Error);
  EXPECT_FALSE(fs::exists(dir / "index.html"));
  EXPECT_FALSE(fs::exists(dir.path().parent_path() / "escape.png"));
  auto twice = sample_result();
  twice.sections[1].figures[0].id = "s1_arc";
  EXPECT_THROW(study::write_report(twice, dir.path()), Error);
}

}  // namespace
}  // namespace volsig
