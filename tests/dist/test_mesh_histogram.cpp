// SPDX-License-Identifier: MIT
// The distributed mesh histogram against the single-process one (stats::compute_histogram
// on the whole mesh), bit for bit: the counts, ranges, degenerate and widened totals, for
// every k-NN gradient estimator, f'' by the Hessian path, every range kind and the outlier
// filter; on a Delaunay mesh of the sphere, on a mesh of stretched cells whose k-NN fits
// are ill-conditioned (the 1-ring and 2-ring fits read ghost cells) and on a mesh with
// coincident points. CTest runs this file as one process (one block) and under mpirun with
// 1, 2, 3, 4 and 8 ranks, with as many blocks as ranks (rounded up to a power of two) and
// more; and with the ghosts left out (VOLSIG_TEST_GHOST_LAYERS=0: no ghost points; 1: no
// ghost cells), where the comparison must fail.
#include <cmath>
#include <cstdlib>

#include "support/histogram_checks.hpp"
#include "support/test_support.hpp"
#include "volsig/dist.hpp"
#include "volsig/error.hpp"
#include "volsig/geometry.hpp"
#include "volsig/statistics.hpp"
#include "volsig/synth.hpp"

namespace volsig::test {
namespace {

std::shared_ptr<const Dataset> sphere_mesh() {
  const synth::BlurredSphere sphere{.centre = {0.5, 0.5, 0.5}, .radius = 0.3, .width = 0.15};
  return std::make_shared<const Dataset>(synth::sphere_mesh(sphere, synth::PointDistribution::random, 2500, 7));
}

// 9 × 8 × 40 nodes, 100 times closer in z than in x and y, as tets: a point's 32 nearest
// neighbours lie in its own column, so its k-NN fit is degenerate and widens to its 1-ring
// or 2-ring, which reach across the columns.
std::shared_ptr<const Dataset> stretched_mesh() {
  GridGeometry g;
  g.dims = {9, 8, 40};
  g.spacing = {1.0, 1.0, 0.01};
  Dataset d;
  d.source = "stretched";
  d.geometry = grid_to_tets(g);
  ScalarField f;
  f.name = "f";
  for (const Vec3& p : d.mesh().points)
    f.values.push_back(static_cast<float>(std::sin(0.4 * p[0]) + 0.3 * p[1] + 200 * p[2] * p[2]));
  update_stats(f);
  d.steps.push_back(std::move(f));
  return std::make_shared<const Dataset>(std::move(d));
}

// The sphere mesh with every 7th point repeated at the end (no tet uses the copies),
// each copy with a value of its own.
std::shared_ptr<const Dataset> with_twins() {
  Dataset d = *sphere_mesh();
  TetMesh m = d.mesh();
  ScalarField& f = d.steps[0];
  std::vector<float> values = f.values.to_vector();
  const std::size_t n = m.points.size();
  for (std::size_t i = 0; i < n; i += 7) {
    m.points.push_back(m.points[i]);
    values.push_back(values[i] + 0.01f);
  }
  d.geometry = std::move(m);
  f.values = std::move(values);
  update_stats(f);
  return std::make_shared<const Dataset>(std::move(d));
}

std::vector<std::pair<std::string, stats::HistogramRequest>> requests() {
  std::vector<std::pair<std::string, stats::HistogramRequest>> out;
  const auto add = [&](std::string name, auto&& edit) {
    stats::HistogramRequest r;
    r.bins_x = 41;
    r.bins_y = 23;
    edit(r);
    out.emplace_back(std::move(name), r);
  };
  add("value x gradmag, knn-wls", [](auto&) {});
  add("knn-ls", [](auto& r) { r.estimator.gradient = deriv::Gradient::knn_ls; });
  add("knn-wls-dc, k = 12", [](auto& r) {
    r.estimator.gradient = deriv::Gradient::knn_wls_dc;
    r.estimator.k = 12;
  });
  add("value x d2 (hessian)", [](auto& r) { r.y = Quantity::d2; });
  add("histogram volume", [](auto& r) {
    r.z = Quantity::d2;
    r.bins_z = 9;
  });
  add("exact gradmag range", [](auto& r) { r.range_y.kind = hist::RangeSpec::Kind::exact; });
  add("percentile gradmag", [](auto& r) { r.range_y = {.kind = hist::RangeSpec::Kind::percentile, .a = 3, .b = 97}; });
  add("outlier filter", [](auto& r) { r.estimator.outlier_sigmas = 2.0; });
  return out;
}

void expect_serial_counts(const std::shared_ptr<const Dataset>& mesh, bool widens) {
  const dist::MeshSource source = dist::mesh_source(mesh);
  const int ranks = dist::ranks();
  for (const auto& [name, request] : requests()) {
    SCOPED_TRACE(name);
    const stats::HistogramResult serial = stats::compute_histogram(*mesh, request);
    if (widens) {
      EXPECT_GT(serial.widened, 0u) << "the mesh must have fits that widen to their rings";
    }
    for (const int blocks : {ranks, 2 * ranks + 1}) {
      dist::Options o;
      o.blocks = blocks;
      if (const char* g = std::getenv("VOLSIG_TEST_GHOST_LAYERS")) o.ghost_layers = std::atoi(g);
      dist::Report report;
      const stats::HistogramResult got = dist::histogram(source, request, o, &report);
      EXPECT_EQ(got.degenerate, serial.degenerate) << "distributed mesh fits differ from the serial ones";
      EXPECT_EQ(got.widened, serial.widened) << "distributed mesh fits differ from the serial ones";
      EXPECT_EQ(got.outliers, serial.outliers);
      EXPECT_EQ(got.gradient, serial.gradient);
      if (dist::launched_by_mpi()) {
        EXPECT_GE(report.blocks, blocks);
        if (report.blocks > 1) {
          EXPECT_GT(report.ghost_points, 0u) << "blocks of a mesh need ghosts";
        }
      }
      if (dist::rank() != 0) continue;
      EXPECT_EQ(histogram_difference(got.histogram, serial.histogram), "")
          << "distributed mesh counts differ from the serial ones (" << ranks << " ranks, " << report.blocks
          << " blocks)";
    }
  }
}

TEST(DistributedMeshHistogram, TheSphereMeshGivesTheSerialCounts) { expect_serial_counts(sphere_mesh(), false); }

TEST(DistributedMeshHistogram, StretchedCellsWidenAsInOneProcess) { expect_serial_counts(stretched_mesh(), true); }

TEST(DistributedMeshHistogram, CoincidentPointsGiveTheSerialCounts) { expect_serial_counts(with_twins(), false); }

TEST(DistributedMeshHistogram, WhatItDoesNotDoIsRefusedOnEveryRank) {
  const dist::MeshSource source = dist::mesh_source(sphere_mesh());
  stats::HistogramRequest smoothed;
  smoothed.estimator.smooth_levels = 1;
  stats::HistogramRequest ring;
  ring.estimator.neighbourhood = deriv::NeighbourhoodKind::ring1;
  for (const auto& [field, r] : {std::pair{"estimator/smooth_levels", smoothed}, std::pair{"estimator/neighbourhood", ring}}) {
    try {
      dist::histogram(source, r);
      ADD_FAILURE() << field << " must be refused";
    } catch (const Error& e) {
      EXPECT_EQ(e.field(), field);
    }
  }
}

}  // namespace
}  // namespace volsig::test
