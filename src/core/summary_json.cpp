// SPDX-License-Identifier: MIT
// The summary as `volsig info --json` prints it (also the designer's /api/info).
#include <cmath>
#include <nlohmann/json.hpp>

#include "volsig/summary.hpp"

namespace volsig {

namespace {

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

std::string summary_json(const DatasetSummary& s, const std::string& file) {
  using nlohmann::json;
  json j;
  j["file"] = file;
  j["kind"] = kind_name(s.kind);
  j["dims"] = s.dims ? json{(*s.dims)[0], (*s.dims)[1], (*s.dims)[2]} : json(nullptr);
  j["points"] = s.points;
  j["cells"] = s.cells;
  j["bounds"] = json::array();
  for (double b : s.bounds) j["bounds"].push_back(number_or_null(b));
  j["spacing"] = s.spacing ? json{(*s.spacing)[0], (*s.spacing)[1], (*s.spacing)[2]}
                           : json(nullptr);
  j["origin"] = s.origin ? json{(*s.origin)[0], (*s.origin)[1], (*s.origin)[2]} : json(nullptr);
  j["direction"] = s.direction ? json(*s.direction) : json(nullptr);
  j["range"] = {number_or_null(s.range.min), number_or_null(s.range.max)};
  j["mean"] = number_or_null(s.range.mean);
  j["nonfinite"] = s.range.nonfinite;
  j["original_type"] = std::string(scalar_type_name(s.original_type));
  j["original_range"] = {number_or_null(s.original_range.min),
                         number_or_null(s.original_range.max)};
  j["association"] = s.association == Association::point ? "point" : "cell_averaged";
  j["time_steps"] = s.time_steps;
  j["times"] = s.times;
  j["mean_edge"] = s.edges.mean;
  j["max_edge"] = s.edges.max;
  j["edges"] = s.edges.edges;
  j["array"] = s.array;
  return j.dump(2);
}


}  // namespace volsig
