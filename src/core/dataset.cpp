// SPDX-License-Identifier: MIT
#include "volsig/dataset.hpp"

#include <cmath>
#include <string>

#include "volsig/error.hpp"

namespace volsig {

const char* kind_name(DatasetKind k) {
  return k == DatasetKind::structured ? "structured" : "unstructured";
}

std::size_t Dataset::sample_count() const {
  return structured() ? grid().node_count() : mesh().points.size();
}

std::array<double, 6> Dataset::bounds() const {
  return structured() ? grid().bounds() : mesh().bounds();
}

void Dataset::validate() const {
  if (steps.empty()) throw Error(source, "scalars", "expected at least one scalar array");
  if (structured()) {
    const GridGeometry& g = grid();
    for (int a = 0; a < 3; ++a) {
      if (g.dims[a] < 1)
        throw Error(source, "dims", "expected sizes ≥ 1, got " + std::to_string(g.dims[a]));
      if (!(std::isfinite(g.spacing[a]) && g.spacing[a] > 0))
        throw Error(source, "spacing",
                    "expected a positive spacing on every axis, got " +
                        std::to_string(g.spacing[a]) + " on axis " + std::to_string(a));
      if (!std::isfinite(g.origin[a]))
        throw Error(source, "origin", "expected finite values");
    }
  } else {
    const TetMesh& m = mesh();
    const std::size_t n = m.points.size();
    for (std::size_t t = 0; t < m.tets.size(); ++t)
      for (std::uint32_t v : m.tets[t])
        if (v >= n)
          throw Error(source, "cells",
                      "tetrahedron " + std::to_string(t) + " indexes point " +
                          std::to_string(v) + ", but there are only " + std::to_string(n) +
                          " points");
    for (std::size_t i = 0; i < n; ++i)
      for (double c : m.points[i])
        if (!std::isfinite(c))
          throw Error(source, "points",
                      "point " + std::to_string(i) + " has a non-finite coordinate");
  }
  const std::size_t samples = sample_count();
  for (std::size_t s = 0; s < steps.size(); ++s)
    if (steps[s].values.size() != samples)
      throw Error(source, steps[s].name.empty() ? "scalars" : steps[s].name,
                  "expected " + std::to_string(samples) + " values, got " +
                      std::to_string(steps[s].values.size()) +
                      (steps.size() > 1 ? " (time step " + std::to_string(s) + ")" : ""));
}

}  // namespace volsig
