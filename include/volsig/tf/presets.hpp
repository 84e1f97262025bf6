// SPDX-License-Identifier: MIT
#pragma once
// volsig's built-in presets for 1D curves: colour maps and CT opacity ramps.
#include <string>
#include <string_view>
#include <vector>

#include "volsig/tf/model.hpp"

namespace volsig::tf {

// Built-in presets: colour maps (viridis, inferno, cool-warm, grey) span [min, max] of the
// value axis; opacity presets for CT (ct-bone, ct-soft-tissue, ct-muscle) are in Hounsfield
// units and carry their own colours.
struct PresetInfo {
  std::string name;
  std::string kind;         // "colour" or "opacity"
  std::string description;
};
std::vector<PresetInfo> presets();
// Applies a preset to a curve: colour presets replace the colour points (scaled to
// [min, max]); opacity presets replace the opacity and colour points. Unknown names throw
// volsig::Error(field "preset").
void apply_preset(Curve1D& curve, std::string_view name, double min, double max);

}  // namespace volsig::tf
