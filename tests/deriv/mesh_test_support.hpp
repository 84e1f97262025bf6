// SPDX-License-Identifier: MIT
#pragma once
// Shared by the mesh derivative tests: random point clouds, fields over them, the blurred
// sphere mesh of METHODS.md §9 (built once per test program) and medians.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "volsig/derivatives.hpp"
#include "volsig/synth.hpp"

namespace volsig::test {

// Uniform random points in the unit cube; deterministic for a seed.
inline std::vector<Vec3> random_points(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> p(n);
  for (auto& q : p) q = {u(rng), u(rng), u(rng)};
  return p;
}

inline TetMesh points_only(std::vector<Vec3> points) {
  TetMesh m;
  m.points = std::move(points);
  return m;
}

template <class F>
std::vector<float> sample(const std::vector<Vec3>& points, F f) {
  std::vector<float> v(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) v[i] = static_cast<float>(f(points[i]));
  return v;
}

inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

inline bool all_finite(const std::vector<float>& v) {
  return std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); });
}

// The sphere of METHODS.md §9 on the boundary-refined set of 10⁵ points (Delaunay), with
// f sampled; made once, it takes a few seconds.
struct SphereCase {
  synth::BlurredSphere sphere;
  Dataset data;
  deriv::Neighbours knn32;
};
inline const SphereCase& sphere_case() {
  static const SphereCase c = [] {
    SphereCase s;
    s.data = synth::sphere_mesh(s.sphere, synth::PointDistribution::boundary, 100000, 7);
    s.knn32 = deriv::knn_neighbours(s.data.mesh().points, 32);
    return s;
  }();
  return c;
}

// Samples in the core of the transition, |t| < 2 (|r − R| < b/6), where |∇f| is at least
// e^{-4} ≈ 2 % of its peak. Towards the shell's edges (|t| → 6) |∇f| falls to e^{-36} of
// the peak, and relative errors there measure rounding, not the estimator.
inline bool in_core(const synth::BlurredSphere& s, const Vec3& p) {
  const double dx = p[0] - s.centre[0], dy = p[1] - s.centre[1], dz = p[2] - s.centre[2];
  return std::abs(std::sqrt(dx * dx + dy * dy + dz * dz) - s.radius) < s.width / 6.0;
}

}  // namespace volsig::test
