// SPDX-License-Identifier: MIT
#include "field_flags.hpp"

#include <array>
#include <string>
#include <utility>

namespace volsig::cli {

namespace {

// The library's field paths (statistics.hpp, render.hpp, scene.hpp, session.hpp, study.hpp,
// tf/compose.hpp, tf/auto_boundary.hpp) and the flags that set them.
constexpr std::array<std::pair<std::string_view, std::string_view>, 32> kFlags{{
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
    {"render/step", "--data-step"},
    {"render/step_length", "--step"},
    {"render/highlight", "--highlight"},
    {"study/only", "--only"},
    {"study/data", "--data"},
    {"tf/auto/min_gradient", "--min-gradient"},
    {"tf/new/space", "--space"},
    {"tf/new/presets", "--preset"},
    {"tf/combine/space", "--space"},
    {"tf/combine/ops", "--op"},
    {"tf/combine/weights", "--weights"},
    {"tf/keyframe/keys", "--key"},
    {"tf/keyframe/curves", "--curve"},
    {"session/inputs", "FILE"},
    {"inputs", "FILE"},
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
