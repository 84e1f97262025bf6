// SPDX-License-Identifier: MIT
// Where the ranks get their boxes of a grid (dist.hpp): files by offset, or read whole
// once per rank where the format leaves no choice, and the synthetic sphere made box by box.
#include <tbb/parallel_for.h>

#include <memory>
#include <mutex>

#include "volsig/dist.hpp"
#include "volsig/error.hpp"

namespace volsig::dist {

namespace {

// Copies the box [lo, hi) of a whole grid's samples.
void crop(const GridGeometry& g, std::span<const float> all, const Index3& lo, const Index3& hi,
          std::span<float> out) {
  const std::int64_t nx = hi[0] - lo[0], ny = hi[1] - lo[1];
  tbb::parallel_for(lo[2], hi[2], [&](std::int64_t k) {
    for (std::int64_t j = lo[1]; j < hi[1]; ++j) {
      const float* from = all.data() + g.index(lo[0], j, k);
      float* to = out.data() + static_cast<std::size_t>(nx * ((j - lo[1]) + ny * (k - lo[2])));
      std::copy(from, from + nx, to);
    }
  });
}

}  // namespace

GridSource file_source(const std::filesystem::path& path, const io::ReadOptions& options) {
  GridSource s;
  s.name = path.string();
  if (const auto layout = io::grid_layout(path, options)) {
    s.geometry = layout->geometry;
    s.field = layout->field;
    s.access = "box reads";
    s.read = [layout = *layout](const Index3& lo, const Index3& hi, std::span<float> out) {
      io::read_grid_box(layout, lo, hi, out);
    };
    return s;
  }
  // Compressed or otherwise encoded: each rank decodes the whole file once.
  auto data = std::make_shared<Dataset>(io::read(path, options));
  if (!data->structured())
    throw Error(s.name, "", "distributed statistics need a grid; this file holds a tetrahedral mesh");
  if (data->steps.size() != 1)
    throw Error(s.name, "", "distributed statistics take one step; this file holds a series");
  s.geometry = data->grid();
  s.field = data->steps[0].name;
  s.access = "whole file";
  s.read = [data](const Index3& lo, const Index3& hi, std::span<float> out) {
    crop(data->grid(), data->steps[0].values.span(), lo, hi, out);
  };
  return s;
}

GridSource sphere_source(const synth::BlurredSphere& sphere, std::int64_t n) {
  if (n < 2) throw Error("", "n", "expected a grid size ≥ 2, got " + std::to_string(n));
  GridSource s;
  s.geometry = cube_grid(n);
  s.name = "synthetic blurred sphere (" + std::to_string(n) + "^3)";
  s.field = "sphere";
  s.access = "generated";
  // The samples of synth::sphere_grid: f at GridGeometry::position of the whole grid.
  s.read = [sphere, g = s.geometry](const Index3& lo, const Index3& hi, std::span<float> out) {
    const std::int64_t nx = hi[0] - lo[0], ny = hi[1] - lo[1];
    tbb::parallel_for(lo[2], hi[2], [&](std::int64_t k) {
      for (std::int64_t j = lo[1]; j < hi[1]; ++j)
        for (std::int64_t i = lo[0]; i < hi[0]; ++i)
          out[static_cast<std::size_t>((i - lo[0]) + nx * ((j - lo[1]) + ny * (k - lo[2])))] =
              static_cast<float>(sphere.value(g.position(i, j, k)));
    });
  };
  return s;
}

}  // namespace volsig::dist
