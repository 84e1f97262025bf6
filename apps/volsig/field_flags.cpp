// SPDX-License-Identifier: MIT
#include "field_flags.hpp"

#include <array>
#include <string>
#include <utility>

namespace volsig::cli {

namespace {

// Field paths of stats::EstimatorOptions / HistogramRequest / DeriveRequest, smooth() and
// render::make_channels (include/volsig/statistics.hpp, render.hpp), and their flags.
constexpr std::array<std::pair<std::string_view, std::string_view>, 17> kFlags{{
    {"estimator/gradient", "--gradient"},
    {"estimator/second", "--d2"},
    {"estimator/k", "--k"},
    {"estimator/neighbourhood", "--neighbourhood"},
    {"estimator/smooth_levels", "--smooth"},
    {"estimator/outlier_sigmas", "--outlier"},
    {"histogram/x", "--x"},
    {"histogram/y", "--y"},
    {"histogram/z", "--z"},
    {"histogram/bins", "--bins"},
    {"histogram/time_step", "--time"},
    {"histogram/all_steps", "--all-steps"},
    {"derive/time_step", "--time"},
    {"smooth/time_step", "--time"},
    {"smooth/levels", "--levels"},
    {"render/time_step", "--time"},
    {"render/table", "--tf"},
}};

}  // namespace

std::string_view flag_of(std::string_view field) {
  for (const auto& [path, flag] : kFlags)
    if (field == path) return flag;
  return field;
}

Error with_flag(const Error& e) {
  return Error(e.file(), std::string(flag_of(e.field())), e.detail());
}

}  // namespace volsig::cli
