// SPDX-License-Identifier: MIT
#pragma once
// Synthetic data (METHODS.md §9): the blurred sphere with its analytic derivatives, its
// sample sets, the Marschner–Lobb test signal and a time-varying pulse. All deterministic
// for a given seed.
#include <cstdint>
#include <string>
#include <vector>

#include "volsig/dataset.hpp"

namespace volsig::synth {

// f = (1 + erf(t)) / 2 with t = 12 (r − R) / b, r = |p − c| (METHODS.md §9).
struct BlurredSphere {
  Vec3 centre{0.5, 0.5, 0.5};
  double radius = 1.0 / 3.0;
  double width = 0.09375;  // boundary width b

  double value(const Vec3& p) const;
  Vec3 gradient(const Vec3& p) const;           // analytic ∇f (radial)
  double gradient_magnitude(const Vec3& p) const;
  double second_derivative(const Vec3& p) const;  // f'' along ∇f = d²f/dr²
  // The analytic arc f ↦ f'(f) of the value × |∇f| histogram (METHODS.md §9).
  double gradient_magnitude_at_value(double f) const;
};

// Samples f on an n³ grid spanning [0,1]³ (spacing 1/(n−1)).
Dataset sphere_grid(const BlurredSphere& sphere, std::int64_t n);

enum class PointDistribution { regular, homogeneous, boundary, random };
const char* distribution_name(PointDistribution d);

// Point sets of METHODS.md §9, plus the 8 box corners. `regular` uses the nearest cube
// lattice to `count` (46³ for 10⁵); the others have exactly `count` + 8 points.
std::vector<Vec3> sphere_points(const BlurredSphere& sphere, PointDistribution d,
                                std::size_t count, std::uint64_t seed);

// Delaunay tetrahedralisation (CGAL) of a point set; duplicate points are merged by CGAL,
// so the mesh keeps every input point index and tets only reference unique ones.
TetMesh delaunay(const std::vector<Vec3>& points);

// The sphere sampled on a point set, tetrahedralised.
Dataset sphere_mesh(const BlurredSphere& sphere, PointDistribution d, std::size_t count,
                    std::uint64_t seed);

// Analytic arrays over the samples of a dataset: "f_analytic", "gradient_x/y/z_analytic",
// "gradmag_analytic", "d2_analytic".
std::vector<ScalarField> sphere_analytic_arrays(const BlurredSphere& sphere,
                                                const Dataset& data);

// Marschner & Lobb (1994) test signal on [-1,1]³, f_M = 6, α = 0.25, sampled on n³.
double marschner_lobb(const Vec3& p);
Dataset marschner_lobb_grid(std::int64_t n);

// Time-varying field on [0,1]³: a blurred sphere whose radius and boundary width change
// with t, plus a small region whose value oscillates. `steps` time steps, t = 0..steps−1.
struct Pulse {
  std::int64_t grid = 64;
  std::int64_t steps = 16;
};
double pulse_value(const Vec3& p, double t, std::int64_t steps);
Dataset pulse_series(const Pulse& pulse);

// Nested shells (docs/ARCS.md): concentric boundaries about `centre`, the value
// values[0] inside radii[0], values[i] between radii[i−1] and radii[i], values.back()
// outside; boundary i has the profile's width widths[i] (world units). With x = r − radii[i]
// and P the profile's step from 0 to 1, f = values[0] + Σᵢ (values[i+1] − values[i]) P(x):
// - blurred_step: P = (1 + erf(x/(w√2)))/2 (σ = w);
// - ramp: P = clamp(x/w + ½, 0, 1) (a linear transition of width w);
// - one_sided: P = 1 − e^{−x/w} for x ≥ 0, else 0 (sharp at the radius, then relaxing).
enum class ShellProfile { blurred_step, ramp, one_sided };
const char* shell_profile_name(ShellProfile p);
struct NestedShells {
  Vec3 centre{0.5, 0.5, 0.5};
  std::vector<double> radii{0.14, 0.26, 0.38};
  std::vector<double> values{0.0, 0.35, 0.6, 1.0};
  std::vector<double> widths{0.016, 0.020, 0.024};
  ShellProfile profile = ShellProfile::blurred_step;

  double value(const Vec3& p) const;
  double gradient_magnitude(const Vec3& p) const;  // analytic |∇f| (radial)
};
// Throws volsig::Error naming the field unless the sizes agree (n radii, n widths, n + 1
// values), the radii rise and are positive and the widths are positive.
void check_shells(const NestedShells& s);
Dataset shells_grid(const NestedShells& shells, std::int64_t n);
// A Delaunay mesh of `count` points, 80 % of them within 3 widths of a shell's radius (as
// many for each boundary, uniform in its shell) and 20 % uniform in the box, plus its 8
// corners.
Dataset shells_mesh(const NestedShells& shells, std::size_t count, std::uint64_t seed);

}  // namespace volsig::synth
