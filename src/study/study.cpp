// SPDX-License-Identifier: MIT
// run_study: the sampling and reconstruction study (METHODS.md §9–§10).
//
// What each section holds (figure ids; value keys). <m> = gradient method, <d> = f''
// method, <set> = sample-set tag. Histograms are value × f' unless named "_d2".
//  1 sampling      figures s1_mc_1e5_gradmag, s1_mc_1e5_d2, s1_mc_4e5_gradmag, s1_mc_4e5_d2;
//                  values gap_fraction_mc_1e5, gap_fraction_d2_mc_1e5, (same for mc_4e5)
//  2 grids         figures s2_grid128_{gradmag,d2}, s2_grid512_{gradmag,d2};
//                  values gap_fraction_grid128, gap_fraction_d2_grid128, (…grid512)
//  3 unstructured  figures s3_<set>_{gradmag,d2}, set ∈ regular, homogeneous, boundary;
//                  values gap_fraction_<set>, gap_fraction_d2_<set>
//  4 width         figures s4_w<b>_<set>, b ∈ 0.05, 0.09375, 0.2; values gap_fraction_w<b>_<set>
//  5 grid_reconstruction  <m> ∈ prewitt, ls6, wls, wls-dc: figures s5_<m>_gradmag,
//                  s5_<m>_hessian_d2, s5_<m>_twice_d2, s5_prewitt_laplacian_d2; values
//                  nonempty_bins_<m>, detected_gap_fraction_<m>, gap_fraction_<m> (sphere),
//                  max_abs_difference_ls6_central, max_abs_difference_wls6_ls6,
//                  metric_samples (sphere); metrics: one MethodMetrics per <m>
//  6 mesh_reconstruction  <m> ∈ knn-ls, knn-wls, knn-wls-dc: figures s6_<m>_gradmag,
//                  s6_<m>_hessian_d2, s6_<m>_twice_d2; values as section 5 plus
//                  degenerate_<m>; metrics: one MethodMetrics per <m>
//  7 metrics       metrics: all of 5 and 6; figures s7_<m>_{dm,rm,ldv,dp} (1D),
//                  s7_grid_prewitt_minus_ls6, s7_mesh_knn-ls_minus_knn-wls (1D); values
//                  excluded_<m>, median_dm_<m>, median_dp_<m> (--data: the nonempty_bins_<m>
//                  and detected_gap_fraction_<m> of 5–6 instead; no metrics)
//  8 smoothing     figures s8_<subject>_L<l>, l ∈ 0 1 3 5 9, subject ∈ sphere_grid,
//                  sphere_mesh, real (options.real_data) or data (--data); values
//                  nonempty_bins_<subject>_L<l>, detected_gap_fraction_<subject>_L<l>
//  9 outliers      figures s9_<subject>_before, s9_<subject>_after, subject ∈
//                  sphere_outliers, real (options.real_mesh) or data (--data); values
//                  outlier_vertices, dropped_<subject>, threshold_<subject>
// 10 conclusions   no figures; StudyResult::conclusions (also joined into Section::text)
// 11 real_gradients  only with options.reference_case (an OpenFOAM case): figures
//                  s11_openfoam, s11_<m> for <m> ∈ knn-ls, knn-wls, knn-wls_ring1;
//                  values median_relative_ldv_<m>, median_dp_<m>, points,
//                  times; metrics: one MethodMetrics per <m> (data_kind "openfoam").
//                  Runs after the conclusions, which are about the sphere.
//
// Determinism: every random draw comes from std::mt19937_64 seeded with options.seed +
// the section number, turned into doubles by bit arithmetic (sections.hpp), and every
// library stage used is deterministic for any thread count.
#include <algorithm>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "study/sections.hpp"
#include "volsig/error.hpp"
#include "volsig/io.hpp"

namespace volsig::study {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Relative cost of each section (full run), for the overall progress fraction.
constexpr double kWeight[12] = {0, 1, 1, 2, 4, 30, 30, 2, 25, 3, 0.1, 2};

struct Plan {
  std::vector<int> sections;  // ascending, unique
  int bins = 512;
};

Plan plan(const StudyOptions& o) {
  Plan p;
  for (int n : o.only)
    if (n < 1 || n > 11)
      throw Error("", "study/only", "unknown section " + std::to_string(n) + " (expected 1..11)");
  const bool eleven = std::find(o.only.begin(), o.only.end(), 11) != o.only.end();
  if (eleven && o.reference_case.empty())
    throw Error("", "study/reference_case",
                "section 11 compares with a solver's own gradients: give an OpenFOAM case "
                "that wrote gradTx, gradTy and gradTz");
  for (int n = 1; n <= 11; ++n) {
    if (n == 11 && o.reference_case.empty()) continue;
    if (o.only.empty() || std::find(o.only.begin(), o.only.end(), n) != o.only.end())
      p.sections.push_back(n);
  }
  // Quick mode halves the default 512² resolution; an explicit other value is kept.
  p.bins = o.bins != 0 ? o.bins : (o.quick ? 256 : 512);  // an explicit count is kept
  if (p.bins < 2 || p.bins > hist::kMaxBins)
    throw Error(
        "", "bins",
        "expected 2.." + std::to_string(hist::kMaxBins) + " bins, got " + std::to_string(p.bins));
  return p;
}

}  // namespace

StudyResult run_study(const StudyOptions& options) {
  const Clock::time_point t0 = Clock::now();
  const Plan p = plan(options);
  StudyResult result;
  result.options = options;
  result.options.bins = p.bins;  // the count actually used
  std::optional<Dataset> data;
  if (!options.data_file.empty()) {
    data = io::read(options.data_file);
    if (data->steps.empty() || data->sample_count() == 0)
      throw Error(options.data_file, "study/data", "the dataset holds no samples");
    result.subject = options.data_file;
  } else {
    result.subject = "the blurred sphere";
  }
  double total = 0, done = 0;
  for (int n : p.sections) total += kWeight[n];

  detail::Context ctx;
  ctx.options = &options;
  ctx.bins = p.bins;
  ctx.quick = options.quick;
  ctx.data = data ? &*data : nullptr;

  std::optional<detail::Reconstruction> grid, mesh;
  for (int n : p.sections) {
    const double w = kWeight[n];
    ctx.progress = [&, w, n](const std::string& stage, double f) {
      if (options.progress)
        options.progress("section " + std::to_string(n) + ": " + stage,
                         total > 0 ? (done + w * f) / total : 0);
    };
    const Clock::time_point ts = Clock::now();
    Section s;
    switch (n) {
      case 1:
        s = detail::section_sampling(ctx);
        break;
      case 2:
        s = detail::section_grids(ctx);
        break;
      case 3:
        s = detail::section_unstructured(ctx);
        break;
      case 4:
        s = detail::section_width(ctx);
        break;
      case 5:
        grid = detail::grid_reconstruction(ctx);
        s = grid->section;
        s.metrics = grid->metrics;
        break;
      case 6:
        mesh = detail::mesh_reconstruction(ctx);
        s = mesh->section;
        s.metrics = mesh->metrics;
        break;
      case 7:
      case 10:
        // Both need the reconstruction data; computed here when 5 or 6 did not run, with
        // their progress mapped onto the two halves of this section's share.
        for (const int half : {0, 1}) {
          if (half == 0 ? grid.has_value() : mesh.has_value()) continue;
          detail::Context sub = ctx;
          sub.progress = [&ctx, half](const std::string& stage, double f) {
            ctx.report(stage, 0.5 * (half + f));
          };
          if (half == 0)
            grid = detail::grid_reconstruction(sub);
          else
            mesh = detail::mesh_reconstruction(sub);
        }
        if (n == 7) {
          s = detail::section_metrics(ctx, *grid, *mesh);
        } else {
          std::vector<MethodMetrics> all = grid->metrics;
          all.insert(all.end(), mesh->metrics.begin(), mesh->metrics.end());
          result.conclusions = detail::conclusions(result.sections, all, data.has_value());
          s = detail::make_section(10, "conclusions", "Conclusions");
          for (const std::string& c : result.conclusions) s.text += (s.text.empty() ? "" : " ") + c;
        }
        break;
      case 8:
        s = detail::section_smoothing(ctx);
        break;
      case 9:
        s = detail::section_outliers(ctx);
        break;
      case 11:
        s = detail::section_real_gradients(ctx);
        break;
      default:
        break;
    }
    s.seconds = since(ts);
    result.sections.push_back(std::move(s));
    done += w;
    if (options.progress)
      options.progress("section " + std::to_string(n) + " done", total > 0 ? done / total : 1);
  }
  result.seconds = since(t0);
  return result;
}

std::vector<MethodMetrics> metrics_table(const StudyOptions& options) {
  StudyOptions o = options;
  o.only = {5, 6};
  o.data_file.clear();  // the table is defined against the analytic sphere
  const StudyResult r = run_study(o);
  std::vector<MethodMetrics> all;
  for (const Section& s : r.sections) all.insert(all.end(), s.metrics.begin(), s.metrics.end());
  return all;
}

}  // namespace volsig::study
