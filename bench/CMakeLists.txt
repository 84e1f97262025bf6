# SPDX-License-Identifier: MIT
# Benchmarks (make bench): Google Benchmark programs plus scripts that time the peers
# (VTK, Teem) in the same run and report ratios (docs/PERFORMANCE.md).
find_package(benchmark REQUIRED)
add_executable(volsig_bench_io bench_io.cpp)
target_link_libraries(volsig_bench_io PRIVATE volsig volsig_io benchmark::benchmark volsig_warnings)
# The legacy cell-list check is private to the library (src/io/vtk/vtk_legacy_check.hpp).
target_include_directories(volsig_bench_io PRIVATE ${PROJECT_SOURCE_DIR}/src)
add_executable(volsig_bench_mesh bench_mesh.cpp)
target_link_libraries(volsig_bench_mesh PRIVATE volsig_deriv benchmark::benchmark volsig_warnings)
add_executable(volsig_bench_grid_hist bench_grid_hist.cpp)
target_link_libraries(volsig_bench_grid_hist PRIVATE volsig benchmark::benchmark volsig_warnings)
# The fused histogram is private to the library (src/deriv/fused_histogram.hpp).
target_include_directories(volsig_bench_grid_hist PRIVATE ${PROJECT_SOURCE_DIR}/src)
add_executable(volsig_bench_render bench_render.cpp)
target_link_libraries(volsig_bench_render PRIVATE volsig_render volsig_synth volsig_io volsig_warnings)
add_executable(volsig_bench_session bench_session.cpp)
target_link_libraries(volsig_bench_session PRIVATE volsig_session volsig_synth TBB::tbb volsig_warnings)
