// SPDX-License-Identifier: MIT
// Rendering benchmark: a 512² image of a 256³ grid (Marschner–Lobb,
// 1D TF, shading on) and of a ≈1.25M-tet mesh (the blurred sphere on grid_to_tets of 64³,
// 1D TF, no shading), timed with one thread and all threads; a 256² progressive first
// image of the grid; and small-step reference images. The inputs are written as .vti/.vtu
// and the cameras, TFs and steps as render.json, so bench/peer_render.py renders exactly
// the same data with VTK and compares its images with the same reference.
//
// Usage: volsig_bench_render OUT_DIR [--grid N] [--mesh-grid M] [--size S] [--repeat R]
//                                   [--reference-step S]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "volsig/io.hpp"
#include "volsig/picture.hpp"
#include "volsig/render.hpp"
#include "volsig/synth.hpp"

namespace {

namespace fs = std::filesystem;
using namespace volsig;
using Clock = std::chrono::steady_clock;

struct Settings {
  fs::path out;
  std::int64_t grid = 256, mesh_grid = 64;
  int size = 512, repeat = 3;
  double step = 0.5, reference_step = 0.05;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
};

// The 1D TF as control points (what VTK gets) and baked into a table (what volsig gets):
// 1024 entries, so the multilinear table is within 1/1024 of the piecewise-linear curve.
struct Tf1D {
  tf::Curve1D curve;
  tf::Table table;
};
Tf1D make_tf(tf::Curve1D curve) {
  Tf1D t{std::move(curve), tf::make_table({{.quantity = tf::Quantity::value, .min = 0, .max = 1, .bins = 1024}})};
  for (int i = 0; i < t.table.size(0); ++i) t.table.at(i) = t.curve.at((i + 0.5) / t.table.size(0));
  return t;
}

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Timed {
  RgbaFloatImage image;
  render::RenderStats stats;
  double best = 1e300;
  std::vector<double> all;
};
// One render not timed (page cache, first touch of the tables), then the best of `repeat`.
Timed time_render(const render::Renderer& r, const tf::Table& table, render::RenderOptions o, int threads,
                 int repeat) {
  o.threads = threads;
  Timed t;
  t.image = r.render(table, o, &t.stats);
  for (int i = 0; i < repeat; ++i) {
    const auto t0 = Clock::now();
    t.image = r.render(table, o, &t.stats);
    t.all.push_back(seconds_since(t0));
    t.best = std::min(t.best, t.all.back());
  }
  return t;
}

void write_rgb8(const Rgb8Image& img, const fs::path& p) {
  std::ofstream(p, std::ios::binary)
      .write(reinterpret_cast<const char*>(img.pixels.data()), static_cast<std::streamsize>(3 * img.pixels.size()));
}

std::string vec(const Vec3& v) {
  std::ostringstream s;
  s.precision(17);
  s << "[" << v[0] << ", " << v[1] << ", " << v[2] << "]";
  return s.str();
}

std::string tf_json(const tf::Curve1D& c) {
  std::ostringstream s;
  s.precision(17);
  s << "{\"colour\": [";
  for (std::size_t i = 0; i < c.colour.size(); ++i)
    s << (i ? ", " : "") << "[" << c.colour[i].x << ", " << c.colour[i].r << ", " << c.colour[i].g << ", "
      << c.colour[i].b << "]";
  s << "], \"opacity\": [";
  for (std::size_t i = 0; i < c.opacity.size(); ++i)
    s << (i ? ", " : "") << "[" << c.opacity[i].x << ", " << c.opacity[i].a << "]";
  s << "]}";
  return s.str();
}

struct CaseSpec {
  std::string name, label, kind, file, array;
  double target_ratio = 1;
  bool one_thread = true;  // also time with one thread (else all threads only)
};

// Renders one case at the default step (1 thread and all threads) and the reference, writes
// the images, and returns its JSON entry.
std::string run_case(const Settings& s, const CaseSpec& c, const render::Renderer& r, const Tf1D& tf,
                     const render::Lighting& lighting, double setup_s) {
  render::RenderOptions o;
  o.camera.width = o.camera.height = s.size;
  o.step = s.step;
  o.reference_step = 1.0;
  o.lighting = lighting;
  const render::View view(o.camera, r.bounds());
  std::ostringstream js;
  js.precision(17);
  js << "  \"" << c.name << "\": {\"label\": \"" << c.label << "\", \"kind\": \"" << c.kind
     << "\", \"file\": \"" << c.file << "\", \"array\": \"" << c.array << "\", \"repeat\": " << s.repeat
     << ", \"target_ratio\": " << c.target_ratio << ", \"setup_s\": " << setup_s
     << ",\n    \"step_world\": " << s.step * r.reference_length()
     << ", \"reference_step_world\": " << o.reference_step * r.reference_length()
     << ", \"reference_length\": " << r.reference_length() << ",\n    \"lighting\": {\"enabled\": "
     << (lighting.enabled ? "true" : "false") << ", \"ambient\": " << lighting.ambient
     << ", \"diffuse\": " << lighting.diffuse << ", \"specular\": " << lighting.specular
     << ", \"shininess\": " << lighting.shininess << "},\n    \"camera\": {\"eye\": " << vec(view.eye())
     << ", \"look_at\": " << vec(view.look_at()) << ", \"up\": " << vec(view.up())
     << ", \"fov_y\": " << o.camera.fov_y << ", \"orthographic\": " << (o.camera.orthographic ? "true" : "false")
     << ", \"half_height\": " << view.half_height() << ", \"width\": " << s.size << ", \"height\": " << s.size
     << "},\n    \"tf\": " << tf_json(tf.curve) << ",\n    \"ours\": {";
  RgbaFloatImage default_image;
  std::vector<int> counts{s.threads};
  if (c.one_thread && s.threads != 1) counts.insert(counts.begin(), 1);
  for (std::size_t k = 0; k < counts.size(); ++k) {
    const auto t = time_render(r, tf.table, o, counts[k], s.repeat);
    std::cout << c.label << ": " << counts[k] << " thread(s): best " << t.best * 1e3 << " ms ("
              << t.stats.rays << " rays, " << t.stats.samples << " samples, " << t.stats.skipped
              << " macro-cells skipped)\n";
    js << (k ? ", " : "") << "\"" << counts[k] << "\": {\"best_s\": " << t.best << ", \"samples\": "
       << t.stats.samples << ", \"rays\": " << t.stats.rays << ", \"skipped\": " << t.stats.skipped << "}";
    default_image = t.image;
  }
  render::RenderOptions ro = o;
  ro.step = s.reference_step;
  ro.threads = s.threads;
  const auto t0 = Clock::now();
  const RgbaFloatImage reference = r.render(tf.table, ro);
  const double ref_s = seconds_since(t0);
  const double err = render::rmse(default_image, reference);
  std::cout << c.label << ": reference (step " << s.reference_step << ") " << ref_s << " s; RMSE of step "
            << s.step << " against it " << err << "\n";
  const Rgb8Image pd = render::to_picture(default_image), pr = render::to_picture(reference);
  picture::write_png(pd, s.out / (c.name + "_volsig.png"));
  picture::write_png(pr, s.out / (c.name + "_reference.png"));
  write_rgb8(pd, s.out / (c.name + "_volsig.rgb"));
  write_rgb8(pr, s.out / (c.name + "_reference.rgb"));
  js << "},\n    \"reference_s\": " << ref_s << ", \"rmse_float\": " << err << ", \"images\": {\"default\": \""
     << c.name << "_volsig.rgb\", \"reference\": \"" << c.name << "_reference.rgb\"}}";
  return js.str();
}

Settings parse(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: volsig_bench_render OUT_DIR [--grid N] [--mesh-grid M] [--size S] [--repeat R] "
                 "[--reference-step S] [--threads T]\n";
    std::exit(2);
  }
  Settings s;
  s.out = argv[1];
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const char* v = argv[i + 1];
    if (k == "--grid") s.grid = std::atoll(v);
    else if (k == "--mesh-grid") s.mesh_grid = std::atoll(v);
    else if (k == "--size") s.size = std::atoi(v);
    else if (k == "--repeat") s.repeat = std::atoi(v);
    else if (k == "--reference-step") s.reference_step = std::atof(v);
    else if (k == "--threads") s.threads = std::atoi(v);
    else {
      std::cerr << "volsig_bench_render: unknown option " << k << "\n";
      std::exit(2);
    }
  }
  return s;
}

// Grid: Marschner–Lobb (values in [0, 1]); a shell at 0.5 over a faint interior. Also the
// progressive first images (256², every 4th / 8th pixel traced) into `progressive`.
std::string grid_case(const Settings& s, std::string& progressive) {
  Dataset grid = synth::marschner_lobb_grid(s.grid);
  grid.steps[0].name = "f";
  const std::string file = "ml" + std::to_string(s.grid) + ".vti";
  io::write(grid, s.out / file);
  const Tf1D tf = make_tf({.colour = {{0.0, 0.1f, 0.2f, 0.9f}, {0.5, 1.0f, 0.6f, 0.2f}, {1.0, 1.0f, 1.0f, 0.9f}},
                           .opacity = {{0.0, 0}, {0.4, 0}, {0.5, 0.35f}, {0.6, 0.04f}, {1.0, 0.04f}}});
  const render::Lighting lighting;
  const auto t0 = Clock::now();
  render::GridRenderer r(grid.grid(), render::make_channels(grid, 0, render::needs_for(tf.table, true)));
  const double setup = seconds_since(t0);
  std::cout << "grid " << s.grid << "^3: channels (prewitt) + macro-cells " << setup << " s\n";
  const std::string js =
      run_case(s, {"grid", "grid " + std::to_string(s.grid) + "^3, 1D TF, shading", "grid", file, "f", 2.0}, r, tf,
               lighting, setup) +
      ",\n";
  // The same grid unshaded: VTK's lighting differs from volsig's (one-sided, quantised
  // normals), so the image error of sampling alone is measured without it.
  render::Lighting flat;
  flat.enabled = false;
  const std::string js_flat =
      run_case(s, {"grid_flat", "grid " + std::to_string(s.grid) + "^3, 1D TF, no shading", "grid", file, "f", 2.0,
                   false},
               r, tf, flat, setup);

  render::RenderOptions o;
  o.camera.width = o.camera.height = 256;
  o.step = s.step;
  o.lighting = lighting;
  std::ostringstream pj;
  pj.precision(17);
  for (int sub : {4, 8, 1}) {
    o.subsample = sub;
    const auto t = time_render(r, tf.table, o, s.threads, std::max(s.repeat, 5));
    std::cout << "256^2, subsample " << sub << ", " << s.threads << " threads: best " << t.best * 1e3 << " ms\n";
    pj << (sub == 4 ? "" : ", ") << "{\"width\": 256, \"height\": 256, \"subsample\": " << sub
       << ", \"threads\": " << s.threads << ", \"best_s\": " << t.best << "}";
  }
  progressive = pj.str();
  return js + js_flat;
}

// Mesh: the blurred sphere (METHODS.md §9) on the nodes of an M³ grid, 5 tets per cell.
std::string mesh_case(const Settings& s) {
  Dataset mesh;
  mesh.geometry = grid_to_tets(cube_grid(s.mesh_grid));
  const synth::BlurredSphere sphere;
  ScalarField f;
  f.name = "f";
  for (const Vec3& p : mesh.mesh().points) f.values.push_back(static_cast<float>(sphere.value(p)));
  update_stats(f);
  mesh.steps.push_back(std::move(f));
  const std::string file = "sphere_tets" + std::to_string(s.mesh_grid) + ".vtu";
  io::write(mesh, s.out / file);
  const Tf1D tf = make_tf({.colour = {{0.0, 0.2f, 0.3f, 1.0f}, {0.5, 0.9f, 0.9f, 0.3f}, {1.0, 1.0f, 0.3f, 0.1f}},
                           .opacity = {{0.0, 0}, {0.2, 0}, {0.5, 0.3f}, {0.8, 0.02f}, {1.0, 0.02f}}});
  render::Lighting off;
  off.enabled = false;  // VTK's unstructured ray caster does not shade
  const auto t0 = Clock::now();
  render::MeshRenderer r(mesh.mesh(), render::make_channels(mesh, 0, render::needs_for(tf.table, false)));
  const double setup = seconds_since(t0);
  std::cout << "mesh " << mesh.mesh().tets.size() << " tets: setup (BVH, adjacency) " << setup << " s\n";
  return run_case(s, {"mesh", "mesh " + std::to_string(mesh.mesh().tets.size()) + " tets, 1D TF", "mesh", file, "f", 5.0},
                  r, tf, off, setup);
}

}  // namespace

int main(int argc, char** argv) try {
  const Settings s = parse(argc, argv);
  fs::create_directories(s.out);
  std::string progressive;
  const std::string grid = grid_case(s, progressive);
  const std::string mesh = mesh_case(s);
  std::ofstream(s.out / "render.json") << "{\"threads\": " << s.threads << ", \"cases\": {\n"
                                       << grid << ",\n" << mesh << "\n}, \"progressive\": [" << progressive << "]}\n";
  std::cout << "wrote " << (s.out / "render.json").string() << "\n";
  return 0;
} catch (const std::exception& e) {
  std::cerr << "volsig_bench_render: " << e.what() << "\n";
  return 1;
}
