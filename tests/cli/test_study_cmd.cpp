// SPDX-License-Identifier: MIT
// `volsig study sphere --quick`: its summary.json checked for internal
// consistency — metric bounds, counts that add up, LS = WLS on the regular 6-neighbour
// stencil, gap fractions that fall with the sample count — determinism for a seed, and
// bad usage. The quick run takes up to a minute, so it runs once: under CTest as the
// fixture StudyCmd.quick_run (its folder in $VOLSIG_STUDY_REPORT), otherwise once per
// process here.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace volsig {
namespace {

using nlohmann::json;
using test::read_text;
using test::run_cli;
using test::TempDir;
namespace fs = std::filesystem;

struct QuickReport {
  fs::path dir;
  json summary;
  std::string error;  // why there is no report
  std::unique_ptr<TempDir> own;
};

const QuickReport& quick_report() {
  static const QuickReport report = [] {
    QuickReport r;
    if (const char* env = std::getenv("VOLSIG_STUDY_REPORT"); env && *env) {
      r.dir = env;
    } else {
      r.own = std::make_unique<TempDir>();
      r.dir = r.own->path() / "report";
      const auto res = run_cli({"study", "sphere", "--quick", "-o", r.dir.string(), "-q"});
      if (res.exit_code != 0) r.error = "volsig study failed (" + std::to_string(res.exit_code) + "): " + res.err;
    }
    if (r.error.empty()) {
      if (!fs::is_regular_file(r.dir / "summary.json"))
        r.error = (r.dir / "summary.json").string() + " is missing";
      else
        r.summary = json::parse(read_text(r.dir / "summary.json"));
    }
    return r;
  }();
  return report;
}

#define REQUIRE_QUICK_REPORT()                                   \
  const QuickReport& report = quick_report();                     \
  ASSERT_TRUE(report.error.empty()) << report.error;              \
  const json& summary = report.summary

const json* section(const json& summary, int number) {
  for (const auto& s : summary["sections"])
    if (s["number"] == number) return &s;
  return nullptr;
}

double value(const json& s, const std::string& key) {
  const auto& v = s["values"];
  if (!v.contains(key) || !v[key].is_number()) {
    ADD_FAILURE() << "section " << s["number"] << " has no number '" << key << "'";
    return std::nan("");
  }
  return v[key].get<double>();
}

// Section 11 runs when the study finds the OpenFOAM flange (its default reference case).
bool flange_present() {
  std::error_code ec;
  return !test::shared_data().empty() &&
         fs::is_regular_file(test::shared_data() / "openfoam_flange" / "flange.foam", ec);
}

TEST(StudyCmd, QuickRunHasAllTenSectionsInOrder) {
  REQUIRE_QUICK_REPORT();
  EXPECT_EQ(summary["quick"], true);
  EXPECT_TRUE(summary["seed"].is_number_unsigned());
  ASSERT_EQ(summary["sections"].size(), flange_present() ? 11u : 10u);
  if (flange_present()) {
    EXPECT_EQ(summary["sections"][10]["number"], 11);
  }
  for (int n = 1; n <= 10; ++n) {
    const json& s = summary["sections"][static_cast<std::size_t>(n - 1)];
    EXPECT_EQ(s["number"], n);
    EXPECT_FALSE(s["title"].get<std::string>().empty()) << n;
    EXPECT_GE(s["seconds"].get<double>(), 0.0) << n;
  }
  EXPECT_FALSE(summary["conclusions"].empty());
  EXPECT_TRUE(fs::is_regular_file(report.dir / "index.html"));
}

TEST(StudyCmd, MetricsAreWithinTheirBoundsAndCountsAddUp) {
  REQUIRE_QUICK_REPORT();
  int methods = 0;
  for (const auto& s : summary["sections"])
    for (const auto& m : s["metrics"]) {
      ++methods;
      const std::string what = "section " + s["number"].dump() + " " + m["method"].get<std::string>();
      const auto samples = m["samples"].get<std::uint64_t>();
      EXPECT_GT(samples, 0u) << what;
      for (const char* k : {"dm", "rm", "ldv", "dp"}) {
        const json& x = m[k];
        ASSERT_TRUE(x["min"].is_number() && x["max"].is_number()) << what << " " << k;
        EXPECT_LE(x["min"].get<double>(), x["median"].get<double>()) << what << " " << k;
        EXPECT_LE(x["median"].get<double>(), x["p99"].get<double>() + 1e-12) << what << " " << k;
        EXPECT_LE(x["p99"].get<double>(), x["max"].get<double>()) << what << " " << k;
        EXPECT_LE(x["min"].get<double>(), x["mean"].get<double>()) << what << " " << k;
        EXPECT_LE(x["mean"].get<double>(), x["max"].get<double>()) << what << " " << k;
      }
      EXPECT_GE(m["dm"]["min"].get<double>(), 0.0) << what;
      EXPECT_GE(m["ldv"]["min"].get<double>(), 0.0) << what;
      EXPECT_GE(m["rm"]["min"].get<double>(), 0.0) << what;
      EXPECT_GE(m["dp"]["min"].get<double>(), -1.0 - 1e-9) << what;
      EXPECT_LE(m["dp"]["max"].get<double>(), 1.0 + 1e-9) << what;
      for (const char* k : {"rm", "dp"})
        EXPECT_EQ(m[k]["count"].get<std::uint64_t>() + m[k]["excluded"].get<std::uint64_t>(), samples)
            << what << " " << k;
      for (const char* k : {"dm", "ldv"}) EXPECT_EQ(m[k]["count"].get<std::uint64_t>(), samples) << what << " " << k;
      for (const auto& [name, d2] : m["d2_error"].items()) EXPECT_GE(d2["min"].get<double>(), 0.0) << what << " " << name;
    }
  EXPECT_GE(methods, 8) << "sections 5 and 6 report every reconstruction method";
}

TEST(StudyCmd, MeshGradientsAgreeWithTheSolversOwnOnTheFlange) {
  if (!flange_present()) GTEST_SKIP() << "../shared/data/openfoam_flange is absent";
  REQUIRE_QUICK_REPORT();
  const json* s11 = section(summary, 11);
  ASSERT_NE(s11, nullptr);
  // 7,189 points at t = 1, 2, 3. T varies by up to 300 K across the flange and in time,
  // so a gradient compared at the wrong time or point, or with its components mixed,
  // is far off; the point fits and OpenFOAM's cell gradient agree in direction nearly
  // everywhere, and in magnitude to some ten per cent (its cell-to-point interpolation
  // and the fits' smoothing differ).
  EXPECT_EQ(value(*s11, "points"), 7189);
  EXPECT_EQ(value(*s11, "times"), 3);
  for (const char* m : {"knn-ls", "knn-wls", "knn-wls_ring1"}) {
    EXPECT_GT(value(*s11, std::string("median_dp_") + m), 0.99) << m;
    EXPECT_LT(value(*s11, std::string("median_relative_ldv_") + m), 0.25) << m;
  }
  for (const auto& m : (*s11)["metrics"]) EXPECT_EQ(m["samples"], 3 * 7189) << m["method"];
}

TEST(StudyCmd, EveryFigureListedHasItsPicture) {
  REQUIRE_QUICK_REPORT();
  const std::string html = read_text(report.dir / "index.html");
  int figures = 0;
  for (const auto& s : summary["sections"])
    for (const auto& f : s["figures"]) {
      ++figures;
      const std::string file = f["file"];
      ASSERT_TRUE(fs::is_regular_file(report.dir / file)) << file;
      EXPECT_EQ(read_text(report.dir / file).substr(0, 4), "\x89PNG") << file;
      EXPECT_NE(html.find("src=\"" + file + "\""), std::string::npos) << file;
      EXPECT_EQ(f["bins"].size(), f["ranges"].size()) << file;
      EXPECT_GT(f["samples"].get<std::uint64_t>(), 0u) << file;
    }
  EXPECT_GE(figures, 20);
}

TEST(StudyCmd, LsAndWlsCoincideOnTheRegularSixNeighbourStencil) {
  REQUIRE_QUICK_REPORT();
  const json* s5 = section(summary, 5);
  ASSERT_NE(s5, nullptr);
  // On the 6-neighbour stencil LS is the central difference, and WLS with symmetric
  // weights is LS: both differences are float round-off only.
  EXPECT_LT(value(*s5, "max_abs_difference_ls6_central"), 1e-3);
  EXPECT_LT(value(*s5, "max_abs_difference_wls6_ls6"), 1e-3);
}

TEST(StudyCmd, GapFractionFallsWhenTheSampleCountRises) {
  REQUIRE_QUICK_REPORT();
  const json* s1 = section(summary, 1);
  ASSERT_NE(s1, nullptr);
  const double g1 = value(*s1, "gap_fraction_mc_1e5"), g4 = value(*s1, "gap_fraction_mc_4e5");
  EXPECT_GE(g1, 0.0);
  EXPECT_LE(g1, 1.0);
  EXPECT_LT(g4, g1);
  EXPECT_LT(value(*s1, "gap_fraction_d2_mc_4e5"), value(*s1, "gap_fraction_d2_mc_1e5"));
}

TEST(StudyCmd, SameSeedGivesIdenticalSectionOne) {
  REQUIRE_QUICK_REPORT();
  const json* first = section(summary, 1);
  ASSERT_NE(first, nullptr);
  TempDir dir;
  const auto res = run_cli({"study", "sphere", "--quick", "--only", "1", "--seed", summary["seed"].dump(),
                            "-o", dir.path().string(), "-q"});
  ASSERT_EQ(res.exit_code, 0) << res.err;
  const json again = json::parse(read_text(dir / "summary.json"));
  ASSERT_EQ(again["sections"].size(), 1u);
  const json& second = again["sections"][0];
  EXPECT_EQ(second["values"], (*first)["values"]);
  ASSERT_EQ(second["figures"].size(), (*first)["figures"].size());
  for (std::size_t i = 0; i < second["figures"].size(); ++i) {
    json a = (*first)["figures"][i], b = second["figures"][i];
    EXPECT_EQ(a, b);
    const std::string file = a["file"];
    EXPECT_EQ(read_text(report.dir / file), read_text(dir / file)) << file << " differs";
  }
}

TEST(StudyCmd, UnknownSectionIsAnError) {
  TempDir dir;
  const auto res = run_cli({"study", "sphere", "--quick", "--only", "99", "-o", (dir / "r").string()});
  EXPECT_EQ(res.exit_code, 2);
  EXPECT_EQ(res.err.rfind("volsig: error: ", 0), 0u) << res.err;
  EXPECT_NE(res.err.find("--only"), std::string::npos) << res.err;
  EXPECT_EQ(std::count(res.err.begin(), res.err.end(), '\n'), 1) << res.err;
  EXPECT_FALSE(fs::exists(dir / "r"));
}

TEST(StudyCmd, UnknownOrMissingSubjectIsAnError) {
  TempDir dir;
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"study", "cube", "--quick", "-o", (dir / "r").string()},
        std::vector<std::string>{"study", "--quick", "-o", (dir / "r").string()}}) {
    const auto res = run_cli(args);
    EXPECT_EQ(res.exit_code, 2) << args[1];
    EXPECT_EQ(res.err.rfind("volsig: error: ", 0), 0u) << res.err;
    EXPECT_NE(res.err.find("sphere"), std::string::npos) << res.err;
  }
  EXPECT_FALSE(fs::exists(dir / "r"));
}

TEST(StudyCmd, BadFilesAndOptionsAreErrors) {
  TempDir dir;
  test::write_text(dir / "file", "not a folder");
  const std::vector<std::vector<std::string>> cases{
      {"study", "sphere", "--quick", "-o", (dir / "file").string()},
      {"study", "--data", (dir / "missing.nrrd").string(), "-o", (dir / "r").string()},
      {"study", "sphere", "--real", (dir / "missing.nrrd").string(), "-o", (dir / "r").string()},
      {"study", "sphere", "--bins", "5000", "-o", (dir / "r").string()},
      {"study", "sphere", "--only", "1,x", "-o", (dir / "r").string()}};
  for (const auto& args : cases) {
    const auto res = run_cli(args);
    EXPECT_EQ(res.exit_code, 2) << args[2] << " " << args[3];
    EXPECT_EQ(res.err.rfind("volsig: error: ", 0), 0u) << res.err;
  }
  EXPECT_FALSE(fs::exists(dir / "r"));
}

}  // namespace
}  // namespace volsig
