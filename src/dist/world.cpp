// SPDX-License-Identifier: MIT
// The MPI world of a volsig process (dist.hpp).
#include "diy_layer.hpp"
#include "volsig/dist.hpp"

namespace volsig::dist {

World::World(int& argc, char**& argv) {
  if (layer::built_with_mpi() && layer::launched_by_mpi()) layer::initialise(&argc, &argv);
}

World::~World() { layer::finalise(); }

bool launched_by_mpi() { return layer::launched_by_mpi(); }
bool built_with_mpi() { return layer::built_with_mpi(); }
int rank() { return layer::rank(); }
int ranks() { return layer::size(); }

}  // namespace volsig::dist
