// SPDX-License-Identifier: MIT
// The design session's interactive latencies (docs/PERFORMANCE.md, "The session"): what a
// person waits for in the designer, measured through the Session API as the server uses
// it, on the 256³ blurred sphere (grid) and the Blunt Fin mesh (187,395 tets), with the
// threads oneTBB is given (VOLSIG_BENCH_THREADS, default 2):
// - open → first full 512² frame (channels, renderer set-up, bake, render);
// - a TF edit → the progressive preview frame, and → the full 512² frame;
// - a change of the gradient estimator → the new value × |∇f| histogram;
// - the session's memory with ∇f cached, as a multiple of the float volume.
// There is no peer here: the targets are absolute. Each latency is the median of
// --repeat runs (default 5), each after a different edit so no table is reused.
//
// Usage: volsig_bench_session [--grid N] [--repeat R] [--mesh PATH_XYZ PATH_Q]
#include <tbb/global_control.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "volsig/session.hpp"
#include "volsig/synth.hpp"

namespace {

using namespace volsig;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

// Resident memory of this process in bytes (/proc/self/statm, pages).
double resident_bytes() {
  std::ifstream f("/proc/self/statm");
  double size = 0, resident = 0;
  f >> size >> resident;
  return resident * static_cast<double>(sysconf(_SC_PAGE_SIZE));
}

RenderRequest view(int size) {
  RenderRequest r;
  r.camera.width = r.camera.height = size;
  return r;
}

// A 1D TF over the data's value range that shows an iso-band, moved by each edit.
std::string move_band(const Session& s, int i) {
  const auto doc = s.document();
  const tf::SpaceAxis& x = doc->spaces[0].axes[0];
  const double lo = x.min + (0.3 + 0.01 * i) * (x.max - x.min);
  const double hi = lo + 0.2 * (x.max - x.min);
  return R"([{"op": "replace", "path": "/tfs/0/opacity", "value": [[)" + std::to_string(x.min) + ", 0], [" +
         std::to_string(lo) + ", 0], [" + std::to_string(hi) + ", 0.6], [" + std::to_string(x.max) + ", 0.6]]}]";
}

struct Figures {
  double gradient_hist = 0, memory_gradient = 0;  // the first histogram that stores ∇f
  double open_to_first = 0, edit_preview = 0, edit_full = 0, estimator_hist = 0, memory_ratio = 0;
  double cached_hist = 0;
};

Figures measure(std::unique_ptr<Session> session, int repeat, double float_volume, double rss_before) {
  Figures f;
  // ∇f cached (the outlier filter needs the |∇f| array), before any render.
  stats::HistogramRequest with_gradient;
  with_gradient.estimator.outlier_sigmas = 10;
  auto t0 = Clock::now();
  session->histogram(with_gradient);
  f.gradient_hist = ms_since(t0);
  f.memory_gradient = (resident_bytes() - rss_before) / float_volume;
  t0 = Clock::now();
  session->render(view(512));
  f.open_to_first = ms_since(t0);
  std::vector<double> preview, full;
  for (int i = 0; i < repeat; ++i) {
    session->apply(move_band(*session, 2 * i));
    t0 = Clock::now();
    session->render(view(256), Quality::preview);
    preview.push_back(ms_since(t0));
    session->apply(move_band(*session, 2 * i + 1));
    t0 = Clock::now();
    session->render(view(512), Quality::full);
    full.push_back(ms_since(t0));
  }
  f.edit_preview = median(preview);
  f.edit_full = median(full);
  const bool grid = session->dataset().structured();
  const std::vector<deriv::Gradient> estimators =
      grid ? std::vector{deriv::Gradient::central, deriv::Gradient::sobel, deriv::Gradient::ls6,
                         deriv::Gradient::ls26, deriv::Gradient::wls}
           : std::vector{deriv::Gradient::knn_ls, deriv::Gradient::knn_wls_dc, deriv::Gradient::knn_wls};
  std::vector<double> hist, cached;
  for (std::size_t i = 0; i < estimators.size(); ++i) {
    stats::HistogramRequest r;
    r.estimator.gradient = estimators[i];
    t0 = Clock::now();
    session->histogram(r);
    hist.push_back(ms_since(t0));
  }
  f.estimator_hist = median(hist);
  {
    // The default estimator with the outlier filter: the |∇f| array, cached, is binned.
    stats::HistogramRequest r = with_gradient;
    for (int i = 0; i < repeat; ++i) {
      t0 = Clock::now();
      session->histogram(r);
      cached.push_back(ms_since(t0));
    }
  }
  f.cached_hist = median(cached);
  f.memory_ratio = (resident_bytes() - rss_before) / float_volume;
  return f;
}

void print(const char* what, const Figures& f, double voxels) {
  std::printf("%-28s %9.1f %7.2f %9.1f %9.1f %9.1f %9.1f %9.1f %7.2f  (%.0f samples)\n", what, f.gradient_hist,
              f.memory_gradient, f.open_to_first, f.edit_preview, f.edit_full, f.estimator_hist, f.cached_hist,
              f.memory_ratio, voxels);
}

}  // namespace

int main(int argc, char** argv) {
  std::int64_t n = 256;
  int repeat = 5;
  std::string xyz = "../shared/data/bluntfin/bluntfinxyz.bin", q = "../shared/data/bluntfin/bluntfinq.bin";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--grid" && i + 1 < argc) n = std::atoll(argv[++i]);
    else if (a == "--repeat" && i + 1 < argc) repeat = std::atoi(argv[++i]);
    else if (a == "--mesh" && i + 2 < argc) xyz = argv[++i], q = argv[++i];
    else {
      std::cerr << "usage: volsig_bench_session [--grid N] [--repeat R] [--mesh XYZ Q]\n";
      return 2;
    }
  }
  const char* env = std::getenv("VOLSIG_BENCH_THREADS");
  const int threads = env ? std::atoi(env) : 2;
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  std::printf("session latencies, %d threads, milliseconds (median of %d)\n", threads, repeat);
  std::printf("%-28s %9s %7s %9s %9s %9s %9s %9s %7s\n", "dataset", "∇f hist", "mem/vol", "first", "edit→prev",
              "edit→512²", "estimator", "cached", "mem/vol");
  {
    const double before = resident_bytes();
    Dataset d = synth::sphere_grid({}, n);
    const double volume = static_cast<double>(d.sample_count()) * sizeof(float);
    const double voxels = static_cast<double>(d.sample_count());
    const auto t0 = Clock::now();
    auto s = Session::open(std::move(d));
    const double open_ms = ms_since(t0);
    Figures f = measure(std::move(s), repeat, volume, before);
    f.gradient_hist += open_ms;
    print(("sphere " + std::to_string(n) + "^3 (grid)").c_str(), f, voxels);
  }
  if (std::filesystem::exists(xyz) && std::filesystem::exists(q)) {
    const double before = resident_bytes();
    io::ReadOptions read;
    read.q_file = q;
    read.array = "Density";
    const auto t0 = Clock::now();
    auto s = Session::open(std::vector<std::string>{xyz}, read);
    const double open_ms = ms_since(t0);
    const double volume = static_cast<double>(s->dataset().sample_count()) * sizeof(float);
    const double samples = static_cast<double>(s->dataset().sample_count());
    Figures f = measure(std::move(s), repeat, volume, before);
    f.gradient_hist += open_ms;
    print("Blunt Fin, Density (mesh)", f, samples);
  } else {
    std::printf("Blunt Fin not found at %s: mesh figures skipped\n", xyz.c_str());
  }
  std::printf("columns: ∇f hist: open + the first histogram that stores ∇f (value × |∇f| with the\n"
              "outlier filter), then mem/vol: resident memory added by the session ÷ the float volume;\n"
              "first: the first full 512² frame (channels, renderer set-up, bake, render); edit→prev: TF\n"
              "edit → 256² preview (every 4th pixel traced); edit→512²: TF edit → full 512² frame;\n"
              "estimator: a new gradient estimator → value × |∇f| histogram; cached: the outlier-filtered\n"
              "histogram from the cached ∇f; mem/vol: resident memory after all of it.\n");
  return 0;
}
