// SPDX-License-Identifier: MIT
// `volsig derive` read back by VTK's own Python bindings: ∇f is one 3-component array
// `gradient`, the active vectors of the point data (what ParaView's glyphs and stream
// tracer pick up), with no per-component arrays beside it. On a linear field every
// gradient estimator is exact at interior nodes, so its tuples must be the field's
// coefficients up to float rounding; the grid is anisotropic and rotated, so a writer that
// mixed up the interleaving or an estimator that ignored spacing or direction would fail.
#include <cmath>
#include <sstream>

#include "support/test_support.hpp"
#include "volsig/derivatives.hpp"
#include "volsig/io.hpp"

namespace volsig {
namespace {

using test::run_cli;
using test::run_python;
using test::TempDir;

constexpr Vec3 kCoefficients{0.5, -1.25, 2.0};  // f = a·x + b·y + c·z (world coordinates)

GridGeometry skewed_grid() {
  GridGeometry g;
  g.dims = {7, 6, 5};
  g.origin = {1, -2, 0.5};
  g.spacing = {0.5, 0.75, 1.5};
  g.direction = {0, -1, 0, 1, 0, 0, 0, 0, 1};  // a quarter turn about z
  return g;
}

ScalarField linear_field(const std::vector<Vec3>& points) {
  ScalarField f{.name = "linear"};
  for (const Vec3& p : points)
    f.values.push_back(static_cast<float>(kCoefficients[0] * p[0] + kCoefficients[1] * p[1] +
                                          kCoefficients[2] * p[2]));
  update_stats(f);
  return f;
}

std::vector<Vec3> node_positions(const GridGeometry& g) {
  std::vector<Vec3> out;
  for (std::int64_t k = 0; k < g.dims[2]; ++k)
    for (std::int64_t j = 0; j < g.dims[1]; ++j)
      for (std::int64_t i = 0; i < g.dims[0]; ++i) out.push_back(g.position(i, j, k));
  return out;
}

// First line: components of `gradient`, the active vectors' name, whether any
// gradient_x/y/z array is present, the array names; then one "gx gy gz |g|" per point.
const char* kReadBack = R"PY(
import sys, vtk
f = sys.argv[1]
r = vtk.vtkXMLImageDataReader() if f.endswith(".vti") else vtk.vtkXMLUnstructuredGridReader()
r.SetFileName(f); r.Update()
pd = r.GetOutput().GetPointData()
g, v, m = pd.GetArray("gradient"), pd.GetVectors(), pd.GetArray("gradmag")
names = [pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())]
print(g.GetNumberOfComponents() if g else 0, v.GetName() if v else "none",
      int(any(n.startswith("gradient_") for n in names)), ",".join(names))
for p in range(g.GetNumberOfTuples() if g else 0):
    print(*map(repr, g.GetTuple3(p)), repr(m.GetValue(p)))
)PY";

struct ReadBack {
  int components = 0;
  std::string active, names;
  bool per_component = true;
  std::vector<std::array<double, 4>> tuples;  // gx, gy, gz, |∇f|
};

ReadBack read_back(const std::string& file) {
  const auto py = run_python(kReadBack, {file});
  EXPECT_EQ(py.exit_code, 0) << py.err;
  ReadBack r;
  std::istringstream in(py.out);
  int per_component = 1;
  in >> r.components >> r.active >> per_component >> r.names;
  r.per_component = per_component != 0;
  std::array<double, 4> t{};
  while (in >> t[0] >> t[1] >> t[2] >> t[3]) r.tuples.push_back(t);
  return r;
}

// Interior nodes (grid index i, j, k with a neighbour on both sides along every axis)
// carry the exact gradient; every node's |∇f| agrees with its own tuple.
void expect_linear_gradient(const ReadBack& r, const Index3& dims, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(r.components, 3);
  EXPECT_EQ(r.active, "gradient");
  EXPECT_FALSE(r.per_component) << r.names;
  ASSERT_EQ(r.tuples.size(), static_cast<std::size_t>(dims[0] * dims[1] * dims[2])) << r.names;
  const double norm = std::hypot(kCoefficients[0], kCoefficients[1], kCoefficients[2]);
  // f reaches ~12 in float: rounding of f over the smallest spacing (0.5) stays far below this.
  constexpr double kTolerance = 1e-4;
  std::size_t interior = 0;
  for (std::int64_t k = 1; k + 1 < dims[2]; ++k)
    for (std::int64_t j = 1; j + 1 < dims[1]; ++j)
      for (std::int64_t i = 1; i + 1 < dims[0]; ++i) {
        const auto& t = r.tuples[static_cast<std::size_t>(i + dims[0] * (j + dims[1] * k))];
        for (int c = 0; c < 3; ++c)
          EXPECT_NEAR(t[static_cast<std::size_t>(c)], kCoefficients[static_cast<std::size_t>(c)], kTolerance)
              << "node " << i << "," << j << "," << k << " component " << c;
        EXPECT_NEAR(t[3], norm, kTolerance);
        ++interior;
      }
  EXPECT_EQ(interior, static_cast<std::size_t>((dims[0] - 2) * (dims[1] - 2) * (dims[2] - 2)));
  for (const auto& t : r.tuples) EXPECT_NEAR(std::hypot(t[0], t[1], t[2]), t[3], 1e-5);
}

TEST(DeriveCommand, GridGradientIsOneActiveVectorArrayInVtiAndVtu) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  const GridGeometry g = skewed_grid();
  const auto input = (dir / "linear.vti").string();
  io::write(Dataset{.geometry = g, .steps = {linear_field(node_positions(g))}, .source = {}}, input);
  for (const auto& e : deriv::gradient_registry()) {
    if (!e.for_grids) continue;
    const std::string name(e.name);
    for (const char* ext : {".vti", ".vtu"}) {
      const auto out = (dir / (name + ext)).string();
      const auto r = run_cli({"derive", input, "--gradient", name, "-o", out, "-q"});
      ASSERT_EQ(r.exit_code, 0) << r.err;
      // A grid written as .vtu keeps its nodes in grid order (5 tets per cell).
      expect_linear_gradient(read_back(out), g.dims, name + ext);
    }
  }
}

TEST(DeriveCommand, MeshGradientIsOneActiveVectorArray) {
  VOLSIG_REQUIRE_PYTHON_VTK();
  TempDir dir;
  const GridGeometry g = skewed_grid();
  const std::vector<Vec3> points = node_positions(g);
  const auto input = (dir / "linear.vtu").string();
  io::write(Dataset{.geometry = grid_to_tets(g.dims, points), .steps = {linear_field(points)}, .source = {}},
            input);
  for (const auto& e : deriv::gradient_registry()) {
    if (e.for_grids) continue;
    const std::string name(e.name);
    const auto out = (dir / (name + ".vtu")).string();
    const auto r = run_cli({"derive", input, "--gradient", name, "-o", out, "-q"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    expect_linear_gradient(read_back(out), g.dims, name);
  }
}

}  // namespace
}  // namespace volsig
