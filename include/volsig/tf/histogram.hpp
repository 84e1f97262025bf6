// SPDX-License-Identifier: MIT
#pragma once
// Histograms of a dataset over TF spaces, through the statistics pipeline: what a TF is
// drawn over (tf plot --over), what reductions weigh by (tf bake --histogram-of) and where
// new spaces get their ranges (tf new --from).
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "volsig/dataset.hpp"
#include "volsig/statistics.hpp"
#include "volsig/tf/model.hpp"

namespace volsig::tf {

// The quantities of a space kind ("value-gradmag" → value, gradmag); Error(field, "expected
// value, value-gradmag, …, got '…'") for any other text.
std::vector<Quantity> space_quantities(std::string_view kind, const std::string& field);
// Bins per axis of a new space over data (`tf new --from`, Document.new): 256 per axis,
// 256 × 256 × 64 for a histogram volume.
std::vector<int> default_space_bins(std::size_t dims);

// The request for the histogram over `space`: its quantities, bins and given ranges, with
// the estimator options and the time step of `base` (its axes, bins and ranges replaced).
stats::HistogramRequest request_over(const Space& space, const stats::HistogramRequest& base = {});

// The histogram of `data` over `space`: its quantities, bins and given ranges, with the
// estimator options and the time step of `base` (its axes, bins and ranges are replaced).
// The histogram's axes equal the space's, so bake() accepts it for reductions.
hist::Histogram histogram_over(const Dataset& data, const Space& space,
                               const stats::HistogramRequest& base = {});

// Every histogram baking `node` needs (reduction_spaces), keyed by space id.
std::map<std::string, hist::Histogram> reduction_histograms(const Document& doc,
                                                             std::string_view node,
                                                             const Dataset& data,
                                                             const stats::HistogramRequest& base = {});

// The request behind space_from_data: `quantities` with `bins`, automatic ranges (|∇f|
// from 0), the estimator and time step of `base`.
stats::HistogramRequest request_for(const std::vector<Quantity>& quantities, const std::vector<int>& bins,
                                    const stats::HistogramRequest& base = {});
// The space whose axes are a histogram's (quantities, ranges, bins).
Space space_of(std::string id, const hist::Histogram& h);

// A space over `quantities` whose ranges are the data's (automatic, as `volsig hist`;
// |∇f| axes start at 0) with the given bins per axis.
Space space_from_data(const Dataset& data, std::string id, const std::vector<Quantity>& quantities,
                      const std::vector<int>& bins, const stats::HistogramRequest& base = {});

}  // namespace volsig::tf
