// SPDX-License-Identifier: MIT
#pragma once
// Small datasets for the session's tests: the blurred sphere on a grid and on a Delaunay
// mesh, a linear ramp, and the pulse series.
#include "volsig/session.hpp"
#include "volsig/synth.hpp"

namespace volsig::test {

inline Dataset small_sphere_grid(std::int64_t n = 24) { return synth::sphere_grid({}, n); }
inline Dataset small_sphere_mesh(std::size_t points = 3000) {
  return synth::sphere_mesh({}, synth::PointDistribution::random, points, 7);
}
inline Dataset small_series() { return synth::pulse_series({.grid = 16, .steps = 4}); }

// A one-widget-free 1D document: opacity 0 below `threshold`, `alpha` from it on (a step),
// colour white, over the value axis [0, 1].
inline tf::Document step_document(double threshold = 0.5, float alpha = 1.0f) {
  tf::Space space{.id = "value", .axes = {{.quantity = Quantity::value, .min = 0, .max = 1, .bins = 256}}};
  tf::Document doc = tf::new_document(space);
  auto& curve = std::get<tf::Curve1D>(doc.tfs[0].body);
  curve.colour = {{0, 1, 1, 1}, {1, 1, 1, 1}};
  curve.opacity = {{0, 0}, {threshold, 0}, {threshold, alpha}, {1, alpha}};
  return doc;
}

}  // namespace volsig::test
