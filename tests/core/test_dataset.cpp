// SPDX-License-Identifier: MIT
#include <cmath>

#include "support/test_support.hpp"
#include "volsig/dataset.hpp"
#include "volsig/error.hpp"
#include "volsig/summary.hpp"

namespace volsig {
namespace {

Dataset small_grid() {
  Dataset d;
  GridGeometry g;
  g.dims = {4, 3, 2};
  g.spacing = {1, 2, 5};
  d.geometry = g;
  ScalarField f;
  f.name = "f";
  f.values.resize(24);
  for (std::size_t i = 0; i < 24; ++i) f.values.own()[i] = float(i);
  update_stats(f);
  d.steps.push_back(f);
  d.source = "grid.test";
  return d;
}

std::string message_of(const Dataset& d) {
  try {
    d.validate();
  } catch (const Error& e) {
    return e.what();
  }
  return {};
}

TEST(Dataset, ValidateNamesTheProblem) {
  Dataset d = small_grid();
  EXPECT_EQ(message_of(d), "");
  d.grid().spacing[1] = 0;
  EXPECT_NE(message_of(d).find("grid.test: spacing: expected a positive spacing"), std::string::npos);
  d = small_grid();
  d.steps[0].values.own().pop_back();
  EXPECT_EQ(message_of(d), "grid.test: f: expected 24 values, got 23");
  d.steps.clear();
  EXPECT_NE(message_of(d).find("expected at least one scalar array"), std::string::npos);

  Dataset m;
  TetMesh mesh;
  mesh.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh.tets = {{0, 1, 2, 7}};
  m.geometry = mesh;
  m.steps.push_back(ScalarField{.name = "p", .values = {1, 2, 3, 4}});
  m.source = "mesh.test";
  EXPECT_EQ(message_of(m),
            "mesh.test: cells: tetrahedron 0 indexes point 7, but there are only 4 points");
}

TEST(Summary, GridEdgesComeFromTheSpacing) {
  // 4×3×2 nodes: x edges 3·3·2 = 18 of length 1, y edges 4·2·2 = 16 of length 2,
  // z edges 4·3·1 = 12 of length 5.
  const DatasetSummary s = summarize(small_grid());
  EXPECT_EQ(s.edges.edges, 46u);
  EXPECT_DOUBLE_EQ(s.edges.mean, (18 * 1 + 16 * 2 + 12 * 5) / 46.0);
  EXPECT_DOUBLE_EQ(s.edges.max, 5);
  EXPECT_EQ(s.cells, 3u * 2 * 1);
  EXPECT_EQ(s.points, 24u);
  EXPECT_DOUBLE_EQ(s.bounds[3], 4);
  EXPECT_DOUBLE_EQ(s.bounds[5], 5);
}

TEST(Summary, SeriesRangeSpansEveryStep) {
  Dataset d = small_grid();
  ScalarField second = d.steps[0];
  for (float& v : second.values.own()) v = v * 2 - 10;
  second.values.own()[3] = std::nanf("");
  second.time = 1;
  update_stats(second);
  d.steps.push_back(second);
  const DatasetSummary s = summarize(d);
  EXPECT_EQ(s.time_steps, 2u);
  EXPECT_DOUBLE_EQ(s.range.min, -10);
  EXPECT_DOUBLE_EQ(s.range.max, 36);
  EXPECT_EQ(s.range.nonfinite, 1u);
  EXPECT_EQ(s.range.finite, 47u);
  EXPECT_EQ(s.times, (std::vector<double>{0, 1}));
}

}  // namespace
}  // namespace volsig
