// SPDX-License-Identifier: MIT
#pragma once
// The sampling and reconstruction study (METHODS.md §9–§10): why value × |∇f|
// histograms of unstructured data lose their arcs, and how sampling, reconstruction,
// smoothing and outlier removal fix them. run_study computes every number and histogram
// of the report as plain data; write_report (report.hpp) turns it into HTML + JSON + PNG.
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "volsig/histogram.hpp"
#include "volsig/synth.hpp"

namespace volsig::study {

// ---- Building blocks (METHODS.md §9, §10) ------------------------------------------

// Gap fraction: of the bins the curve y = curve(x) passes through (x over the histogram's
// first axis, sampled densely enough to visit every bin it crosses), the fraction that
// hold no sample. 0 = an unbroken arc. Bins whose curve value is outside the y range are
// not part of the curve.
double gap_fraction(const hist::Histogram& h, const std::function<double(double)>& curve);

// Five-number summary of a metric over the samples where it is defined.
struct Summary {
  double min = 0, max = 0, mean = 0, median = 0, p99 = 0;
  std::uint64_t count = 0;     // samples where defined
  std::uint64_t excluded = 0;  // samples where undefined (RM, DP: a zero magnitude)
};
Summary summarize(std::span<const double> values, std::uint64_t excluded = 0);

// Gap fraction along the arc DETECTED in a value × |∇f| histogram, for data without an
// analytic solution (--data): for each value bin (x) the column above the lowest
// `skip_rows` |∇f| rows (the flat regions pile up there); the feet are the first and
// last value bins whose column holds any sample; the result is the fraction of value bins
// between the feet (inclusive) whose column is empty. 0 = no value is missing from the
// arc. 0 when no column holds a sample.
double detected_arc_gap_fraction(const hist::Histogram& h, int skip_rows);

// Per-sample reconstruction metrics of reconstructed gradients g_r against analytic g_a
// (METHODS.md §10): DM = ||g_r| − |g_a||, RM = |g_a|/|g_r|, LDV = |g_a − g_r|,
// DP = ĝ_a · ĝ_r. RM and DP are NaN where either magnitude is zero.
struct GradientMetrics {
  std::vector<double> dm, rm, ldv, dp;
};
GradientMetrics gradient_metrics(std::span<const float> ax, std::span<const float> ay,
                                 std::span<const float> az, std::span<const float> rx,
                                 std::span<const float> ry, std::span<const float> rz);

// ---- The study ----------------------------------------------------------------------

struct StudyOptions {
  bool quick = false;            // smaller sizes: finishes in under a minute (tests)
  std::uint64_t seed = 1;
  std::vector<int> only;         // section numbers 1..11; empty = all (11 with reference_case)
  std::string data_file;         // --data: sections 5–9 on this dataset instead of the sphere
  std::string real_data;         // a real dataset for sections 8–9 (empty: none)
  std::string real_mesh;         // a real mesh for section 9 (empty: none)
  // Section 11: an OpenFOAM case that wrote gradTx/gradTy/gradTz beside T (empty: the
  // section does not run).
  std::string reference_case;
  int bins = 0;                  // histogram bins per axis; 0: 512, or 256 with quick
  // Called with a stage description and the overall fraction done, from the calling thread.
  std::function<void(const std::string& stage, double fraction)> progress;
};

// One histogram of the report.
struct Figure {
  std::string id;       // file-name safe, unique in the report: "s1_mc_1e5_gradmag"
  std::string title;    // printed on the picture
  std::string caption;  // one sentence under it
  hist::Histogram histogram;
};

// A named number of the report (gap fractions, counts, timings).
struct Value {
  std::string key;    // JSON key, unique within the section: "gap_fraction_mc_1e5"
  std::string label;  // human text
  double value = 0;
};

// Metrics of one reconstruction method (sections 5–7).
struct MethodMetrics {
  std::string method;     // "prewitt", "ls6", "wls", "wls-dc", "knn-ls", "knn-wls", "knn-wls-dc"
  std::string data_kind;  // "grid" or "mesh"; "openfoam" in section 11
  std::uint64_t samples = 0;
  Summary dm, rm, ldv, dp;
  // f'' against the analytic second derivative, |f''_r − f''_a|, per f'' method used
  // with this gradient ("laplacian", "twice", "hessian").
  std::vector<std::pair<std::string, Summary>> d2_error;
};

struct Section {
  int number = 0;          // 1..11
  std::string id;          // "sampling", "grids", "unstructured", "width", "grid_reconstruction",
                           // "mesh_reconstruction", "metrics", "smoothing", "outliers", "conclusions",
                           // "real_gradients"
  std::string title;
  std::string text;        // a short paragraph: what was done, sizes, parameters
  std::vector<Figure> figures;
  std::vector<Value> values;
  std::vector<MethodMetrics> metrics;  // sections 5–7
  double seconds = 0;      // time it took
};

struct StudyResult {
  StudyOptions options;
  std::string subject;               // "the blurred sphere" or the --data file
  std::vector<Section> sections;     // in order, only those run
  std::vector<std::string> conclusions;  // generated from the measured numbers (section 10)
  double seconds = 0;
};

// Runs the study (every section in options.only, or all). Deterministic for a seed.
// Throws volsig::Error on bad options (unknown section, unreadable --data file).
StudyResult run_study(const StudyOptions& options);

// The metrics table of sections 5–6 alone (grid and mesh reconstruction on the sphere).
std::vector<MethodMetrics> metrics_table(const StudyOptions& options);

}  // namespace volsig::study
