// SPDX-License-Identifier: MIT
// The MPI world of a volsig process (dist.hpp).
#include <tbb/global_control.h>

#include <algorithm>
#include <thread>

#include "diy_layer.hpp"
#include "volsig/dist.hpp"

namespace volsig::dist {

World::World(int& argc, char**& argv) {
  if (!(layer::built_with_mpi() && layer::launched_by_mpi())) return;
  layer::initialise(&argc, &argv);
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int share = std::max(1, cores / std::max(1, layer::local_size()));
  threads_ = std::make_shared<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                   static_cast<std::size_t>(share));
}

World::~World() {
  threads_.reset();
  layer::finalise();
}

bool launched_by_mpi() { return layer::launched_by_mpi(); }
bool built_with_mpi() { return layer::built_with_mpi(); }
int rank() { return layer::rank(); }
int ranks() { return layer::size(); }

}  // namespace volsig::dist
