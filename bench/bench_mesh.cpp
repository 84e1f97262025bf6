// SPDX-License-Identifier: MIT
// Mesh derivative benchmarks (docs/PERFORMANCE.md "Mesh derivatives"): the k-NN WLS
// gradient with k = 32 on 10⁵ and 10⁶ random points in the unit cube, split into the
// k-d tree build + queries and the gradient solve, plus the whole pipeline with f''.
// The k-NN path needs no tets, so the meshes carry points only.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <random>

#include "volsig/derivatives.hpp"
#include "volsig/neighbours.hpp"

namespace {

using volsig::deriv::Gradient;
using volsig::deriv::SecondDerivative;

constexpr std::size_t kK = 32;  // METHODS.md §2 default

struct Case {
  volsig::TetMesh mesh;
  std::vector<float> values;
};

// Random points and a smooth field, made once per size.
const Case& make_case(std::size_t n) {
  static std::map<std::size_t, Case> cases;
  auto it = cases.find(n);
  if (it != cases.end()) return it->second;
  Case c;
  std::mt19937_64 rng(n);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  c.mesh.points.resize(n);
  c.values.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    auto& p = c.mesh.points[i];
    p = {u(rng), u(rng), u(rng)};
    c.values[i] = static_cast<float>(std::sin(6 * p[0]) * std::cos(5 * p[1]) + p[2]);
  }
  return cases.emplace(n, std::move(c)).first->second;
}

const volsig::deriv::Neighbours& knn_of(std::size_t n) {
  static std::map<std::size_t, volsig::deriv::Neighbours> hoods;
  auto it = hoods.find(n);
  if (it == hoods.end())
    it = hoods.emplace(n, volsig::deriv::knn_neighbours(make_case(n).mesh.points, kK)).first;
  return it->second;
}

void set_rate(benchmark::State& state, std::size_t n) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
}

// k-d tree build + all queries.
void BM_KnnNeighbours(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Case& c = make_case(n);
  for (auto _ : state) benchmark::DoNotOptimize(volsig::deriv::knn_neighbours(c.mesh.points, kK));
  set_rate(state, n);
}
BENCHMARK(BM_KnnNeighbours)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The WLS gradient solve alone, neighbours given.
void BM_KnnWlsGradient(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Case& c = make_case(n);
  const auto& nb = knn_of(n);
  for (auto _ : state)
    benchmark::DoNotOptimize(volsig::deriv::mesh_derivatives(
        c.mesh, c.values, nb, {.gradient = Gradient::knn_wls, .second = SecondDerivative::none}));
  set_rate(state, n);
}
BENCHMARK(BM_KnnWlsGradient)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// f'' on top of the gradient (state.range(1): 0 = twice, 1 = hessian).
void BM_KnnWlsSecond(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Case& c = make_case(n);
  const auto& nb = knn_of(n);
  const auto second = state.range(1) == 0 ? SecondDerivative::twice : SecondDerivative::hessian;
  for (auto _ : state)
    benchmark::DoNotOptimize(volsig::deriv::mesh_derivatives(
        c.mesh, c.values, nb, {.gradient = Gradient::knn_wls, .second = second}));
  set_rate(state, n);
}
BENCHMARK(BM_KnnWlsSecond)->Args({1000000, 0})->Args({1000000, 1})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

// The whole pipeline of the target (< 5 s for 10⁶ points on 2 cores): neighbours then
// the WLS gradient.
void BM_KnnWlsPipeline(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Case& c = make_case(n);
  for (auto _ : state) {
    const auto nb = volsig::deriv::knn_neighbours(c.mesh.points, kK);
    benchmark::DoNotOptimize(volsig::deriv::mesh_derivatives(
        c.mesh, c.values, nb, {.gradient = Gradient::knn_wls, .second = SecondDerivative::none}));
  }
  set_rate(state, n);
}
BENCHMARK(BM_KnnWlsPipeline)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
