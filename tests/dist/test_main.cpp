// SPDX-License-Identifier: MIT
// The distributed tests' main: MPI for the whole run when mpirun started it (dist::World),
// and the exit code the worst of every rank's, so that a failure on any rank fails the test.
#include <gtest/gtest.h>

#ifdef VOLSIG_TEST_MPI
#include <mpi.h>
#endif

#include "volsig/dist.hpp"

int main(int argc, char** argv) {
  volsig::dist::World world(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  int failed = RUN_ALL_TESTS() != 0 ? 1 : 0;
#ifdef VOLSIG_TEST_MPI
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (initialised) {
    int any = 0;
    MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    failed = any;
  }
#endif
  return failed;
}
