# SPDX-License-Identifier: MIT
# The distributed tests run as one process (no launcher: one rank) and under mpirun with
# 1, 2, 3, 4 and 8 ranks (oversubscribed on small machines; CI runs as root).
add_executable(volsig_dist_tests test_main.cpp test_grid_histogram.cpp test_grid_render.cpp test_mesh_histogram.cpp)
target_link_libraries(volsig_dist_tests PRIVATE volsig_dist volsig_test_support GTest::gtest
  volsig_warnings)
if(VOLSIG_MPI)
  target_link_libraries(volsig_dist_tests PRIVATE MPI::MPI_C)
  # The C bindings only (OpenMPI's mpi.h would pull in its deprecated C++ ones).
  target_compile_definitions(volsig_dist_tests PRIVATE VOLSIG_TEST_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
endif()
set(VOLSIG_MPI_ENV OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  OMPI_MCA_rmaps_base_oversubscribe=1)
# Under the sanitizers, MPI_Finalize leaves OpenMPI's own allocations behind, many in MCA
# components it has already unloaded (no module left for a suppression to name): leak
# checking is off under mpirun, the address and UB checks stay on. The same code runs
# leak-checked as one process (Distributed.OneProcess).
if(VOLSIG_SANITIZE)
  list(APPEND VOLSIG_MPI_ENV "ASAN_OPTIONS=detect_leaks=0:abort_on_error=0:halt_on_error=1")
endif()
add_test(NAME Distributed.OneProcess COMMAND volsig_dist_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(Distributed.OneProcess PROPERTIES TIMEOUT 600)
if(VOLSIG_MPI)
  foreach(np 1 2 3 4 8)
    add_test(NAME Distributed.Ranks${np}
      COMMAND ${VOLSIG_MPIEXEC} --oversubscribe -np ${np} $<TARGET_FILE:volsig_dist_tests>
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(Distributed.Ranks${np} PROPERTIES TIMEOUT 600 ENVIRONMENT "${VOLSIG_MPI_ENV}"
      PROCESSORS 2)
  endforeach()
  # The controls: with the ghosts cut down (VOLSIG_TEST_GHOST_LAYERS) the comparison with
  # the serial result must fail, and fail for that reason (the message the test prints).
  function(volsig_dist_control name filter ghosts message)
    add_test(NAME Distributed.${name}
      COMMAND ${VOLSIG_MPIEXEC} --oversubscribe -np 3 $<TARGET_FILE:volsig_dist_tests> --gtest_filter=${filter}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(Distributed.${name} PROPERTIES TIMEOUT 600
      ENVIRONMENT "${VOLSIG_MPI_ENV};VOLSIG_TEST_GHOST_LAYERS=${ghosts}"
      PASS_REGULAR_EXPRESSION "${message}" PROCESSORS 2)
  endfunction()
  volsig_dist_control(WithoutGhostLayersTheCountsDiffer DistributedGridHistogram.*GiveTheSerialCounts* 0
    "distributed counts differ from the serial ones")
  volsig_dist_control(WithoutGhostLayersTheDerivativesDiffer *Derive* 0 "distributed .* differs? from the serial")
  # Meshes: without the ghost points the counts change; without the ghost cells the widened
  # fits do.
  volsig_dist_control(WithoutGhostPointsTheMeshCountsDiffer DistributedMeshHistogram.TheSphereMesh* 0
    "distributed mesh counts differ from the serial ones")
  volsig_dist_control(WithoutGhostCellsTheWidenedFitsDiffer DistributedMeshHistogram.StretchedCells* 1
    "distributed mesh fits differ from the serial ones")
  # The render: with the sampling's two layers but not the gradient stencil's, the shading
  # at the blocks' faces must change the image.
  volsig_dist_control(WithoutTheStencilsGhostLayersTheImagesDiffer *TheImageIsTheSerialOne* 2
    "the distributed image differs from the serial one")
endif()

# The CLI under mpirun, started from an ordinary test process.
if(VOLSIG_MPI)
  volsig_add_test(volsig_dist_cli_tests LIBS volsig_io nlohmann_json::nlohmann_json PNG::PNG
    SOURCES test_cli_under_mpirun.cpp ${PROJECT_SOURCE_DIR}/tests/server/png_decode.cpp)
  target_compile_definitions(volsig_dist_cli_tests PRIVATE VOLSIG_MPIEXEC="${VOLSIG_MPIEXEC}")
  add_dependencies(volsig_dist_cli_tests volsig_cli)
endif()
