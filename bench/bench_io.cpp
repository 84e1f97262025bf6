// SPDX-License-Identifier: MIT
// PENDING
#include <benchmark/benchmark.h>
BENCHMARK_MAIN();
