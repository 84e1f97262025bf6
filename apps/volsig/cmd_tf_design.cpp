// SPDX-License-Identifier: MIT
// volsig tf new | auto | combine | keyframe | range-map | edit | check: making and
// changing TF documents (docs/TF_FORMAT.md). Every command writes a whole document
// atomically; edit keeps the undo history in the file.
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tf_cli.hpp"
#include "volsig/arcs.hpp"
#include "volsig/error.hpp"
#include "volsig/registry.hpp"
#include "volsig/tf/arcs_tf.hpp"
#include "volsig/tf/auto_boundary.hpp"
#include "volsig/tf/compose.hpp"
#include "volsig/tf/document.hpp"
#include "volsig/tf/histogram.hpp"

namespace volsig::cli {

namespace {

std::string describe(const tf::Document& d) {
  if (d.output == tf::kTimelineId)
    return "timeline of " + std::to_string(d.timeline ? d.timeline->keys.size() : 0) + " keys";
  return d.space_of(d.output).kind() + " " + (d.find_ensemble(d.output) ? "ensemble" : "TF") +
         " '" + d.output + "'";
}

void save(const tf::Document& d, const std::string& path, bool quiet) {
  tf::save_document_file(d, path);
  report_written(path, describe(d), quiet);
}

// --- new ---------------------------------------------------------------------------------

struct NewState {
  std::string space = "value";
  std::vector<std::string> from;
  DataOptions data;
  std::string bins;
  std::string range_x, range_y, range_z;
  std::vector<std::string> presets;
  std::string output;
};

void run_new(const NewState& st, bool quiet) {
  const std::vector<Quantity> quantities = tf::space_quantities(st.space, "--space");
  const std::size_t n = quantities.size();
  std::vector<int> bins = st.bins.empty() ? std::vector<int>{} : parse_sizes(st.bins, "--bins");
  if (bins.empty()) bins = tf::default_space_bins(n);
  if (bins.size() != n)
    throw Error("", "--bins", "expected " + std::to_string(n) + " sizes for space " + st.space);
  tf::Space space;
  if (!st.from.empty()) {
    if (!st.range_x.empty() || !st.range_y.empty() || !st.range_z.empty())
      throw Error("", "--range-x", "give either --from FILE or ranges, not both");
    const auto session = open_session(st.from, st.data, quiet);
    Progress p("histogramming " + st.from.front(), quiet);
    space = tf::space_of(st.space, session->histogram(tf::request_for(quantities, bins, base_request(st.data))).histogram);
  } else {
    space.id = st.space;
    const std::string* ranges[3] = {&st.range_x, &st.range_y, &st.range_z};
    const char* names[3] = {"--range-x", "--range-y", "--range-z"};
    for (std::size_t i = 0; i < n; ++i) {
      tf::SpaceAxis a{.quantity = quantities[i], .min = 0, .max = 1, .bins = bins[i]};
      if (!ranges[i]->empty()) {
        const auto r = parse_pairs(*ranges[i], names[i]);
        if (r.size() != 1 || !(r[0].first < r[0].second))
          throw Error("", names[i], "expected MIN:MAX with MIN < MAX, got '" + *ranges[i] + "'");
        a.min = r[0].first;
        a.max = r[0].second;
      }
      space.axes.push_back(a);
    }
    for (std::size_t i = n; i < 3; ++i)
      if (!ranges[i]->empty()) throw Error("", names[i], "space " + st.space + " has no such axis");
  }
  save(tf::new_document(space, st.presets), st.output, quiet);
}

// --- auto --------------------------------------------------------------------------------

struct AutoState {
  std::vector<std::string> inputs;
  DataOptions data;
  std::string emphasis = "tent:1";
  std::string space = "value";
  std::string bins = "256x256x64";
  // Never black: a black colour would hide what the TF makes opaque (grey starts at black).
  std::string colour = "cool-warm";
  double min_gradient = tf::kDefaultMinGradient;
  bool from_arcs = false;
  double min_confidence = arcs::ArcOptions{}.min_confidence;
  std::string output;
  bool json = false;
};

// tf auto --from-arcs: one widget per boundary `volsig arcs` finds (docs/ARCS.md).
void run_auto_from_arcs(const AutoState& st, bool quiet) {
  const std::vector<int> bins = parse_sizes(st.bins, "--bins");
  if (bins.size() < 2) throw Error("", "--bins", "expected value x gradmag bins, e.g. 256x256");
  stats::HistogramRequest r = base_request(st.data);
  r.x = Quantity::value;
  r.y = Quantity::gradmag;
  r.z.reset();
  r.bins_x = bins[0];
  r.bins_y = bins[1];
  const auto session = open_session(st.inputs, st.data, quiet);
  hist::Histogram h;
  {
    Progress p("computing the histogram", quiet);
    h = session->histogram(r).histogram;
  }
  arcs::ArcOptions options;
  options.min_confidence = st.min_confidence;
  std::vector<arcs::Arc> found;
  {
    Progress p("finding the arcs", quiet);
    found = arcs::detect_arcs(h, options);
  }
  const tf::Document doc = tf::tf_from_arcs(h, found);
  tf::save_document_file(doc, st.output);
  if (st.json) {
    nlohmann::json j{{"arcs", found.size()}, {"output", doc.output}, {"samples", h.samples}};
    std::cout << j.dump(2) << "\n";
  }
  report_written(st.output, describe(doc), quiet);
}

void run_auto(const AutoState& st, bool quiet) {
  if (st.from_arcs) return run_auto_from_arcs(st, quiet);
  const tf::Emphasis emphasis = tf::parse_emphasis(st.emphasis, "--emphasis");
  if (st.space != "value" && st.space != "value-gradmag")
    throw Error("", "--space", "expected value (1D) or value-gradmag (2D), got '" + st.space + "'");
  const int dims = st.space == "value" ? 1 : 2;
  const std::vector<int> bins = parse_sizes(st.bins, "--bins");
  if (bins.size() != 3) throw Error("", "--bins", "expected value x gradmag x d2 bins, e.g. 256x256x64");
  const stats::HistogramRequest r =
      tf::histogram_volume_request(bins[0], bins[1], bins[2], base_request(st.data));
  const auto session = open_session(st.inputs, st.data, quiet);
  hist::Histogram volume;
  {
    Progress p("computing the histogram volume", quiet);
    volume = session->histogram(r).histogram;
  }
  const tf::BoundaryAnalysis a = tf::analyse_boundaries(volume, st.min_gradient);
  tf::Document doc = tf::automatic_boundary_tf(volume, emphasis, dims, st.colour, st.min_gradient);
  tf::save_document_file(doc, st.output);
  if (st.json) {
    nlohmann::json j{{"sigma", a.sigma}, {"g_max", a.g_max}, {"h_max", a.h_max},
                     {"output", doc.output}, {"samples", volume.samples}};
    std::cout << j.dump(2) << "\n";
  } else if (!quiet) {
    std::cerr << "volsig: sigma = " << a.sigma << " (g_max " << a.g_max << ", |h|_max " << a.h_max
              << ")\n";
  }
  report_written(st.output, describe(doc), quiet);
}

// --- combine, keyframe -----------------------------------------------------------------------

struct CombineState {
  std::vector<std::string> inputs;
  std::string op = "add";
  std::string weights;
  std::string space;
  std::string output;
};

void run_combine(const CombineState& st, bool quiet) {
  std::vector<tf::Operator> ops;
  std::istringstream ss(st.op);
  for (std::string name; std::getline(ss, name, ',');) {
    const auto op = tf::parse_operator(name);
    if (!op)
      throw Error("", "--op", "expected " + registry::choice_list("ensemble-operator") + ", got '" + name + "'");
    ops.push_back(*op);
  }
  std::vector<double> weights = st.weights.empty() ? std::vector<double>{} : parse_numbers(st.weights, "--weights");
  for (double w : weights)
    if (w < 0) throw Error("", "--weights", "weights must be ≥ 0, got '" + st.weights + "'");
  std::vector<tf::Document> docs;
  for (const std::string& f : st.inputs) docs.push_back(load_tf(f));
  save(tf::combine_documents(docs, ops, weights, st.space), st.output, quiet);
}

struct KeyframeState {
  std::vector<std::string> keys;
  std::vector<std::string> curves{"linear"};
  std::string output;
};

void run_keyframe(const KeyframeState& st, bool quiet) {
  std::vector<std::pair<double, tf::Document>> keys;
  for (const std::string& k : st.keys) {
    const auto colon = k.find(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == k.size())
      throw Error("", "--key", "expected TIME:FILE, got '" + k + "'");
    keys.emplace_back(parse_number(k.substr(0, colon), "--key"), load_tf(k.substr(colon + 1)));
  }
  std::vector<tf::TransitionCurve> curves;
  for (const std::string& c : st.curves) curves.push_back(parse_curve(c, "--curve"));
  save(tf::keyframe_documents(keys, curves), st.output, quiet);
}

// --- range-map ----------------------------------------------------------------------------------

struct RangeMapState {
  std::string input;
  std::vector<std::string> equalize;
  DataOptions data;
  std::string points;
  bool identity = false;
  std::optional<std::size_t> key;
  std::string output;
};

void run_range_map(const RangeMapState& st, bool quiet) {
  tf::Document doc = load_tf(st.input);
  const int given = !st.equalize.empty() + !st.points.empty() + st.identity;
  if (given != 1) throw Error("", "--equalize", "give exactly one of --equalize FILE, --points, --identity");
  tf::RangeMap map;
  if (!st.points.empty()) {
    map.kind = tf::RangeMap::Kind::piecewise;
    map.points = parse_pairs(st.points, "--points");
    map.validate("--points");
  } else if (!st.equalize.empty()) {
    const tf::Space& space = doc.space_of(doc.output);
    tf::Space value{.id = "value", .axes = {space.axes[0]}};
    const auto session = open_session(st.equalize, st.data, quiet);
    Progress p("histogramming " + st.equalize.front(), quiet);
    map = tf::equalize(session->histogram_over(value, st.data.step.value_or(0)));
  }
  if (st.key) {
    if (!doc.timeline) throw Error(st.input, "timeline", "--key needs a document with a timeline");
    if (*st.key >= doc.timeline->keys.size())
      throw Error("", "--key", "expected a key index below " + std::to_string(doc.timeline->keys.size()));
    doc.timeline->keys[*st.key].range_map = map;
  } else {
    doc.range_map = map;
  }
  tf::validate(doc);
  save(doc, st.output.empty() ? st.input : st.output, quiet);
}

// --- edit, check ---------------------------------------------------------------------------------

struct EditState {
  std::string input;
  std::vector<std::string> patches;
  std::string label;
  int undo = 0, redo = 0;
  bool history = false;
  std::string output;
};

std::string patch_text(const std::string& arg) {
  if (arg.empty() || arg[0] != '@') return arg;
  const std::string path = arg.substr(1);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, "--patch", "cannot read the patch file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void run_edit(const EditState& st, bool quiet) {
  tf::Editor editor = tf::load_document_file(st.input);
  for (int i = 0; i < st.undo; ++i)
    if (!editor.undo()) throw Error(st.input, "history", "nothing left to undo (" + std::to_string(i) + " undone)");
  for (int i = 0; i < st.redo; ++i)
    if (!editor.redo()) throw Error(st.input, "history", "nothing left to redo (" + std::to_string(i) + " redone)");
  for (const std::string& p : st.patches) {
    try {
      editor.apply(patch_text(p), st.label);
    } catch (const Error& e) {
      throw e.with_file(st.input);
    }
  }
  if (st.history) {
    for (std::size_t i = 0; i < editor.edits().size(); ++i)
      std::cout << (i < editor.position() ? "  applied " : "  undone  ") << i << ": "
                << (editor.edits()[i].label.empty() ? "(no label)" : editor.edits()[i].label) << "\n";
    std::cout << editor.position() << " of " << editor.edits().size() << " edits applied\n";
  }
  if (st.patches.empty() && st.undo == 0 && st.redo == 0 && st.output.empty()) return;
  const std::string out = st.output.empty() ? st.input : st.output;
  tf::save_document_file(editor, out);
  report_written(out, describe(editor.document()) + ", " + std::to_string(editor.position()) + " of " +
                          std::to_string(editor.edits().size()) + " edits applied", quiet);
}

}  // namespace

void register_tf_design(CLI::App* tf, const GlobalOptions& global) {
  {
    auto st = std::make_shared<NewState>();
    CLI::App* cmd = tf->add_subcommand("new", "A new TF document over a histogram space");
    cmd->add_option("--space", st->space, "value, value-gradmag, value-d2, value-cov or value-gradmag-d2")
        ->capture_default_str();
    cmd->add_option("--from", st->from, "Take the axis ranges from this dataset's histogram");
    add_data_options(cmd, st->data);
    cmd->add_option("--bins", st->bins, "Histogram bins of the space, e.g. 256x256 (default 256 per axis)");
    cmd->add_option("--range-x", st->range_x, "Value range MIN:MAX (default 0:1, or the data's)");
    cmd->add_option("--range-y", st->range_y, "Second axis range MIN:MAX");
    cmd->add_option("--range-z", st->range_z, "Third axis range MIN:MAX");
    cmd->add_option("--preset", st->presets,
                    "Colour map (" + registry::names("colour-map") + ") or opacity preset (" +
                        registry::names("preset") + "); repeatable");
    cmd->add_option("-o,--output", st->output, "TF document (.json)")->required();
    cmd->callback([st, &global] { run_new(*st, global.quiet); });
  }
  {
    auto st = std::make_shared<AutoState>();
    CLI::App* cmd = tf->add_subcommand("auto", "Automatic boundary TF (Kindlmann–Durkin) from the histogram volume");
    cmd->add_option("FILE", st->inputs, "Dataset (file, pattern or list)")->required();
    add_data_options(cmd, st->data);
    cmd->add_option("--emphasis", st->emphasis,
                    "Boundary emphasis b(p): KIND:W[:OFFSET[:PEAK]], KIND " +
                        registry::choice_list("boundary-emphasis") + " (W in units of sigma)")
        ->capture_default_str();
    cmd->add_option("--space", st->space, "value: opacity over value; value-gradmag: over value x |grad f|")
        ->capture_default_str();
    cmd->add_option("--bins", st->bins, "Histogram volume bins (value x gradmag x d2)")->capture_default_str();
    cmd->add_option("--colour", st->colour, "Colour map: " + registry::choice_list("colour-map"))
        ->capture_default_str();
    cmd->add_option("--min-gradient", st->min_gradient,
                    "Fraction of the largest mean |grad f| below which values count as flat, "
                    "not boundaries (raise for noisy data)")
        ->capture_default_str();
    cmd->add_flag("--from-arcs", st->from_arcs,
                  "One triangle widget per boundary volsig arcs finds, in an ensemble (docs/ARCS.md); "
                  "--bins gives value x gradmag");
    cmd->add_option("--min-confidence", st->min_confidence, "With --from-arcs: the smallest arc confidence used")
        ->capture_default_str();
    cmd->add_option("-o,--output", st->output, "TF document (.json)")->required();
    cmd->add_flag("--json", st->json, "Print sigma, g_max and |h|_max as JSON (with --from-arcs: the arcs used)");
    cmd->callback([st, &global] { run_auto(*st, global.quiet); });
  }
  {
    auto st = std::make_shared<CombineState>();
    CLI::App* cmd = tf->add_subcommand("combine", "An ensemble of the outputs of several TF documents");
    cmd->add_option("DOCUMENTS", st->inputs, "TF documents, combined left to right")->required()->expected(2, -1);
    cmd->add_option("--op", st->op, registry::choice_list("ensemble-operator") +
                                        "; one, or one per input after the first (a,b,…)")
        ->capture_default_str();
    cmd->add_option("--weights", st->weights, "One weight per input, e.g. 1,0.5 (default 1)");
    cmd->add_option("--space", st->space, "The ensemble's space (id or kind; default: the first input's)");
    cmd->add_option("-o,--output", st->output, "TF document (.json)")->required();
    cmd->callback([st, &global] { run_combine(*st, global.quiet); });
  }
  {
    auto st = std::make_shared<KeyframeState>();
    CLI::App* cmd = tf->add_subcommand("keyframe", "A timeline of TF documents at key times");
    cmd->add_option("--key", st->keys, "TIME:DOCUMENT, repeated, times increasing")->required();
    cmd->add_option("--curve", st->curves, "Transition: " + registry::choice_list("transition-curve") +
                                               " (monotone:X:Y,…); one, or one per interval")
        ->capture_default_str();
    cmd->add_option("-o,--output", st->output, "TF document (.json)")->required();
    cmd->callback([st, &global] { run_keyframe(*st, global.quiet); });
  }
  {
    auto st = std::make_shared<RangeMapState>();
    CLI::App* cmd = tf->add_subcommand("range-map", "Set the range map applied before lookup");
    cmd->add_option("DOCUMENT", st->input, "TF document")->required();
    cmd->add_option("--equalize", st->equalize, "Histogram equalisation over this dataset's values");
    add_data_options(cmd, st->data);
    cmd->add_option("--points", st->points, "Monotone map through X:Y points on [0,1], e.g. 0:0,0.2:0.7,1:1");
    cmd->add_flag("--identity", st->identity, "No range map");
    cmd->add_option("--key", st->key, "Set the map of this timeline key (index) instead");
    cmd->add_option("-o,--output", st->output, "Output document (default: in place)");
    cmd->callback([st, &global] { run_range_map(*st, global.quiet); });
  }
  {
    auto st = std::make_shared<EditState>();
    CLI::App* cmd = tf->add_subcommand("edit", "Apply JSON Patch edits, undo or redo (the history stays in the file)");
    cmd->add_option("DOCUMENT", st->input, "TF document")->required();
    // One value per --patch: CLI11 would otherwise split a "[…]" value at its commas.
    cmd->add_option("--patch", st->patches, "RFC 6902 JSON Patch text, or @FILE; repeatable")
        ->allow_extra_args(false);
    cmd->add_option("--label", st->label, "Label of the edit in the history");
    cmd->add_option("--undo", st->undo, "Undo N edits first")->check(CLI::NonNegativeNumber);
    cmd->add_option("--redo", st->redo, "Redo N edits first")->check(CLI::NonNegativeNumber);
    cmd->add_flag("--history", st->history, "Print the history");
    cmd->add_option("-o,--output", st->output, "Output document (default: in place)");
    cmd->callback([st, &global] { run_edit(*st, global.quiet); });
  }
  {
    auto path = std::make_shared<std::string>();
    CLI::App* cmd = tf->add_subcommand("check", "Validate a TF document (exit 2 with the JSON path of the problem)");
    cmd->add_option("DOCUMENT", *path, "TF document")->required();
    cmd->callback([path] {
      const tf::Document d = load_tf(*path);
      std::cout << *path << ": ok, " << describe(d) << ", " << d.spaces.size() << " spaces, "
                << d.tfs.size() << " TFs, " << d.ensembles.size() << " ensembles"
                << (d.timeline ? ", a timeline" : "") << (d.range_map ? ", a range map" : "") << "\n";
    });
  }
}

}  // namespace volsig::cli
