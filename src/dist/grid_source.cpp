// SPDX-License-Identifier: MIT
// Where the ranks get their boxes of a grid (dist.hpp): files by offset, or read whole
// once per rank where the format leaves no choice, and synthetic data made box by box.
#include <tbb/parallel_for.h>

#include <memory>

#include "dist/decoded_mesh.hpp"
#include "volsig/dist.hpp"
#include "volsig/error.hpp"

namespace volsig::dist {

namespace {

using Reader = std::function<void(const Index3&, const Index3&, std::span<float>)>;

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

// Fills a box from f(i, j, k) of the whole grid's nodes.
template <class F>
void generate(const Index3& lo, const Index3& hi, std::span<float> out, F&& f) {
  const std::int64_t nx = hi[0] - lo[0], ny = hi[1] - lo[1];
  tbb::parallel_for(lo[2], hi[2], [&](std::int64_t k) {
    for (std::int64_t j = lo[1]; j < hi[1]; ++j)
      for (std::int64_t i = lo[0]; i < hi[0]; ++i)
        out[static_cast<std::size_t>((i - lo[0]) + nx * ((j - lo[1]) + ny * (k - lo[2])))] = f(i, j, k);
  });
}

// One file's steps: its box reads, or its whole data (each rank decodes it once).
struct FileSteps {
  GridGeometry geometry;
  std::string field, access;
  std::vector<Reader> steps;
  std::shared_ptr<const Dataset> mesh;  // the file held a mesh, decoded
};

FileSteps open_file(const std::filesystem::path& path, const io::ReadOptions& options) {
  FileSteps f;
  if (const auto layout = io::grid_layout(path, options)) {
    f.geometry = layout->geometry;
    f.field = layout->field;
    f.access = "box reads";
    f.steps.push_back([layout = *layout](const Index3& lo, const Index3& hi, std::span<float> out) {
      io::read_grid_box(layout, lo, hi, out);
    });
    return f;
  }
  auto data = std::make_shared<const Dataset>(io::read(path, options));
  if (!data->structured()) {
    f.mesh = std::move(data);
    return f;
  }
  f.geometry = data->grid();
  f.field = data->steps[0].name;
  f.access = "whole file";
  for (std::size_t s = 0; s < data->steps.size(); ++s)
    f.steps.push_back([data, s](const Index3& lo, const Index3& hi, std::span<float> out) {
      crop(data->grid(), data->steps[s].values.span(), lo, hi, out);
    });
  return f;
}

bool same_grid(const GridGeometry& a, const GridGeometry& b) {
  return a.dims == b.dims && a.spacing == b.spacing && a.origin == b.origin && a.direction == b.direction;
}

GridSource from_steps(std::string name, const FileSteps& first, std::vector<Reader> steps) {
  GridSource s;
  s.name = std::move(name);
  s.geometry = first.geometry;
  s.field = first.field;
  s.access = first.access;
  s.steps = steps.size();
  s.read = [steps = std::move(steps)](std::size_t step, const Index3& lo, const Index3& hi, std::span<float> out) {
    steps.at(step)(lo, hi, out);
  };
  return s;
}

void expect_grid(const FileSteps& f, const std::filesystem::path& path) {
  if (f.mesh) throw Error(path.string(), "", "expected a grid; this file holds a tetrahedral mesh");
}

}  // namespace

GridSource file_source(const std::filesystem::path& path, const io::ReadOptions& options) {
  const FileSteps f = open_file(path, options);
  expect_grid(f, path);
  return from_steps(path.string(), f, f.steps);
}

std::variant<GridSource, MeshSource> open_source(const std::vector<std::filesystem::path>& files,
                                                 const io::ReadOptions& options) {
  if (files.size() != 1) return file_source(files, options);
  FileSteps f = open_file(files[0], options);
  if (f.mesh) return detail::decoded_mesh_source(std::move(f.mesh), files[0], options);
  return from_steps(files[0].string(), f, f.steps);
}

GridSource file_source(const std::vector<std::filesystem::path>& files, const io::ReadOptions& options) {
  if (files.empty()) throw Error("", "FILE", "a series needs at least one file");
  if (files.size() == 1) return file_source(files[0], options);
  std::vector<Reader> steps;
  FileSteps first;
  for (std::size_t i = 0; i < files.size(); ++i) {
    FileSteps f = open_file(files[i], options);
    expect_grid(f, files[i]);
    if (f.steps.size() != 1)
      throw Error(files[i].string(), "", "a step of a series must hold one step, this file holds " +
                                             std::to_string(f.steps.size()));
    if (i == 0) {
      first = f;
    } else {
      if (!same_grid(f.geometry, first.geometry))
        throw Error(files[i].string(), "geometry", "every step of a series needs the first step's grid");
      if (f.access != first.access) first.access = "box reads and whole files";
    }
    steps.push_back(std::move(f.steps[0]));
  }
  return from_steps(files[0].string() + " (" + std::to_string(files.size()) + " steps)", first, std::move(steps));
}

GridSource sphere_source(const synth::BlurredSphere& sphere, std::int64_t n) {
  if (n < 2) throw Error("", "n", "expected a grid size ≥ 2, got " + std::to_string(n));
  GridSource s;
  s.geometry = cube_grid(n);
  s.name = "synthetic blurred sphere (" + std::to_string(n) + "^3)";
  s.field = "sphere";
  s.access = "generated";
  // The samples of synth::sphere_grid: f at GridGeometry::position of the whole grid.
  s.read = [sphere, g = s.geometry](std::size_t, const Index3& lo, const Index3& hi, std::span<float> out) {
    generate(lo, hi, out, [&](std::int64_t i, std::int64_t j, std::int64_t k) {
      return static_cast<float>(sphere.value(g.position(i, j, k)));
    });
  };
  return s;
}

GridSource pulse_source(const synth::Pulse& pulse) {
  if (pulse.grid < 2) throw Error("", "grid", "expected a grid size ≥ 2, got " + std::to_string(pulse.grid));
  if (pulse.steps < 1) throw Error("", "steps", "expected at least 1 time step, got " + std::to_string(pulse.steps));
  GridSource s;
  s.geometry = cube_grid(pulse.grid);
  s.steps = static_cast<std::size_t>(pulse.steps);
  s.name = "synthetic pulse (" + std::to_string(pulse.grid) + "^3, " + std::to_string(pulse.steps) + " steps)";
  s.field = "pulse";
  s.access = "generated";
  // The samples of synth::pulse_series.
  s.read = [pulse, g = s.geometry](std::size_t step, const Index3& lo, const Index3& hi, std::span<float> out) {
    const double t = static_cast<double>(step);
    generate(lo, hi, out, [&](std::int64_t i, std::int64_t j, std::int64_t k) {
      return static_cast<float>(synth::pulse_value(g.position(i, j, k), t, pulse.steps));
    });
  };
  return s;
}

}  // namespace volsig::dist
