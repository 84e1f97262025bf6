// SPDX-License-Identifier: MIT
// volsig simplify MESH --target 0.2 -o out.vtu: histogram-preserving simplification of a
// tet mesh (docs/SIMPLIFY.md), with what it changed as lines, JSON and a picture of the
// value × |∇f| histograms before and after. --compare OTHER measures another tool's
// simplification of the same mesh the same way.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "volsig/error.hpp"
#include "volsig/picture.hpp"
#include "volsig/session.hpp"
#include "volsig/simplify.hpp"
#include "volsig/tf/document.hpp"

namespace volsig::cli {

namespace {

struct SimplifyState {
  std::vector<std::string> inputs;
  InputOptions in;
  std::size_t time = 0;
  simplify::SimplifyOptions options;
  std::string gradient{deriv::gradient_name(simplify::SimplifyOptions{}.gradient)};
  std::string box, tf_file, compare, output, picture;
  bool no_features = false, json = false;
};

// "v0:v1,g0:g1" → the box zone.
simplify::FeatureZone parse_box(const std::string& text) {
  double v0, v1, g0, g1;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf:%lf,%lf:%lf%c", &v0, &v1, &g0, &g1, &tail) != 4)
    throw Error("", "--box", "expected v0:v1,g0:g1 (value and |∇f| ranges), got '" + text + "'");
  return simplify::box_zone(v0, v1, g0, g1);
}

// A mesh to simplify: a tet mesh as read, a grid tetrahedralised (5 tets a cell).
Dataset as_mesh(Dataset data) {
  if (data.structured()) data.geometry = grid_to_tets(data.grid());
  return data;
}

// The default zone: the boundaries `volsig arcs` finds, with its default estimator.
simplify::FeatureZone arcs_zone_of(const Dataset& data, std::size_t time, bool quiet, std::string& note) {
  const auto session = Session::open(Dataset(data));
  Session::FoundArcs found;
  {
    Progress p("finding the arcs", quiet);
    found = session->find_arcs(time);
  }
  if (found.arcs.empty()) {
    note = "no arcs found: no features held";
    return {};
  }
  return simplify::arcs_zone(found.histogram, found.arcs);
}

nlohmann::json error_json(const simplify::InterpolationError& e) {
  return {{"max", e.max}, {"mean", e.mean}, {"rms", e.rms}, {"points", e.points}, {"outside", e.outside}};
}

void write_picture(const simplify::MeshComparison& c, std::size_t tets0, std::size_t tets1, const std::string& path) {
  picture::HistogramPictureOptions po;
  po.scale = 4;
  po.title = "original: " + std::to_string(tets0) + " tets";
  const Rgb8Image a = picture::render_histogram(c.before, po);
  char title[160];
  std::snprintf(title, sizeof title, "simplified: %zu tets, L1 %.3f, EMD %.4f", tets1, c.l1, c.emd);
  po.title = title;
  const Rgb8Image b = picture::render_histogram(c.after, po);
  Rgb8Image out(a.width + b.width, std::max(a.height, b.height), Rgb8{255, 255, 255});
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) out.set(x, y, a.get(x, y));
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x) out.set(a.width + x, y, b.get(x, y));
  picture::write_png(out, path);
}

void run_simplify(const SimplifyState& st, bool quiet) {
  const bool comparing = !st.compare.empty();
  if (!comparing && st.output.empty()) throw Error("", "--output", "expected the simplified mesh's file (.vtu)");
  if (!st.picture.empty() && std::filesystem::path(st.picture).extension() != ".png")
    throw Error("", "--picture", "expected a .png file, got '" + st.picture + "'");
  if (!st.box.empty() + !st.tf_file.empty() + st.no_features > 1)
    throw Error("", "--box", "choose one of --box, --tf and --no-features");
  simplify::SimplifyOptions options = st.options;
  const auto g = deriv::parse_gradient(st.gradient);
  if (!g) throw Error("", "--gradient", "unknown estimator '" + st.gradient + "'");
  options.gradient = *g;

  auto t0 = std::chrono::steady_clock::now();
  const Dataset data = as_mesh(read_input(st.inputs, st.in, quiet));
  if (st.time >= data.steps.size())
    throw Error("", "--time", "expected a step below " + std::to_string(data.steps.size()));
  const double read_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const TetMesh& mesh = data.mesh();
  const std::span<const float> f = data.steps[st.time].values.span();

  std::string note;
  simplify::FeatureZone zone;
  if (!st.box.empty())
    zone = parse_box(st.box);
  else if (!st.tf_file.empty())
    zone = simplify::tf_zone(tf::load_document_file(st.tf_file).document());
  else if (!st.no_features)
    zone = arcs_zone_of(data, st.time, quiet, note);

  nlohmann::json j;
  j["input"] = st.inputs.front();
  j["zone"] = zone.empty() ? (note.empty() ? "none" : note) : zone.description;
  j["tets_before"] = mesh.tets.size();
  j["points_before"] = mesh.points.size();
  simplify::MeshComparison c;
  std::size_t tets_after = 0;
  double simplify_s = 0;
  t0 = std::chrono::steady_clock::now();
  if (comparing) {
    const Dataset other = as_mesh(read_input({st.compare}, st.in, quiet));
    if (other.steps.empty()) throw Error(st.compare, "", "holds no values");
    const std::span<const float> f1 = other.steps[std::min(st.time, other.steps.size() - 1)].values.span();
    Progress p("measuring " + st.compare, quiet);
    c = simplify::compare_meshes(mesh, f, other.mesh(), f1, zone, options.gradient);
    tets_after = other.mesh().tets.size();
    j["compared"] = st.compare;
    j["points_after"] = other.mesh().points.size();
  } else {
    simplify::SimplifyResult r;
    {
      Progress p("simplifying", quiet);
      r = simplify::simplify_mesh(mesh, f, zone, options);
    }
    simplify_s = r.seconds;
    tets_after = r.mesh.tets.size();
    Dataset out;
    out.geometry = r.mesh;
    ScalarField field = data.steps[st.time];
    field.values = FloatBuffer(r.values);
    update_stats(field);
    out.steps.push_back(std::move(field));
    {
      Progress p("writing " + st.output, quiet);
      io::write(out, st.output);
    }
    c = simplify::compare_meshes(mesh, f, r.mesh, r.values, zone, options.gradient);
    std::vector<Vec3> points;
    std::vector<float> exact;
    for (std::uint32_t v : r.removed) points.push_back(mesh.points[v]), exact.push_back(f[v]);
    j["points_after"] = r.mesh.points.size();
    j["collapses"] = r.collapses;
    j["reached_target"] = r.reached_target;
    j["min_quality"] = {{"before", r.min_quality_before}, {"after", r.min_quality_after}};
    j["feature_samples_held"] = r.feature_samples_kept;
    j["interpolation_error_removed"] =
        error_json(points.empty() ? simplify::InterpolationError{} : simplify::interpolation_error(r.mesh, r.values, points, exact));
    j["output"] = st.output;
  }
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  j["tets_after"] = tets_after;
  j["target"] = options.target;
  j["l1"] = c.l1;
  j["emd"] = c.emd;
  j["histogram"] = {{"bins", simplify::kReportBins}, {"emd_bins", simplify::kEmdBins}, {"gradient", st.gradient + " over the 1-ring"}};
  j["feature_samples_before"] = c.feature_samples_before;
  j["feature_samples_after"] = c.feature_samples_after;
  j["feature_fraction_kept"] = c.feature_samples_before ? static_cast<double>(c.feature_samples_after) / static_cast<double>(c.feature_samples_before) : 0.0;
  j["interpolation_error_original_points"] = error_json(c.at_original_points);
  j["seconds"] = {{"read", read_s}, {"simplify", simplify_s}, {"total", total_s}};
  if (!st.picture.empty()) write_picture(c, mesh.tets.size(), tets_after, st.picture);
  if (st.json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("tets %zu -> %zu (%.1f %%)  L1 %.4f  EMD %.5f  features %zu -> %zu  f error max %.4g rms %.4g\n",
              mesh.tets.size(), tets_after, 100.0 * static_cast<double>(tets_after) / static_cast<double>(mesh.tets.size()),
              c.l1, c.emd, c.feature_samples_before, c.feature_samples_after, c.at_original_points.max,
              c.at_original_points.rms);
  if (!quiet && !note.empty()) std::cerr << "volsig: " << note << "\n";
}

}  // namespace

void register_simplify(CLI::App& app, const GlobalOptions& global) {
  auto st = std::make_shared<SimplifyState>();
  CLI::App* cmd = app.add_subcommand(
      "simplify", "Simplify a tet mesh by edge collapses that keep its value × |∇f| histogram and its features");
  cmd->add_option("MESH", st->inputs, "Input mesh (a grid is tetrahedralised first)")->required();
  add_input_options(cmd, st->in);
  cmd->add_option("--time", st->time, "Time step whose values are kept (default 0)");
  cmd->add_option("--target", st->options.target, "Fraction of the tets to keep")->capture_default_str();
  cmd->add_option("-o,--output", st->output, "The simplified mesh (.vtu)");
  cmd->add_option("--box", st->box, "Features: the box v0:v1,g0:g1 of the value × |∇f| histogram");
  cmd->add_option("--tf", st->tf_file, "Features: where this TF document's output is not transparent");
  cmd->add_flag("--no-features", st->no_features, "Hold no features (default: the arcs `volsig arcs` finds)");
  cmd->add_option("--min-quality", st->options.min_quality, "Smallest mean ratio of a new tet")->capture_default_str();
  cmd->add_option("--surface-tolerance", st->options.surface_tolerance,
                  "How far the boundary may move, as a fraction of the box diagonal")
      ->capture_default_str();
  cmd->add_option("--histogram-weight", st->options.histogram_weight,
                  "Cost per coarse |∇f| bin a neighbour's sample moves away from its original place")
      ->capture_default_str();
  cmd->add_option("--balance-weight", st->options.balance_weight,
                  "Cost of removing a sample from a coarse bin that holds no more than its share")
      ->capture_default_str();
  cmd->add_option("--feature-weight", st->options.feature_weight, "Cost of removing a sample in the features")
      ->capture_default_str();
  cmd->add_option("--gradient", st->gradient, "Mesh estimator fitted over each vertex's 1-ring")->capture_default_str();
  cmd->add_option("--compare", st->compare,
                  "Measure this mesh (another tool's simplification of MESH) instead of simplifying");
  cmd->add_option("--picture", st->picture, "The value × |∇f| histograms before and after, side by side (.png)");
  cmd->add_flag("--json", st->json, "Print the measures as JSON");
  cmd->callback([st, &global] { run_simplify(*st, global.quiet); });
}

}  // namespace volsig::cli
