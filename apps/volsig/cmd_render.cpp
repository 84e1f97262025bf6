// SPDX-License-Identifier: MIT
// volsig render FILE --tf tf.json -o image.png and volsig animate SERIES --tf timeline.json
// -o frames/: volume rendering with the designed TFs, the histogram-linked
// highlight, and one frame per time step with the key-framed TF.
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "tf_cli.hpp"
#include "volsig/error.hpp"
#include "volsig/highlight.hpp"
#include "volsig/picture.hpp"
#include "volsig/request_options.hpp"
#include "volsig/scene.hpp"
#include "volsig/session.hpp"
#include "volsig/tf/bake.hpp"
#include "volsig/tf/histogram.hpp"

namespace volsig::cli {

namespace {

struct ViewOptions {
  std::string tf_file, node;
  // The library's defaults (RenderRequest and its camera).
  std::string size = std::to_string(RenderRequest{}.camera.width) + "x" + std::to_string(RenderRequest{}.camera.height);
  double azimuth = RenderRequest{}.camera.azimuth, elevation = RenderRequest{}.camera.elevation,
         zoom = RenderRequest{}.camera.zoom;
  std::string look_at;
  bool orthographic = RenderRequest{}.camera.orthographic;
  std::string shading = RenderRequest{}.shading ? "on" : "off";
  std::string jitter = RenderRequest{}.jitter ? "on" : "off";
  double step = RenderRequest{}.step_length;
  int subsample = 1;
  int threads = 0;
  std::string background = "0,0,0";
  std::string highlight;
  std::string highlight_colour = "1,0.25,0.1";
  float highlight_opacity = 0.8f;
  int highlight_radius = 1;
  int table_size = 0;
};

void add_view_options(CLI::App* cmd, ViewOptions& o) {
  cmd->add_option("--tf", o.tf_file, "TF document (volsig tf …)")->required();
  cmd->add_option("--node", o.node, registry::summary("node") + " (default: the document's output)");
  cmd->add_option("--size", o.size, "Image size WxH")->capture_default_str();
  cmd->add_option("--azimuth", o.azimuth, registry::summary("azimuth"))->capture_default_str();
  cmd->add_option("--elevation", o.elevation, registry::summary("elevation"))->capture_default_str();
  cmd->add_option("--zoom", o.zoom, registry::summary("zoom"))->capture_default_str();
  cmd->add_option("--look-at", o.look_at, "Point X,Y,Z (default: the centre of the bounds)");
  cmd->add_flag("--orthographic", o.orthographic, registry::summary("orthographic"));
  cmd->add_option("--shading", o.shading, registry::summary("shading") + ": on or off")
      ->check(CLI::IsMember({"on", "off"}))->capture_default_str();
  cmd->add_option("--jitter", o.jitter, registry::summary("jitter") + ": on or off")
      ->check(CLI::IsMember({"on", "off"}))->capture_default_str();
  cmd->add_option("--step", o.step, registry::summary("step_length"))->capture_default_str();
  cmd->add_option("--subsample", o.subsample, "Trace every n-th pixel (progressive preview): 1, 2, 4 or 8")
      ->check(CLI::IsMember({1, 2, 4, 8}))->capture_default_str();
  cmd->add_option("--threads", o.threads, registry::summary("threads"))->capture_default_str();
  cmd->add_option("--background", o.background, "Background colour R,G,B in [0,1]")->capture_default_str();
  cmd->add_option("--highlight", o.highlight, "Draw the samples of a histogram region, e.g. "
                                              "'value=0.4:0.6,gradmag=10:inf' or 'polygon=v:g;v:g;v:g'");
  cmd->add_option("--highlight-colour", o.highlight_colour, "R,G,B")->capture_default_str();
  cmd->add_option("--highlight-opacity", o.highlight_opacity, "0 to 1")->capture_default_str();
  cmd->add_option("--highlight-radius", o.highlight_radius, "Pixels")->capture_default_str();
  cmd->add_option("--table-size", o.table_size, registry::summary("table_size"));
}

std::array<float, 3> parse_colour(const std::string& text, const std::string& option) {
  const auto v = parse_numbers(text, option);
  if (v.size() != 3) throw Error("", option, "expected R,G,B, got '" + text + "'");
  for (double c : v)
    if (c < 0 || c > 1) throw Error("", option, "expected components in [0, 1], got '" + text + "'");
  return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
}

// The view as the session's render request; bad options fail here, before any reading.
RenderRequest render_request(const ViewOptions& o) {
  RenderRequest r;
  const auto size = parse_sizes(o.size, "--size");
  if (size.size() != 2) throw Error("", "--size", "expected WxH, got '" + o.size + "'");
  r.camera.width = size[0];
  r.camera.height = size[1];
  r.camera.azimuth = o.azimuth;
  r.camera.elevation = o.elevation;
  r.camera.zoom = o.zoom;
  r.camera.orthographic = o.orthographic;
  if (!o.look_at.empty()) r.camera.look_at = parse_triple(o.look_at, "--look-at");
  render::View(r.camera, {0, 1, 0, 1, 0, 1});  // checks the camera's own limits
  if (!(o.step > 0) || o.step > 100) throw Error("", "--step", "expected a step in (0, 100]");
  r.step_length = o.step;
  r.shading = o.shading == "on";
  r.jitter = o.jitter == "on";
  r.preview_subsample = o.subsample;
  if (o.threads < 0) throw Error("", "--threads", "expected 0 (all) or more");
  r.threads = o.threads;
  r.node = o.node;
  r.table_size = o.table_size;
  if (!o.highlight.empty()) {
    r.highlight = render::parse_region(o.highlight);
    r.highlight_style.colour = parse_colour(o.highlight_colour, "--highlight-colour");
    if (o.highlight_opacity < 0 || o.highlight_opacity > 1)
      throw Error("", "--highlight-opacity", "expected 0 to 1");
    r.highlight_style.opacity = o.highlight_opacity;
    if (o.highlight_radius < 0 || o.highlight_radius > 32)
      throw Error("", "--highlight-radius", "expected 0 to 32 pixels");
    r.highlight_style.radius = o.highlight_radius;
  }
  parse_colour(o.background, "--background");
  return r;
}

std::unique_ptr<Session> open_session(const std::vector<std::string>& inputs, const DataOptions& d,
                                      const tf::Document& doc, bool quiet) {
  auto session = open_session(inputs, d, quiet);
  session->set_document(doc);
  return session;
}

Frame draw(Session& session, RenderRequest r, const ViewOptions& o) {
  return session.render(r, o.subsample > 1 ? Quality::preview : Quality::full);
}

struct RenderState {
  std::vector<std::string> inputs;
  DataOptions data;
  ViewOptions view;
  std::optional<double> time;
  std::string output;
  int blocks = 0;
};

// Under mpirun: every rank renders its blocks of the grid, rank 0 writes the composited
// image (docs/DISTRIBUTED.md).
void run_distributed_render(const RenderState& st, const RenderRequest& request, const tf::Document& doc,
                            bool quiet) {
  if (st.time) throw Error("", "--time", "under mpirun choose the series' step with --data-step");
  if (request.highlight) throw Error("", "--highlight", "the highlight does not run distributed");
  if (st.view.subsample != 1) throw Error("", "--subsample", "a distributed render traces every pixel");
  const dist::GridSource source = distributed_grid(st.inputs, st.data.in, "render");
  tf::BakeRequest bake;
  bake.node = request.node.empty() ? doc.output : request.node;
  if (request.table_size > 0)
    bake.size.assign(static_cast<std::size_t>(doc.space_of(bake.node).dims()), request.table_size);
  if (!tf::reduction_spaces(doc, bake.node).empty())
    throw Error(st.view.tf_file, "tf/nodes",
                "the document reduces a TF by its histogram, which a distributed render does not compute");
  const tf::Table table = tf::bake(doc, bake);
  const render::RenderOptions o = render_options(request);
  const dist::GridRequest r{.step = st.data.step.value_or(0),
                            .needs = render::needs_for(table, request.shading),
                            .estimator = base_request(st.data).estimator};
  dist::Report report;
  const RgbaFloatImage image = dist::render(source, table, o, r, {.blocks = st.blocks}, &report);
  if (dist::rank() != 0) return;
  const Rgb8Image img = render::to_picture(image, parse_colour(st.view.background, "--background"));
  picture::write_png(img, st.output);
  std::ostringstream what;
  what << img.width << "x" << img.height << ", grid, " << report.ranks << " ranks, " << report.blocks << " blocks, "
       << std::fixed << std::setprecision(3) << report.seconds << " s, at most "
       << std::setprecision(0) << static_cast<double>(report.peak_rank_bytes) / (1 << 20) << " MiB per rank, "
       << report.reduction_rounds << " compositing rounds, " << report.reduction_bytes << " bytes between ranks";
  report_written(st.output, what.str(), quiet);
}

void run_render(const RenderState& st, bool quiet) {
  if (std::filesystem::path(st.output).extension() != ".png")
    throw Error("", "--output", "expected a .png file, got '" + st.output + "'");
  RenderRequest request = render_request(st.view);
  const tf::Document doc = load_tf(st.view.tf_file);
  if (dist::launched_by_mpi()) return run_distributed_render(st, request, doc, quiet);
  const auto session = open_session(st.inputs, st.data, doc, quiet);
  const Dataset& data = session->dataset();
  request.time = st.time;
  request.step = st.data.step.value_or(st.time && data.steps.size() > 1 ? render::step_at(data, *st.time) : 0);
  Frame f;
  {
    Progress p("rendering", quiet);
    f = draw(*session, request, st.view);
  }
  const Rgb8Image img = render::to_picture(f.image, parse_colour(st.view.background, "--background"));
  picture::write_png(img, st.output);
  std::ostringstream what;
  what << img.width << "x" << img.height << ", " << (data.structured() ? "grid" : "mesh") << ", "
       << std::fixed << std::setprecision(3) << f.stats.seconds << " s";
  if (!st.view.highlight.empty()) what << ", " << f.highlighted << " samples highlighted";
  report_written(st.output, what.str(), quiet);
}

struct AnimateState {
  std::vector<std::string> inputs;
  DataOptions data;
  ViewOptions view;
  std::string output;
};

void run_animate(const AnimateState& st, bool quiet) {
  RenderRequest request = render_request(st.view);
  const tf::Document doc = load_tf(st.view.tf_file);
  const auto session = open_session(st.inputs, st.data, doc, quiet);
  const Dataset& data = session->dataset();
  std::filesystem::create_directories(st.output);
  const int digits = std::max<int>(4, static_cast<int>(std::to_string(data.steps.size()).size()));
  double seconds = 0;
  for (std::size_t s = 0; s < data.steps.size(); ++s) {
    request.step = s;
    request.time = render::step_time(data, s);
    const Frame f = draw(*session, request, st.view);
    const Rgb8Image img = render::to_picture(f.image, parse_colour(st.view.background, "--background"));
    std::ostringstream name;
    name << "frame_" << std::setw(digits) << std::setfill('0') << s << ".png";
    picture::write_png(img, std::filesystem::path(st.output) / name.str());
    seconds += f.stats.seconds;
  }
  std::ostringstream what;
  what << data.steps.size() << " frames, " << std::fixed << std::setprecision(2) << seconds << " s rendering";
  report_written(st.output, what.str(), quiet);
}

}  // namespace

void register_render(CLI::App& app, const GlobalOptions& global) {
  {
    auto st = std::make_shared<RenderState>();
    CLI::App* cmd = app.add_subcommand("render", "Volume-render a grid or tetrahedral mesh with a TF document");
    cmd->add_option("FILE", st->inputs, "Dataset (file, pattern or list of a series)")->required();
    add_data_options(cmd, st->data);
    add_view_options(cmd, st->view);
    cmd->add_option("--time", st->time, registry::summary("time"));
    cmd->add_option("-o,--output", st->output, "Image (.png)")->required();
    cmd->add_option("--blocks", st->blocks, "Under mpirun: blocks of the grid's decomposition (default one per rank)")
        ->check(CLI::PositiveNumber);
    cmd->callback([st, &global] { run_render(*st, global.quiet); });
  }
  {
    auto st = std::make_shared<AnimateState>();
    CLI::App* cmd = app.add_subcommand("animate", "One frame per time step of a series, with the key-framed TF");
    cmd->add_option("SERIES", st->inputs, "Series (pattern, .pvd or list of files)")->required();
    add_data_options(cmd, st->data);
    add_view_options(cmd, st->view);
    cmd->add_option("-o,--output", st->output, "Folder for frame_0000.png, …")->required();
    cmd->callback([st, &global] { run_animate(*st, global.quiet); });
  }
}

}  // namespace volsig::cli
