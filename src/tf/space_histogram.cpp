// SPDX-License-Identifier: MIT
// Histograms over TF spaces: a TF space is a histogram request with given ranges.
#include <algorithm>
#include <optional>

#include "volsig/error.hpp"
#include "volsig/tf/bake.hpp"
#include "volsig/tf/histogram.hpp"

namespace volsig::tf {

std::vector<Quantity> space_quantities(std::string_view kind, const std::string& field) {
  const auto q = parse_space_kind(kind);
  if (!q)
    throw Error("", field, "expected value, value-gradmag, value-d2, value-cov or value-gradmag-d2, got '" +
                               std::string(kind) + "'");
  return *q;
}

std::vector<int> default_space_bins(std::size_t dims) {
  return dims == 3 ? std::vector<int>{256, 256, 64} : std::vector<int>(dims, 256);
}

stats::HistogramRequest request_for(const std::vector<Quantity>& quantities,
                                    const std::vector<int>& bins,
                                    const stats::HistogramRequest& base) {
  if (quantities.empty() || quantities.size() > 3 || bins.size() != quantities.size())
    throw Error("", "tf/space/bins", "expected 1 to 3 quantities with one bin count each");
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

Space space_of(std::string id, const hist::Histogram& h) {
  Space s{.id = std::move(id), .axes = {}};
  for (const hist::Axis& a : h.axes)
    s.axes.push_back({.quantity = a.quantity, .min = a.min, .max = a.max, .bins = a.bins});
  return s;
}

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
  return space_of(std::move(id), stats::compute_histogram(data, request_for(quantities, bins, base)).histogram);
}

}  // namespace volsig::tf
