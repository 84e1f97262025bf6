// SPDX-License-Identifier: MIT
// volsig tf bake | plot | export | import | presets: lookup tables (NRRD, PNG), pictures
// over histograms, ParaView presets and the built-in presets.
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "tf_cli.hpp"
#include "volsig/atomic_file.hpp"
#include "volsig/error.hpp"
#include "volsig/tf/compose.hpp"
#include "volsig/tf/document.hpp"
#include "volsig/tf/histogram.hpp"
#include "volsig/tf/paraview.hpp"
#include "volsig/tf/presets.hpp"
#include "volsig/tf/picture.hpp"

namespace volsig::cli {

namespace {

std::string extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// The histograms a node's reductions need, from --histogram-of FILE; a clear error when
// they are needed and no file was given.
std::map<std::string, hist::Histogram> histograms_for(const tf::Document& doc, const std::string& node,
                                                      const std::vector<std::string>& files,
                                                      const DataOptions& data, bool quiet) {
  const auto needed = tf::reduction_spaces(doc, node.empty() ? doc.output : node);
  if (needed.empty()) return {};
  if (files.empty()) {
    std::string list;
    for (const auto& s : needed) list += (list.empty() ? "" : ", ") + s;
    throw Error("", "--histogram-of", "this TF reduces members over space(s) " + list +
                                          " with the dataset's counts: give the dataset");
  }
  const auto session = open_session(files, data, quiet);
  Progress p("histogramming " + files.front(), quiet);
  return session->reduction_histograms(doc, node, data.step.value_or(0));
}

// --- bake ------------------------------------------------------------------------------------

struct BakeState {
  std::string input, node, size;
  std::optional<double> time;
  std::vector<std::string> histogram_of;
  DataOptions data;
  bool no_range_map = false;
  std::string output;
};

void run_bake(const BakeState& st, bool quiet) {
  const std::string ext = extension(st.output);
  if (ext != ".nrrd" && ext != ".png")
    throw Error("", "--output", "expected a .nrrd or .png lookup table, got '" + st.output + "'");
  const tf::Document doc = load_tf(st.input);
  tf::BakeRequest r;
  r.node = st.node;
  if (!st.size.empty()) r.size = parse_sizes(st.size, "--size");
  const tf::Space& space = doc.space_of(st.node.empty() ? doc.output : st.node);
  if (!r.size.empty() && static_cast<int>(r.size.size()) != space.dims())
    throw Error("", "--size", "the node is over " + space.kind() + ": expected " +
                                  std::to_string(space.dims()) + " sizes, got '" + st.size + "'");
  r.time = st.time;
  r.apply_range_map = !st.no_range_map;
  r.histograms = histograms_for(doc, st.node, st.histogram_of, st.data, quiet);
  const tf::Table table = tf::bake(doc, r);
  if (ext == ".png") tf::write_table_png(table, st.output);
  else tf::write_table_nrrd(table, st.output);
  std::string sizes;
  for (const auto& a : table.axes) sizes += (sizes.empty() ? "" : "x") + std::to_string(a.bins);
  report_written(st.output, sizes + " RGBA table over " + space.kind(), quiet);
}

// --- plot ------------------------------------------------------------------------------------

struct PlotState {
  std::string input, node;
  std::vector<std::string> over;
  std::vector<std::string> histogram_of;
  DataOptions data;
  std::optional<double> time;
  int steps = 32;
  int width = 512;
  std::string output;
};

void run_plot(const PlotState& st, bool quiet) {
  if (extension(st.output) != ".png") throw Error("", "--output", "expected a .png file, got '" + st.output + "'");
  const tf::Document doc = load_tf(st.input);
  const std::string node = st.node.empty() ? doc.output : st.node;
  // The dataset drawn under the TF also supplies the counts of reductions.
  const std::vector<std::string>& counts_file = st.histogram_of.empty() ? st.over : st.histogram_of;
  const auto reductions = histograms_for(doc, node, counts_file, st.data, quiet);
  Rgb8Image img;
  if (node == tf::kTimelineId) {
    img = tf::plot_timeline(doc, st.steps, st.width, reductions);
  } else {
    std::optional<hist::Histogram> h;
    if (!st.over.empty()) {
      const auto session = open_session(st.over, st.data, quiet);
      Progress p("histogramming " + st.over.front(), quiet);
      h = session->histogram_over(doc.space_of(node), st.data.step.value_or(0));
    }
    tf::PlotOptions o;
    o.title = std::filesystem::path(st.input).filename().string() + ": " + node +
              (st.over.empty() ? "" : " over " + std::filesystem::path(st.over.front()).filename().string());
    o.width = st.width;
    o.histograms = reductions;
    o.time = st.time;
    img = tf::plot_tf(doc, node, h ? &*h : nullptr, o);
  }
  picture::write_png(img, st.output);
  report_written(st.output, std::to_string(img.width) + "x" + std::to_string(img.height) + " picture", quiet);
}

// --- export, import, presets ---------------------------------------------------------------------

struct ExportState {
  std::string input, node, name;
  bool paraview = false;
  int samples = 256;
  double time = 0;
  std::string output;
};

void run_export(const ExportState& st, bool quiet) {
  if (!st.paraview) throw Error("", "--paraview", "the one export format is a ParaView preset: give --paraview");
  const tf::Document doc = load_tf(st.input);
  const std::string node = st.node.empty() ? doc.output : st.node;
  const std::string name = !st.name.empty() ? st.name
                           : !doc.name.empty() ? doc.name
                                               : std::filesystem::path(st.input).stem().string();
  write_file_atomically(st.output, tf::export_paraview_preset(doc, node, name, st.samples, st.time));
  report_written(st.output, "ParaView preset '" + name + "'", quiet);
}

struct ImportState {
  std::string input, name, output;
};

void run_import(const ImportState& st, bool quiet) {
  const tf::Document doc = tf::import_paraview_preset_file(st.input, st.name);
  tf::save_document_file(doc, st.output);
  report_written(st.output, "value TF '" + doc.output + "' from preset '" + doc.name + "'", quiet);
}

}  // namespace

void register_tf_output(CLI::App* tf, const GlobalOptions& global) {
  {
    auto st = std::make_shared<BakeState>();
    CLI::App* cmd = tf->add_subcommand("bake", "Bake a TF, ensemble or timeline into an RGBA lookup table");
    cmd->add_option("DOCUMENT", st->input, "TF document")->required();
    cmd->add_option("--node", st->node, "TF, ensemble or 'timeline' (default: the document's output)");
    cmd->add_option("--time", st->time, "Time on the timeline");
    cmd->add_option("--size", st->size, "Entries per axis, e.g. 256 or 256x256 (default: the space's bins)");
    cmd->add_option("--histogram-of", st->histogram_of, "Dataset whose counts weigh reductions");
    add_data_options(cmd, st->data);
    cmd->add_flag("--no-range-map", st->no_range_map, "Leave the range map out (table over mapped values)");
    cmd->add_option("-o,--output", st->output, "Lookup table (.nrrd float RGBA, or .png 8-bit RGBA)")->required();
    cmd->callback([st, &global] { run_bake(*st, global.quiet); });
  }
  {
    auto st = std::make_shared<PlotState>();
    CLI::App* cmd = tf->add_subcommand("plot", "Draw a TF over the histogram of a dataset, or a timeline strip");
    cmd->add_option("DOCUMENT", st->input, "TF document")->required();
    cmd->add_option("--node", st->node, "TF, ensemble or 'timeline' (default: the document's output)");
    cmd->add_option("--over", st->over, "Dataset whose histogram (over the TF's space) is drawn under the TF");
    cmd->add_option("--histogram-of", st->histogram_of, "Dataset for reductions (default: --over)");
    add_data_options(cmd, st->data);
    cmd->add_option("--time", st->time, "Time on the timeline (for nodes inside it)");
    cmd->add_option("--steps", st->steps, "Timeline strip: rows from the first to the last key")->capture_default_str();
    cmd->add_option("--width", st->width, "Plot width in pixels (1D and timelines)")->capture_default_str();
    cmd->add_option("-o,--output", st->output, "Picture (.png)")->required();
    cmd->callback([st, &global] { run_plot(*st, global.quiet); });
  }
  {
    auto st = std::make_shared<ExportState>();
    CLI::App* cmd = tf->add_subcommand("export", "Export a 1D TF as a ParaView colour-map/opacity preset");
    cmd->add_option("DOCUMENT", st->input, "TF document")->required();
    cmd->add_flag("--paraview", st->paraview, "ParaView preset JSON (Import Presets, paraview.simple.ImportPresets)");
    cmd->add_option("--node", st->node, "1D TF, ensemble or timeline (default: the document's output)");
    cmd->add_option("--name", st->name, "Preset name (default: the document's name)");
    cmd->add_option("--samples", st->samples, "Points for baked (non-curve) TFs")->capture_default_str();
    cmd->add_option("--time", st->time, "Time on the timeline")->capture_default_str();
    cmd->add_option("-o,--output", st->output, "Preset file (.json)")->required();
    cmd->callback([st, &global] { run_export(*st, global.quiet); });
  }
  {
    auto st = std::make_shared<ImportState>();
    CLI::App* cmd = tf->add_subcommand("import", "Import a ParaView colour-map/opacity preset as a TF document");
    cmd->add_option("PRESET", st->input, "ParaView preset file (.json)")->required();
    cmd->add_option("--name", st->name, "Which preset of the file (default: the first with RGBPoints)");
    cmd->add_option("-o,--output", st->output, "TF document (.json)")->required();
    cmd->callback([st, &global] { run_import(*st, global.quiet); });
  }
  {
    auto json = std::make_shared<bool>(false);
    CLI::App* cmd = tf->add_subcommand("presets", "List the built-in colour maps and opacity presets");
    cmd->add_flag("--json", *json, "As JSON");
    cmd->callback([json] {
      const auto list = tf::presets();
      if (*json) {
        nlohmann::json j = nlohmann::json::array();
        for (const auto& p : list) j.push_back({{"name", p.name}, {"kind", p.kind}, {"description", p.description}});
        std::cout << j.dump(2) << "\n";
        return;
      }
      for (const auto& p : list) {
        std::string name = p.name;
        name.resize(std::max<std::size_t>(name.size(), 16), ' ');
        std::string kind = p.kind;
        kind.resize(std::max<std::size_t>(kind.size(), 8), ' ');
        std::cout << name << kind << p.description << "\n";
      }
    });
  }
}

}  // namespace volsig::cli
