// SPDX-License-Identifier: MIT
// Reading and mesh-topology benchmarks. run-benchmarks times VTK's own readers on the
// same files in the same run and prints the ratios.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "io/vtk/vtk_legacy_check.hpp"
#include "volsig/geometry.hpp"
#include "volsig/io.hpp"
#include "volsig/synth.hpp"

namespace {

std::filesystem::path bench_dir() {
  const char* d = std::getenv("VOLSIG_BENCH_DIR");
  return d ? d : std::filesystem::temp_directory_path() / "volsig-bench";
}

// The sphere on n³ written once per format; reused across runs.
std::filesystem::path sphere_file(int n, const char* ext, bool compress) {
  const auto dir = bench_dir();
  std::filesystem::create_directories(dir);
  const auto path = dir / ("sphere" + std::to_string(n) + (compress ? "z" : "") + ext);
  if (!std::filesystem::exists(path)) {
    volsig::io::WriteOptions w;
    w.compress = compress;
    volsig::io::write(volsig::synth::sphere_grid({}, n), path, w);
  }
  return path;
}

void BM_ReadNrrdRaw(benchmark::State& state) {
  const auto f = sphere_file(static_cast<int>(state.range(0)), ".nrrd", false);
  for (auto _ : state) benchmark::DoNotOptimize(volsig::io::read(f));
  state.SetBytesProcessed(state.iterations() * std::filesystem::file_size(f));
}
BENCHMARK(BM_ReadNrrdRaw)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond);

void BM_ReadVtiZlib(benchmark::State& state) {
  const auto f = sphere_file(static_cast<int>(state.range(0)), ".vti", true);
  for (auto _ : state) benchmark::DoNotOptimize(volsig::io::read(f));
}
BENCHMARK(BM_ReadVtiZlib)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond);

// A Delaunay sphere mesh of n points as a legacy .vtk, BINARY or ASCII (VTK's own writer,
// through /usr/bin/python3, once): what the cell-list walk costs beside the whole read.
std::filesystem::path legacy_mesh(int n, bool ascii) {
  const auto dir = bench_dir();
  std::filesystem::create_directories(dir);
  const auto vtu = dir / ("mesh" + std::to_string(n) + ".vtu");
  const auto vtk = dir / ("mesh" + std::to_string(n) + (ascii ? "_ascii.vtk" : ".vtk"));
  if (!std::filesystem::exists(vtk)) {
    if (!std::filesystem::exists(vtu))
      volsig::io::write(volsig::synth::sphere_mesh({}, volsig::synth::PointDistribution::random, n, 1), vtu);
    const std::string cmd = "/usr/bin/python3 -c \"import vtk; r = vtk.vtkXMLUnstructuredGridReader(); "
                            "r.SetFileName('" + vtu.string() + "'); w = vtk.vtkUnstructuredGridWriter(); "
                            "w.SetInputConnection(r.GetOutputPort()); w.SetFileTypeTo" +
                            (ascii ? "ASCII" : "Binary") + "(); w.SetFileName('" + vtk.string() + "'); w.Write()\"";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("cannot write " + vtk.string());
  }
  return vtk;
}

// Args: points, ASCII (1) or BINARY (0). The ASCII walk parses every value of the points
// and cells, as VTK's reader will.
void BM_LegacyCellCheck(benchmark::State& state) {
  const bool ascii = state.range(1) != 0;
  const auto f = legacy_mesh(static_cast<int>(state.range(0)), ascii);
  for (auto _ : state) benchmark::DoNotOptimize(volsig::io::detail::check_legacy_dataset(f, f.string(), !ascii, volsig::io::detail::LegacyKind::unstructured_grid, UINT64_MAX));
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(std::filesystem::file_size(f)));
}
BENCHMARK(BM_LegacyCellCheck)->Args({200000, 0})->Args({200000, 1})->Unit(benchmark::kMillisecond);

void BM_ReadVtkLegacyMesh(benchmark::State& state) {  // the check included
  const auto f = legacy_mesh(static_cast<int>(state.range(0)), state.range(1) != 0);
  for (auto _ : state) benchmark::DoNotOptimize(volsig::io::read(f));
}
BENCHMARK(BM_ReadVtkLegacyMesh)->Args({200000, 0})->Args({200000, 1})->Unit(benchmark::kMillisecond);

void BM_FaceAdjacency(benchmark::State& state) {
  volsig::GridGeometry g;
  const auto n = state.range(0);
  g.dims = {n, n, n};
  const volsig::TetMesh m = volsig::grid_to_tets(g);
  for (auto _ : state) benchmark::DoNotOptimize(volsig::compute_face_adjacency(m));
  state.counters["tets"] = static_cast<double>(m.tets.size());
}
BENCHMARK(BM_FaceAdjacency)->Arg(34)->Arg(60)->Unit(benchmark::kMillisecond);

void BM_EdgeStats(benchmark::State& state) {
  volsig::GridGeometry g;
  const auto n = state.range(0);
  g.dims = {n, n, n};
  const volsig::TetMesh m = volsig::grid_to_tets(g);
  for (auto _ : state) benchmark::DoNotOptimize(volsig::compute_edge_stats(m));
}
BENCHMARK(BM_EdgeStats)->Arg(60)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
