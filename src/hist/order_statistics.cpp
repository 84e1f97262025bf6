// SPDX-License-Identifier: MIT
// The percentile rule of the axes (order_statistics.hpp).
#include "order_statistics.hpp"

#include <cmath>

namespace volsig::hist::detail {

PercentilePosition percentile_position(double p, std::uint64_t n) {
  const double h = p / 100.0 * static_cast<double>(n - 1);
  return {static_cast<std::uint64_t>(std::floor(h)), h - std::floor(h)};
}

double lerp_numpy(double a, double b, double t) {
  const double d = b - a;
  return t >= 0.5 ? b - d * (1 - t) : a + d * t;
}

Axis bounded_axis(Quantity quantity, int bins, double lo, double hi) {
  if (lo == hi) {
    lo -= 0.5;
    hi += 0.5;
  }
  Axis axis{.quantity = quantity, .bins = bins};
  axis.min = lo;
  axis.max = hi;
  return axis;
}

}  // namespace volsig::hist::detail
