// SPDX-License-Identifier: MIT
// The fused value × |∇f| histogram (Prewitt, 256² bins) on the blurred sphere, against one
// streaming read of the same volume; run-benchmarks times VTK's vtkImageGradientMagnitude
// and Teem's vprobe + unu jhisto on that volume and prints the ratios (docs/PERFORMANCE.md).
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <vector>

#include "deriv/fused_histogram.hpp"  // private: bench/CMakeLists.txt adds src/
#include "volsig/derivatives.hpp"
#include "volsig/synth.hpp"

namespace {

std::filesystem::path bench_dir() {
  const char* d = std::getenv("VOLSIG_BENCH_DIR");
  return d ? d : std::filesystem::temp_directory_path() / "volsig-bench";
}

// The sphere on n³, generated once per process.
const volsig::Dataset& sphere(std::int64_t n) {
  static std::map<std::int64_t, volsig::Dataset> cache;
  auto it = cache.find(n);
  if (it == cache.end()) it = cache.emplace(n, volsig::synth::sphere_grid({}, n)).first;
  return it->second;
}

// The same volume as raw float32 (x fastest), the input of the peers too.
std::filesystem::path raw_file(std::int64_t n) {
  const auto dir = bench_dir();
  std::filesystem::create_directories(dir);
  const auto path = dir / ("sphere" + std::to_string(n) + ".f32");
  if (!std::filesystem::exists(path)) {
    const auto& v = sphere(n).steps[0].values;
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(v.data()),
               static_cast<std::streamsize>(v.size() * sizeof(float)));
  }
  return path;
}

void fused(benchmark::State& state, bool automatic) {
  const auto& ds = sphere(state.range(0));
  volsig::deriv::FusedHistogramOptions o{.gradient = volsig::deriv::Gradient::prewitt};
  if (!automatic) o.gradmag_range = {.kind = volsig::hist::RangeSpec::Kind::given, .a = 0, .b = 80};
  for (auto _ : state)
    benchmark::DoNotOptimize(
        volsig::deriv::grid_value_gradient_histogram(ds.grid(), ds.steps[0].values, o));
  state.SetBytesProcessed(state.iterations() *
                          static_cast<std::int64_t>(ds.steps[0].values.size() * 4));
}

// Automatic ranges: one max-|∇f| pass plus the histogram pass.
void BM_FusedPrewittHistogram(benchmark::State& state) { fused(state, true); }
BENCHMARK(BM_FusedPrewittHistogram)
    ->Arg(128)
    ->Arg(256)
    ->Arg(512)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// One thread, timed in CPU time: the figure to compare on a shared, loaded machine.
void BM_FusedPrewittHistogram1Thread(benchmark::State& state) {
  const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  fused(state, true);
}
BENCHMARK(BM_FusedPrewittHistogram1Thread)->Arg(256)->Unit(benchmark::kMillisecond);

// White noise on 256³: no constant background to skip, every node takes the stencil.
void BM_FusedPrewittHistogramNoise(benchmark::State& state) {
  const std::int64_t n = state.range(0);
  volsig::GridGeometry g;
  g.dims = {n, n, n};
  std::vector<float> v(g.node_count());
  std::uint32_t x = 12345;  // xorshift: deterministic, no <random> distribution cost
  for (float& f : v) {
    x ^= x << 13, x ^= x >> 17, x ^= x << 5;
    f = static_cast<float>(x >> 8) * (1.0f / 16777216.0f);
  }
  for (auto _ : state)
    benchmark::DoNotOptimize(volsig::deriv::grid_value_gradient_histogram(g, v, {}));
}
BENCHMARK(BM_FusedPrewittHistogramNoise)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime();

// A given |∇f| range: the histogram pass alone.
void BM_FusedPrewittHistogramGivenRange(benchmark::State& state) { fused(state, false); }
BENCHMARK(BM_FusedPrewittHistogramGivenRange)
    ->Arg(256)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The non-fused gradient (∇f and |∇f| volumes), for comparison with VTK's filter.
void BM_GridDerivativesPrewitt(benchmark::State& state) {
  const auto& ds = sphere(state.range(0));
  const volsig::deriv::GridDerivativeOptions o{.gradient = volsig::deriv::Gradient::prewitt,
                                               .second = volsig::deriv::SecondDerivative::none};
  for (auto _ : state)
    benchmark::DoNotOptimize(volsig::deriv::grid_derivatives(ds.grid(), ds.steps[0].values, o));
}
BENCHMARK(BM_GridDerivativesPrewitt)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime();

// One streaming read of the raw volume (page cache warm after the first run): read() in
// 1 MiB chunks, summing the bytes so the data is touched.
void BM_StreamingRead(benchmark::State& state) {
  const auto path = raw_file(state.range(0));
  std::vector<unsigned char> buf(1 << 20);
  for (auto _ : state) {
    const int fd = ::open(path.c_str(), O_RDONLY);
    std::uint64_t sum = 0;
    for (ssize_t got; (got = ::read(fd, buf.data(), buf.size())) > 0;)
      for (ssize_t i = 0; i < got; ++i) sum += buf[static_cast<std::size_t>(i)];
    ::close(fd);
    benchmark::DoNotOptimize(sum);
  }
  state.SetBytesProcessed(state.iterations() *
                          static_cast<std::int64_t>(std::filesystem::file_size(path)));
}
BENCHMARK(BM_StreamingRead)->Arg(256)->Unit(benchmark::kMillisecond);

}  // namespace
BENCHMARK_MAIN();
