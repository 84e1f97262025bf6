// SPDX-License-Identifier: MIT
// PENDING: placeholder until implemented
#include "volsig/synth.hpp"
#include "volsig/error.hpp"
namespace volsig::synth {
double marschner_lobb(const Vec3&) { throw Error("unimplemented"); }
Dataset marschner_lobb_grid(std::int64_t) { throw Error("unimplemented"); }
}  // namespace volsig::synth
