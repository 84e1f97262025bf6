// SPDX-License-Identifier: MIT
// PENDING: placeholder until implemented
#include "volsig/synth.hpp"
#include "volsig/error.hpp"
namespace volsig::synth {
double BlurredSphere::value(const Vec3&) const { throw Error("unimplemented"); }
Vec3 BlurredSphere::gradient(const Vec3&) const { throw Error("unimplemented"); }
double BlurredSphere::gradient_magnitude(const Vec3&) const { throw Error("unimplemented"); }
double BlurredSphere::second_derivative(const Vec3&) const { throw Error("unimplemented"); }
double BlurredSphere::gradient_magnitude_at_value(double) const { throw Error("unimplemented"); }
Dataset sphere_grid(const BlurredSphere&, std::int64_t) { throw Error("unimplemented"); }
std::vector<ScalarField> sphere_analytic_arrays(const BlurredSphere&, const Dataset&) { throw Error("unimplemented"); }
}  // namespace volsig::synth
