// SPDX-License-Identifier: MIT
#pragma once
// Small tetrahedral meshes and tables for the mesh ray caster's tests: cubes of tets
// (grid_to_tets, conforming), meshes merged from pieces, constant and ramp tables.
#include <cstdint>
#include <vector>

#include "volsig/geometry.hpp"
#include "volsig/render.hpp"
#include "volsig/tf.hpp"

namespace volsig::test {

// The n³-node cube [lo, hi]³ as 5 (n − 1)³ tets, moved by `offset`.
inline TetMesh cube_tets(std::int64_t n, double lo = 0, double hi = 1, Vec3 offset = {0, 0, 0}) {
  TetMesh m = grid_to_tets(cube_grid(n, lo, hi));
  for (Vec3& p : m.points)
    for (int a = 0; a < 3; ++a) p[static_cast<std::size_t>(a)] += offset[static_cast<std::size_t>(a)];
  return m;
}

// b's points and tets appended to a (no points shared: a disconnected mesh).
inline TetMesh merged(TetMesh a, const TetMesh& b) {
  const auto base = static_cast<std::uint32_t>(a.points.size());
  a.points.insert(a.points.end(), b.points.begin(), b.points.end());
  for (Tet t : b.tets) {
    for (auto& v : t) v += base;
    a.tets.push_back(t);
  }
  return a;
}

template <class F>
std::vector<float> sampled(const TetMesh& m, F f) {
  std::vector<float> v;
  v.reserve(m.points.size());
  for (const Vec3& p : m.points) v.push_back(static_cast<float>(f(p)));
  return v;
}

// A 1D table over value ∈ [min, max] with the given entries.
inline tf::Table table_1d(std::vector<tf::Rgba> entries, double min = 0, double max = 1) {
  tf::Table t = tf::make_table({tf::SpaceAxis{tf::Quantity::value, min, max, static_cast<int>(entries.size())}});
  t.rgba = std::move(entries);
  return t;
}

// Orthographic view with shading off and no early termination: what closed forms need.
inline render::RenderOptions plain_options(double azimuth, double elevation, int size) {
  render::RenderOptions o;
  o.camera.azimuth = azimuth;
  o.camera.elevation = elevation;
  o.camera.orthographic = true;
  o.camera.width = o.camera.height = size;
  o.lighting.enabled = false;
  o.termination = 2;
  o.threads = 2;
  return o;
}

}  // namespace volsig::test
