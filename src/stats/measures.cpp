// SPDX-License-Identifier: MIT
#include <array>
#include <string_view>

#include "volsig/error.hpp"
#include "volsig/statistics.hpp"

namespace volsig::stats {

namespace {
struct MeasureName {
  Measure measure;
  const char* name;
};
constexpr std::array<MeasureName, 6> kMeasures{{{Measure::value, "value"},
                                                {Measure::gradmag, "gradmag"},
                                                {Measure::d2, "d2"},
                                                {Measure::cov, "cov"},
                                                {Measure::time, "time"},
                                                {Measure::none, "none"}}};
static_assert(kMeasures.size() == static_cast<std::size_t>(Measure::none) + 1,
              "every Measure needs a name");
}  // namespace

std::optional<Measure> parse_measure(const std::string& name) {
  for (const auto& m : kMeasures)
    if (name == m.name) return m.measure;
  return std::nullopt;
}

const char* measure_name(Measure m) { return kMeasures[static_cast<std::size_t>(m)].name; }

void HistogramRequest::validate(const Dataset& data) const {
  const bool series = data.steps.size() > 1;
  for (int b : {bins_x, bins_y, bins_z})
    if (b < 1 || b > hist::kMaxBins)
      throw Error("", "--bins", "expected 1 to " + std::to_string(hist::kMaxBins) + " bins per axis");
  if (x == Measure::none || x == Measure::time)
    throw Error("", "--x", "expected value, gradmag, d2 or cov");
  if ((x == Measure::cov || y == Measure::cov || y == Measure::time) && !series)
    throw Error(data.source, x == Measure::cov ? "--x" : "--y",
                std::string(x == Measure::cov ? "cov" : measure_name(y)) +
                    " needs a time series (more than one step)");
  if (x == Measure::cov && y != Measure::none)
    throw Error("", "--x", "cov on x makes a 1D histogram: use --y none (or --x value --y cov)");
  if ((y == Measure::cov || y == Measure::time) && x != Measure::value)
    throw Error("", "--x", "value × cov and the time histogram take --x value");
  if (y == Measure::value) throw Error("", "--y", "expected gradmag, d2, cov, time or none");
  if (z != Measure::none && !(z == Measure::d2 && y == Measure::gradmag && x == Measure::value))
    throw Error("", "--z", "the histogram volume is --x value --y gradmag --z d2");
  if (time_step && all_steps) throw Error("", "--time", "give --time or --all-steps, not both");
  if (time_step && *time_step >= data.steps.size())
    throw Error("", "--time", "expected a step below " + std::to_string(data.steps.size()));
  if (smooth_levels < 0 || smooth_levels > kMaxSmoothLevels)
    throw Error("", "--smooth", "expected 0 to " + std::to_string(kMaxSmoothLevels) + " levels");
  if (outlier_sigmas && !(*outlier_sigmas > 0)) throw Error("", "--outlier", "expected n > 0");
  if (gradient) {
    const auto& reg = deriv::gradient_registry();
    for (const auto& g : reg)
      if (g.id == *gradient && g.for_grids != data.structured())
        throw Error("", "--gradient", std::string(g.name) + " is for " +
                                          (g.for_grids ? "grids" : "meshes") + ", this is " +
                                          kind_name(data.kind()) + " data");
  }
  if (!data.structured() && second == deriv::SecondDerivative::laplacian &&
      (y == Measure::d2 || z == Measure::d2))
    throw Error("", "--d2", "laplacian needs a grid; use twice or hessian on meshes");
  if (!data.structured() && (k < kMinNeighbours || k > kMaxNeighbours))
    throw Error("", "--k", "expected " + std::to_string(kMinNeighbours) + " ≤ k ≤ " +
                               std::to_string(kMaxNeighbours));
}

}  // namespace volsig::stats
