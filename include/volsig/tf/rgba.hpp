// SPDX-License-Identifier: MIT
#pragma once
// The colour type every TF part shares (tf/model.hpp, tf/ensemble.hpp, tf/bake.hpp).

namespace volsig::tf {

// Colour in [0, 1] (not premultiplied) and opacity in [0, 1].
struct Rgba {
  float r = 0, g = 0, b = 0, a = 0;
  friend bool operator==(const Rgba&, const Rgba&) = default;
};

}  // namespace volsig::tf
