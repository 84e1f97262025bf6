// SPDX-License-Identifier: MIT
// Nested shells: several boundaries of chosen values, widths and profile in one volume,
// the known answer for arc detection (docs/ARCS.md).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include "volsig/error.hpp"
#include "volsig/geometry.hpp"
#include "volsig/synth.hpp"

namespace volsig::synth {

namespace {

double radius_of(const Vec3& p, const Vec3& c) {
  const double dx = p[0] - c[0], dy = p[1] - c[1], dz = p[2] - c[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// The profile's step P(x) and its derivative P'(x) for width w.
std::pair<double, double> step(ShellProfile profile, double x, double w) {
  switch (profile) {
    case ShellProfile::blurred_step: {
      const double s = x / (w * std::numbers::sqrt2);
      return {0.5 * std::erfc(-s), std::exp(-s * s) / (w * std::sqrt(2.0 * std::numbers::pi))};
    }
    case ShellProfile::ramp: {
      const double t = x / w + 0.5;
      if (t <= 0) return {0.0, 0.0};
      if (t >= 1) return {1.0, 0.0};
      return {t, 1.0 / w};
    }
    case ShellProfile::one_sided: {
      if (x < 0) return {0.0, 0.0};
      const double e = std::exp(-x / w);
      return {1.0 - e, e / w};
    }
  }
  return {0.0, 0.0};
}

std::string describe(const NestedShells& s) {
  // A stream: GCC 12 warns (-Wrestrict, falsely) on chains of string + to_string here.
  std::ostringstream out;
  out << "synthetic nested shells (" << shell_profile_name(s.profile) << ", values";
  for (double v : s.values) out << ' ' << v;
  out << ", radii";
  for (double r : s.radii) out << ' ' << r;
  out << ", widths";
  for (double w : s.widths) out << ' ' << w;
  out << ')';
  return out.str();
}

}  // namespace

const char* shell_profile_name(ShellProfile p) {
  switch (p) {
    case ShellProfile::blurred_step: return "blurred_step";
    case ShellProfile::ramp: return "ramp";
    case ShellProfile::one_sided: return "one_sided";
  }
  return "blurred_step";
}

void check_shells(const NestedShells& s) {
  if (s.radii.empty() || s.radii.size() > 64) throw Error("", "radii", "expected 1 to 64 radii");
  if (s.widths.size() != s.radii.size())
    throw Error("", "widths", "expected one width per radius (" + std::to_string(s.radii.size()) + ")");
  if (s.values.size() != s.radii.size() + 1)
    throw Error("", "values", "expected one value more than radii (" + std::to_string(s.radii.size() + 1) + ")");
  for (std::size_t i = 0; i < s.radii.size(); ++i) {
    if (!(s.radii[i] > 0) || (i > 0 && !(s.radii[i] > s.radii[i - 1])))
      throw Error("", "radii", "expected positive radii that rise");
    if (!(s.widths[i] > 0) || !std::isfinite(s.widths[i])) throw Error("", "widths", "expected positive widths");
  }
  for (double v : s.values)
    if (!std::isfinite(v)) throw Error("", "values", "expected finite values");
}

double NestedShells::value(const Vec3& p) const {
  const double r = radius_of(p, centre);
  double f = values[0];
  for (std::size_t i = 0; i < radii.size(); ++i)
    f += (values[i + 1] - values[i]) * step(profile, r - radii[i], widths[i]).first;
  return f;
}

double NestedShells::gradient_magnitude(const Vec3& p) const {
  const double r = radius_of(p, centre);
  double g = 0;
  for (std::size_t i = 0; i < radii.size(); ++i)
    g += (values[i + 1] - values[i]) * step(profile, r - radii[i], widths[i]).second;
  return std::abs(g);
}

Dataset shells_grid(const NestedShells& shells, std::int64_t n) {
  check_shells(shells);
  if (n < 2) throw Error("", "n", "expected a grid size ≥ 2, got " + std::to_string(n));
  const GridGeometry g = cube_grid(n);
  Dataset d;
  d.geometry = g;
  d.source = describe(shells) + " on a grid of " + std::to_string(n) + "^3";
  ScalarField field;
  field.name = "shells";
  field.original_type = ScalarType::f32;
  field.values.resize(g.node_count());
  float* out = field.values.own().data();
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, g.dims[1] * g.dims[2]),
                    [&](const tbb::blocked_range<std::int64_t>& rows) {
                      for (std::int64_t row = rows.begin(); row != rows.end(); ++row) {
                        const std::int64_t j = row % g.dims[1], k = row / g.dims[1];
                        for (std::int64_t i = 0; i < g.dims[0]; ++i)
                          out[g.index(i, j, k)] = static_cast<float>(shells.value(g.position(i, j, k)));
                      }
                    });
  update_stats(field);
  d.steps.push_back(std::move(field));
  return d;
}

Dataset shells_mesh(const NestedShells& shells, std::size_t count, std::uint64_t seed) {
  check_shells(shells);
  if (count < 4) throw Error("", "count", "expected at least 4 points");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  TetMesh mesh;
  mesh.points.reserve(count + 8);
  const std::size_t in_shells = count * 4 / 5;
  // As many points for each boundary, uniform in its spherical shell [r − 3w, r + 3w]: an
  // inner boundary, of a small shell, is sampled as well as an outer one (its points lie
  // closer together).
  std::uniform_int_distribution<std::size_t> which(0, shells.radii.size() - 1);
  while (mesh.points.size() < in_shells) {
    const std::size_t i = which(rng);
    const double lo = std::max(0.0, shells.radii[i] - 3 * shells.widths[i]), hi = shells.radii[i] + 3 * shells.widths[i];
    const double r = std::cbrt(lo * lo * lo + unit(rng) * (hi * hi * hi - lo * lo * lo));
    const double z = 2 * unit(rng) - 1, phi = 2 * std::numbers::pi * unit(rng), s = std::sqrt(1 - z * z);
    const Vec3 p{shells.centre[0] + r * s * std::cos(phi), shells.centre[1] + r * s * std::sin(phi),
                 shells.centre[2] + r * z};
    if (p[0] < 0 || p[0] > 1 || p[1] < 0 || p[1] > 1 || p[2] < 0 || p[2] > 1) continue;
    mesh.points.push_back(p);
  }
  while (mesh.points.size() < count) mesh.points.push_back({unit(rng), unit(rng), unit(rng)});
  for (int c = 0; c < 8; ++c) mesh.points.push_back({double(c & 1), double((c >> 1) & 1), double((c >> 2) & 1)});
  mesh.tets = delaunay(mesh.points).tets;
  ScalarField field;
  field.name = "shells";
  field.original_type = ScalarType::f32;
  field.values.reserve(mesh.points.size());
  for (const Vec3& p : mesh.points) field.values.push_back(static_cast<float>(shells.value(p)));
  update_stats(field);
  Dataset out;
  out.geometry = std::move(mesh);
  out.steps.push_back(std::move(field));
  out.source = describe(shells) + ", " + std::to_string(count) + " points, seed " + std::to_string(seed);
  return out;
}

}  // namespace volsig::synth
