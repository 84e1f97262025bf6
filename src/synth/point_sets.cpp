// SPDX-License-Identifier: MIT
// PENDING: placeholder until implemented
#include "volsig/synth.hpp"
#include "volsig/error.hpp"
namespace volsig::synth {
const char* distribution_name(PointDistribution) { throw Error("unimplemented"); }
std::vector<Vec3> sphere_points(const BlurredSphere&, PointDistribution, std::size_t, std::uint64_t) { throw Error("unimplemented"); }
Dataset sphere_mesh(const BlurredSphere&, PointDistribution, std::size_t, std::uint64_t) { throw Error("unimplemented"); }
}  // namespace volsig::synth
