// SPDX-License-Identifier: MIT
// volsig demo -o DIR: the built-in showcase on generated data. It generates the blurred
// sphere as a grid and as a Delaunay mesh and the Marschner–Lobb field, writes them and
// their `info`, designs an automatic boundary TF (Kindlmann–Durkin) for each grid and
// renders it.
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "volsig/error.hpp"
#include "volsig/picture.hpp"
#include "volsig/render.hpp"
#include "volsig/session.hpp"
#include "volsig/statistics.hpp"
#include "volsig/tf/auto_boundary.hpp"
#include "volsig/tf/document.hpp"
#include "volsig/summary.hpp"
#include "volsig/synth.hpp"

namespace volsig::cli {

namespace {

struct DemoState {
  std::string output = "out/demo";
  std::int64_t grid = 128;
  std::size_t points = 100000;
};

void write_info(const Dataset& data, const std::filesystem::path& file,
                const std::filesystem::path& json_path) {
  const Dataset back = io::read(file);  // the info is of what was written, read back
  const DatasetSummary s = summarize(back);
  nlohmann::json j;
  j["file"] = file.filename().string();
  j["kind"] = kind_name(s.kind);
  j["points"] = s.points;
  j["cells"] = s.cells;
  j["range"] = {s.range.min, s.range.max};
  j["mean_edge"] = s.edges.mean;
  j["max_edge"] = s.edges.max;
  j["array"] = s.array;
  j["source"] = data.source;
  std::ofstream(json_path) << j.dump(2) << "\n";
}

// The automatic boundary TF of a grid (from its histogram volume), saved as a document,
// and the grid rendered with it.
void auto_tf_and_render(const Dataset& data, const std::filesystem::path& tf_path,
                        const std::filesystem::path& png_path, const std::string& colour, bool quiet) {
  Progress p("designing an automatic TF and rendering " + png_path.filename().string(), quiet);
  const auto session = Session::open(data, {.warm_up = false});
  const hist::Histogram volume = session->histogram(tf::histogram_volume_request()).histogram;
  const tf::Document doc = tf::automatic_boundary_tf(volume, tf::parse_emphasis("tent:1"), 1, colour);
  tf::save_document_file(doc, tf_path);
  session->set_document(doc);
  RenderRequest r;
  r.camera.width = r.camera.height = 512;
  r.camera.zoom = 1.4;
  picture::write_png(render::to_picture(session->render(r).image), png_path);
}

void run_demo(const DemoState& st, bool quiet) {
  const std::filesystem::path dir(st.output);
  std::filesystem::create_directories(dir);
  synth::BlurredSphere sphere;

  Dataset grid;
  {
    Progress p("generating the blurred sphere on a " + std::to_string(st.grid) + "³ grid", quiet);
    grid = synth::sphere_grid(sphere, st.grid);
    grid.source = "volsig synth sphere --grid " + std::to_string(st.grid);
    io::write(grid, dir / "sphere.nrrd");
  }
  write_info(grid, dir / "sphere.nrrd", dir / "sphere.info.json");

  Dataset mesh;
  {
    Progress p("tetrahedralising a boundary-refined sphere of " + std::to_string(st.points) +
                   " points", quiet);
    mesh = synth::sphere_mesh(sphere, synth::PointDistribution::boundary, st.points, 1);
    mesh.source = "volsig synth sphere --points " + std::to_string(st.points) +
                  " --distribution boundary --seed 1";
    io::WriteOptions w;
    w.extra_arrays = synth::sphere_analytic_arrays(sphere, mesh);
    io::write(mesh, dir / "sphere_mesh.vtu", w);
  }
  write_info(mesh, dir / "sphere_mesh.vtu", dir / "sphere_mesh.info.json");

  auto_tf_and_render(grid, dir / "sphere.tf.json", dir / "sphere_render.png", "cool-warm", quiet);
  Dataset ml;
  {
    Progress p("generating the Marschner–Lobb field on a " + std::to_string(st.grid) + "³ grid", quiet);
    ml = synth::marschner_lobb_grid(st.grid);
    ml.source = "volsig synth marschner-lobb --grid " + std::to_string(st.grid);
    io::write(ml, dir / "marschner_lobb.nrrd");
  }
  auto_tf_and_render(ml, dir / "marschner_lobb.tf.json", dir / "marschner_lobb_render.png", "viridis", quiet);

  std::cout << "volsig demo: output in " << std::filesystem::absolute(dir).lexically_normal().string()
            << "\n"
            << "  sphere.nrrd        blurred sphere, " << st.grid << "³ grid (open in ParaView or 3D Slicer)\n"
            << "  sphere.info.json   its volsig info\n"
            << "  sphere_mesh.vtu    the same sphere on a Delaunay mesh of " << mesh.sample_count()
            << " points, " << mesh.mesh().tets.size() << " tets, with analytic derivatives\n"
            << "  sphere_mesh.info.json\n"
            << "  sphere.tf.json     its automatic boundary TF (volsig tf auto); sphere_render.png the rendering\n"
            << "  marschner_lobb.nrrd, marschner_lobb.tf.json, marschner_lobb_render.png: the same for the\n"
            << "                     Marschner–Lobb test signal\n";
}

}  // namespace

void register_demo(CLI::App& app, const GlobalOptions& global) {
  auto st = std::make_shared<DemoState>();
  CLI::App* cmd = app.add_subcommand("demo", "Run the built-in showcase on generated data");
  cmd->add_option("-o,--output", st->output, "Output folder")->capture_default_str();
  cmd->add_option("--grid", st->grid, "Sphere grid size")->capture_default_str();
  cmd->add_option("--points", st->points, "Sphere mesh points")->capture_default_str();
  cmd->callback([st, &global] {
    if (st->grid < 2 || st->grid > 512) throw Error("", "--grid", "expected 2 ≤ N ≤ 512");
    if (st->points < 100 || st->points > 5'000'000)
      throw Error("", "--points", "expected 100 ≤ N ≤ 5000000");
    run_demo(*st, global.quiet);
  });
}

}  // namespace volsig::cli
