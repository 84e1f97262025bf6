// SPDX-License-Identifier: MIT
// Histograms over TF spaces: a TF space is a histogram request with given ranges.
#include <algorithm>
#include <optional>

#include "volsig/error.hpp"
#include "volsig/tf/bake.hpp"
#include "volsig/tf/histogram.hpp"

namespace volsig::tf {

namespace {

stats::HistogramRequest request_for(const std::vector<Quantity>& quantities,
                                    const std::vector<int>& bins,
                                    const stats::HistogramRequest& base) {
  if (quantities.empty() || quantities.size() > 3 || bins.size() != quantities.size())
    throw std::logic_error("request_for: quantities and bins differ");
  stats::HistogramRequest r = base;
  r.x = quantities[0];
  r.y = quantities.size() > 1 ? std::optional(quantities[1]) : std::nullopt;
  r.z = quantities.size() > 2 ? std::optional(quantities[2]) : std::nullopt;
  r.bins_x = bins[0];
  if (quantities.size() > 1) r.bins_y = bins[1];
  if (quantities.size() > 2) r.bins_z = bins[2];
  r.range_x = r.range_y = r.range_z = {};
  return r;
}

}  // namespace

stats::HistogramRequest request_over(const Space& space, const stats::HistogramRequest& base) {
  std::vector<Quantity> q;
  std::vector<int> bins;
  for (const SpaceAxis& a : space.axes) {
    q.push_back(a.quantity);
    bins.push_back(a.bins);
  }
  stats::HistogramRequest r = request_for(q, bins, base);
  hist::RangeSpec* ranges[3] = {&r.range_x, &r.range_y, &r.range_z};
  for (std::size_t i = 0; i < space.axes.size(); ++i)
    *ranges[i] = {.kind = hist::RangeSpec::Kind::given, .a = space.axes[i].min, .b = space.axes[i].max};
  return r;
}

hist::Histogram histogram_over(const Dataset& data, const Space& space,
                               const stats::HistogramRequest& base) {
  const stats::HistogramRequest r = request_over(space, base);
  try {
    return stats::compute_histogram(data, r).histogram;
  } catch (const Error& e) {
    // Say which space asked: the option names of the pipeline mean little here.
    throw Error(e.file(), "space '" + space.id + "'", e.detail());
  }
}

std::map<std::string, hist::Histogram> reduction_histograms(const Document& doc,
                                                             std::string_view node,
                                                             const Dataset& data,
                                                             const stats::HistogramRequest& base) {
  std::map<std::string, hist::Histogram> out;
  for (const std::string& id : reduction_spaces(doc, node)) {
    const Space* s = doc.find_space(id);
    if (!s) throw Error("", "spaces", "unknown space '" + id + "'");
    out.emplace(id, histogram_over(data, *s, base));
  }
  return out;
}

Space space_from_data(const Dataset& data, std::string id, const std::vector<Quantity>& quantities,
                      const std::vector<int>& bins, const stats::HistogramRequest& base) {
  const stats::HistogramRequest r = request_for(quantities, bins, base);
  const hist::Histogram h = stats::compute_histogram(data, r).histogram;
  Space s{.id = std::move(id), .axes = {}};
  for (std::size_t i = 0; i < quantities.size(); ++i)
    s.axes.push_back({.quantity = quantities[i], .min = h.axes[i].min, .max = h.axes[i].max,
                      .bins = h.axes[i].bins});
  return s;
}

}  // namespace volsig::tf
