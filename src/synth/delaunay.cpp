// SPDX-License-Identifier: MIT
// PENDING: placeholder until implemented
#include "volsig/synth.hpp"
#include "volsig/error.hpp"
namespace volsig::synth {
TetMesh delaunay(const std::vector<Vec3>&) { throw Error("unimplemented"); }
}  // namespace volsig::synth
