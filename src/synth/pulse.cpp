// SPDX-License-Identifier: MIT
// PENDING: placeholder until implemented
#include "volsig/synth.hpp"
#include "volsig/error.hpp"
namespace volsig::synth {
double pulse_value(const Vec3&, double, std::int64_t) { throw Error("unimplemented"); }
Dataset pulse_series(const Pulse&) { throw Error("unimplemented"); }
}  // namespace volsig::synth
