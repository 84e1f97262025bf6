// SPDX-License-Identifier: MIT
// Sample sets of the blurred-sphere study (METHODS.md §9) and the sphere sampled on them.
//
// The *shell* is |r − R| < b/2 (the whole transition). Distributions:
//   regular     — the m³ node lattice spanning [0,1]³, m = round(∛count) (46³ = 97,336
//                 for 10⁵); it contains the box corners already, so none are added;
//   homogeneous — round(0.02·count) points uniform in the shell (∩ box), the rest uniform
//                 in the box outside the shell, then the 8 corners;
//   boundary    — round(0.80·count) uniform in the shell, the rest outside, then corners;
//   random      — count points uniform in the box, then the corners.
// Uniform-in-region points come from rejection sampling; the in-shell points first, then
// the outside points, then the corners. Generation is sequential from one
// std::mt19937_64 and a fixed bits → double mapping, so a seed gives the same points on
// every platform (std::uniform_real_distribution's output is implementation-defined).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "volsig/error.hpp"
#include "volsig/synth.hpp"

namespace volsig::synth {

namespace {

// Top 53 bits of the 64-bit output → a double in [0, 1) with all values equally likely.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double radial_offset(const BlurredSphere& s, const Vec3& p) {
  const double dx = p[0] - s.centre[0], dy = p[1] - s.centre[1], dz = p[2] - s.centre[2];
  return std::abs(std::sqrt(dx * dx + dy * dy + dz * dz) - s.radius);
}

bool in_shell(const BlurredSphere& s, const Vec3& p) { return radial_offset(s, p) < 0.5 * s.width; }

struct Box {
  Vec3 lo{0, 0, 0}, hi{1, 1, 1};
};

Vec3 uniform_in(const Box& b, std::mt19937_64& rng) {
  Vec3 p;
  for (int a = 0; a < 3; ++a) p[a] = b.lo[a] + (b.hi[a] - b.lo[a]) * uniform01(rng);
  return p;
}

// Rejection sampling of `count` points uniform in {p ∈ box : in_shell(p) == inside}.
// Inside points are drawn from the shell's bounding cube clipped to the unit box (the
// accepted points stay uniform on shell ∩ box, with a far better acceptance rate).
void sample_region(const BlurredSphere& s, bool inside, std::size_t count, std::mt19937_64& rng,
                   std::vector<Vec3>& out) {
  Box box;
  if (inside) {
    const double reach = s.radius + 0.5 * s.width;
    for (int a = 0; a < 3; ++a) {
      box.lo[a] = std::clamp(s.centre[a] - reach, 0.0, 1.0);
      box.hi[a] = std::clamp(s.centre[a] + reach, 0.0, 1.0);
    }
  }
  // A region of (near) zero volume would loop forever: give up after a long run of
  // consecutive rejections. 10⁶ misses in a row needs the region to cover ≲ 10⁻⁵ of the
  // sampling box (at 10⁻⁴ the chance is e^{−100} per point); the study's regions cover
  // more than 10 % of theirs.
  constexpr std::size_t kMaxMisses = 1'000'000;
  for (std::size_t n = 0; n < count; ++n) {
    std::size_t misses = 0;
    for (;;) {
      const Vec3 p = uniform_in(box, rng);
      if (in_shell(s, p) == inside) {
        out.push_back(p);
        break;
      }
      if (++misses == kMaxMisses)
        throw Error("", "distribution",
                    std::string("sphere_points: the region ") + (inside ? "inside" : "outside") +
                        " the shell |r − R| < b/2 has (almost) no volume in the unit box");
    }
  }
}

void add_corners(std::vector<Vec3>& out) {
  for (int c = 0; c < 8; ++c)
    out.push_back({(c & 1) ? 1.0 : 0.0, (c & 2) ? 1.0 : 0.0, (c & 4) ? 1.0 : 0.0});
}

std::size_t share(std::size_t count, double fraction) {
  return static_cast<std::size_t>(std::llround(fraction * static_cast<double>(count)));
}

}  // namespace

const char* distribution_name(PointDistribution d) {
  switch (d) {
    case PointDistribution::regular:
      return "regular";
    case PointDistribution::homogeneous:
      return "homogeneous";
    case PointDistribution::boundary:
      return "boundary";
    case PointDistribution::random:
      return "random";
  }
  return "unknown";
}

std::vector<Vec3> sphere_points(const BlurredSphere& sphere, PointDistribution d, std::size_t count,
                                std::uint64_t seed) {
  if (!(std::isfinite(sphere.radius) && sphere.radius > 0.0 && std::isfinite(sphere.width) &&
        sphere.width > 0.0))
    throw Error("", "sphere", "sphere_points: expected a positive radius and width");
  std::vector<Vec3> out;
  if (d == PointDistribution::regular) {
    // At least 2 per axis: the lattice's hull must be the box, like every other set's.
    const auto m = std::max<std::int64_t>(2, std::llround(std::cbrt(static_cast<double>(count))));
    out.reserve(static_cast<std::size_t>(m * m * m));
    const double h = 1.0 / static_cast<double>(m - 1);
    // i·h can miss 1.0 by an ulp; the last index is pinned to 1 so the corners are exact.
    auto coord = [&](std::int64_t i) { return i == m - 1 ? 1.0 : static_cast<double>(i) * h; };
    for (std::int64_t k = 0; k < m; ++k)
      for (std::int64_t j = 0; j < m; ++j)
        for (std::int64_t i = 0; i < m; ++i) out.push_back({coord(i), coord(j), coord(k)});
    return out;
  }

  std::mt19937_64 rng(seed);
  out.reserve(count + 8);
  switch (d) {
    case PointDistribution::homogeneous: {
      const std::size_t in = share(count, 0.02);
      sample_region(sphere, true, in, rng, out);
      sample_region(sphere, false, count - in, rng, out);
      break;
    }
    case PointDistribution::boundary: {
      const std::size_t in = share(count, 0.80);
      sample_region(sphere, true, in, rng, out);
      sample_region(sphere, false, count - in, rng, out);
      break;
    }
    case PointDistribution::random:
      for (std::size_t n = 0; n < count; ++n) out.push_back(uniform_in(Box{}, rng));
      break;
    case PointDistribution::regular:
      break;  // handled above
  }
  add_corners(out);
  return out;
}

Dataset sphere_mesh(const BlurredSphere& sphere, PointDistribution d, std::size_t count,
                    std::uint64_t seed) {
  TetMesh mesh;
  mesh.points = sphere_points(sphere, d, count, seed);
  {
    TetMesh tets = delaunay(mesh.points);
    mesh.tets = std::move(tets.tets);
  }
  ScalarField field;
  field.name = "sphere";
  field.original_type = ScalarType::f32;
  field.values.reserve(mesh.points.size());
  for (const Vec3& p : mesh.points) field.values.push_back(static_cast<float>(sphere.value(p)));
  update_stats(field);

  Dataset out;
  out.geometry = std::move(mesh);
  out.steps.push_back(std::move(field));
  out.source = std::string("synthetic blurred sphere (R=") + std::to_string(sphere.radius) +
               ", b=" + std::to_string(sphere.width) + ", " + distribution_name(d) +
               " points, count " + std::to_string(count) + ", seed " + std::to_string(seed) + ")";
  return out;
}

}  // namespace volsig::synth
