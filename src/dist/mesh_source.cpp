// SPDX-License-Identifier: MIT
// Mesh sources for the distributed statistics (dist.hpp): each rank's share of the points
// and tets, by index.
#include <memory>
#include <string>

#include "dist/decoded_mesh.hpp"
#include "volsig/dist.hpp"
#include "volsig/error.hpp"
#include "volsig/io.hpp"

namespace volsig::dist {

std::uint64_t share_start(std::uint64_t n, int rank, int ranks) {
  // n < 2³² (meshes index their points with 32 bits) and rank < 2³¹: the product fits.
  return n * static_cast<std::uint64_t>(rank) / static_cast<std::uint64_t>(ranks);
}

namespace {

MeshShare share_of(const Dataset& d, int rank, int ranks, std::size_t step) {
  if (step >= d.steps.size())
    throw Error(d.source, "histogram/time_step", "expected a step below " + std::to_string(d.steps.size()));
  const TetMesh& m = d.mesh();
  const std::uint64_t n = m.points.size(), t = m.tets.size();
  MeshShare s;
  s.first_point = share_start(n, rank, ranks);
  const std::uint64_t end = share_start(n, rank + 1, ranks);
  s.points.assign(m.points.begin() + static_cast<std::ptrdiff_t>(s.first_point),
                  m.points.begin() + static_cast<std::ptrdiff_t>(end));
  const auto& values = d.steps[step].values;
  s.values.assign(values.begin() + static_cast<std::ptrdiff_t>(s.first_point),
                  values.begin() + static_cast<std::ptrdiff_t>(end));
  s.tets.assign(m.tets.begin() + static_cast<std::ptrdiff_t>(share_start(t, rank, ranks)),
                m.tets.begin() + static_cast<std::ptrdiff_t>(share_start(t, rank + 1, ranks)));
  return s;
}

MeshSource source_of(const Dataset& d) {
  if (d.structured()) throw Error(d.source, "", "expected a tetrahedral mesh, not a grid");
  MeshSource s;
  s.points = d.mesh().points.size();
  s.tets = d.mesh().tets.size();
  s.steps = d.steps.size();
  s.name = d.source;
  return s;
}

}  // namespace

MeshSource mesh_source(std::shared_ptr<const Dataset> mesh) {
  MeshSource s = source_of(*mesh);
  s.access = "memory";
  s.share = [mesh](int rank, int ranks, std::size_t step) { return share_of(*mesh, rank, ranks, step); };
  return s;
}

namespace detail {

MeshSource decoded_mesh_source(std::shared_ptr<const Dataset> data, const std::filesystem::path& path,
                               const io::ReadOptions& options) {
  MeshSource s = source_of(*data);
  s.access = "whole file";
  auto decoded = std::make_shared<std::shared_ptr<const Dataset>>(std::move(data));
  s.share = [decoded, path, options](int rank, int ranks, std::size_t step) {
    std::shared_ptr<const Dataset> d = std::move(*decoded);
    if (!d) d = std::make_shared<const Dataset>(io::read(path, options));
    return share_of(*d, rank, ranks, step);
  };
  return s;
}

}  // namespace detail

MeshSource mesh_file_source(const std::filesystem::path& path, const io::ReadOptions& options) {
  return detail::decoded_mesh_source(std::make_shared<const Dataset>(io::read(path, options)), path, options);
}

}  // namespace volsig::dist
