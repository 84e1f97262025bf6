// SPDX-License-Identifier: MIT
// The measures of a simplification (docs/SIMPLIFY.md "Measures"), for ours and a peer's.
#include <vector>

#include "volsig/error.hpp"
#include "volsig/simplify.hpp"

namespace volsig::simplify {

namespace {

// Samples in a tet: points no tet holds carry no value of the field.
std::vector<std::uint8_t> unused_points(const TetMesh& mesh) {
  std::vector<std::uint8_t> unused(mesh.points.size(), 1);
  for (const Tet& t : mesh.tets)
    for (std::uint32_t v : t) unused[v] = 0;
  return unused;
}

std::size_t in_zone(const FeatureZone& zone, std::span<const float> f, const std::vector<float>& g,
                    const std::vector<std::uint8_t>& unused) {
  if (zone.empty()) return 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < f.size(); ++i)
    if (!unused[i] && zone.contains(f[i], g[i])) ++n;
  return n;
}

}  // namespace

MeshComparison compare_meshes(const TetMesh& original, std::span<const float> original_values,
                              const TetMesh& simplified, std::span<const float> simplified_values,
                              const FeatureZone& zone, deriv::Gradient gradient) {
  if (original_values.size() != original.points.size() || simplified_values.size() != simplified.points.size())
    throw Error("", "values", "one value per mesh point expected");
  if (original.tets.empty() || simplified.tets.empty()) throw Error("", "mesh", "has no tets");
  const std::vector<float> g0 = ring_gradient_magnitude(original, original_values, gradient);
  const std::vector<float> g1 = ring_gradient_magnitude(simplified, simplified_values, gradient);
  const auto unused0 = unused_points(original), unused1 = unused_points(simplified);
  MeshComparison c;
  const std::vector<hist::Axis> axes = {
      hist::make_axis(Quantity::value, kReportBins, {}, original_values, unused0),
      hist::make_gradient_axis(kReportBins, {}, g0, unused0)};
  c.before = hist::histogram(axes, {original_values, g0}, unused0);
  c.after = hist::histogram(axes, {simplified_values, g1}, unused1);
  c.l1 = histogram_l1(c.before, c.after);
  c.emd = histogram_emd(c.before, c.after, kEmdBins);
  c.feature_samples_before = in_zone(zone, original_values, g0, unused0);
  c.feature_samples_after = in_zone(zone, simplified_values, g1, unused1);
  std::vector<Vec3> points;
  std::vector<float> exact;
  for (std::size_t i = 0; i < original.points.size(); ++i)
    if (!unused0[i]) points.push_back(original.points[i]), exact.push_back(original_values[i]);
  c.at_original_points = interpolation_error(simplified, simplified_values, points, exact);
  return c;
}

}  // namespace volsig::simplify
