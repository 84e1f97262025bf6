// SPDX-License-Identifier: MIT
#pragma once
// The rules of a histogram request that do not depend on the data, shared by
// HistogramRequest::validate and histogram_of_arrays (one set of axis rules).
#include "volsig/statistics.hpp"

namespace volsig::stats::detail {

// cov or time on an axis: statistics over the steps of a series (METHODS.md §6).
bool over_time(const HistogramRequest& r);
// Bins, which quantity may go on which axis, time step or all steps. Throws volsig::Error
// with the field path ("histogram/bins", "histogram/x" …).
void check_axes(const HistogramRequest& r);

}  // namespace volsig::stats::detail
