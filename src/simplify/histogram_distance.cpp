// SPDX-License-Identifier: MIT
// L1 and earth mover's distances between normalised histograms (docs/SIMPLIFY.md
// "Measures"). The 2D EMD with the L1 ground distance is a min-cost flow on the grid of
// bins: mass moves between 4-neighbouring bins at one bin's width a step, so the flow's
// cost is the transport cost of the L1 metric (Ling and Okada, EMD-L1, 2007); Boost.Graph
// solves it by successive shortest paths.
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/successive_shortest_path_nonnegative_weights.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

#include "volsig/error.hpp"
#include "volsig/simplify.hpp"

namespace volsig::simplify {

namespace {

void check_same_axes(const hist::Histogram& a, const hist::Histogram& b) {
  if (a.axes.size() != b.axes.size() || a.counts.size() != b.counts.size())
    throw Error("", "histogram", "the two histograms have different bins");
  for (std::size_t i = 0; i < a.axes.size(); ++i)
    if (a.axes[i].bins != b.axes[i].bins || a.axes[i].min != b.axes[i].min || a.axes[i].max != b.axes[i].max)
      throw Error("", "histogram", "the two histograms have different axes");
  if (a.total() == 0 || b.total() == 0) throw Error("", "histogram", "an empty histogram has no distribution");
}

// Sums a histogram's counts into c bins per axis (1D or 2D), normalised to `units` in all
// by largest remainders, so that both sides of a flow carry exactly the same mass.
std::vector<std::int64_t> coarse_units(const hist::Histogram& h, int c, std::int64_t units) {
  const int nx = h.axes[0].bins, ny = h.axes.size() > 1 ? h.axes[1].bins : 1;
  const int cy = h.axes.size() > 1 ? c : 1;
  std::vector<double> mass(static_cast<std::size_t>(c * cy), 0.0);
  const double total = static_cast<double>(h.total());
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      const auto n = h.counts[static_cast<std::size_t>(x + nx * y)];
      if (n == 0) continue;
      const int X = static_cast<int>(static_cast<std::int64_t>(x) * c / nx);
      const int Y = static_cast<int>(static_cast<std::int64_t>(y) * cy / ny);
      mass[static_cast<std::size_t>(X + c * Y)] += static_cast<double>(n) / total;
    }
  std::vector<std::int64_t> out(mass.size());
  std::vector<std::pair<double, std::size_t>> rest(mass.size());
  std::int64_t given = 0;
  for (std::size_t i = 0; i < mass.size(); ++i) {
    const double u = mass[i] * static_cast<double>(units);
    out[i] = static_cast<std::int64_t>(std::floor(u));
    given += out[i];
    rest[i] = {u - std::floor(u), i};
  }
  std::sort(rest.begin(), rest.end(), [](const auto& p, const auto& q) { return p.first > q.first || (p.first == q.first && p.second < q.second); });
  for (std::size_t k = 0; given < units && k < rest.size(); ++k, ++given) ++out[rest[k].second];
  return out;
}

using Traits = boost::adjacency_list_traits<boost::vecS, boost::vecS, boost::directedS>;
using Graph = boost::adjacency_list<
    boost::vecS, boost::vecS, boost::directedS, boost::no_property,
    boost::property<boost::edge_capacity_t, std::int64_t,
                    boost::property<boost::edge_residual_capacity_t, std::int64_t,
                                    boost::property<boost::edge_reverse_t, Traits::edge_descriptor,
                                                    boost::property<boost::edge_weight_t, std::int64_t>>>>>;

void add_arc(Graph& g, std::size_t from, std::size_t to, std::int64_t capacity, std::int64_t weight) {
  auto cap = boost::get(boost::edge_capacity, g);
  auto rev = boost::get(boost::edge_reverse, g);
  auto w = boost::get(boost::edge_weight, g);
  const auto e = boost::add_edge(from, to, g).first;
  const auto r = boost::add_edge(to, from, g).first;
  cap[e] = capacity, cap[r] = 0;
  w[e] = weight, w[r] = -weight;
  rev[e] = r, rev[r] = e;
}

}  // namespace

double histogram_l1(const hist::Histogram& a, const hist::Histogram& b) {
  check_same_axes(a, b);
  const double ta = static_cast<double>(a.total()), tb = static_cast<double>(b.total());
  double d = 0;
  for (std::size_t i = 0; i < a.counts.size(); ++i)
    d += std::abs(static_cast<double>(a.counts[i]) / ta - static_cast<double>(b.counts[i]) / tb);
  return d;
}

double histogram_emd(const hist::Histogram& a, const hist::Histogram& b, int coarse) {
  check_same_axes(a, b);
  if (a.axes.size() > 2) throw Error("", "histogram", "the EMD is computed for 1D and 2D histograms");
  if (coarse < 1 || coarse > 256) throw Error("", "coarse", "expected 1 to 256 bins per axis");
  const int c = std::min(coarse, a.axes[0].bins);
  const int cy = a.axes.size() > 1 ? std::min(coarse, a.axes[1].bins) : 1;
  constexpr std::int64_t kUnits = 100'000'000;
  // Both axes summed into the same number of bins (the ground distance is in axis ranges).
  const int k = a.axes.size() > 1 ? std::min(c, cy) : c;
  const auto ma = coarse_units(a, k, kUnits), mb = coarse_units(b, k, kUnits);
  if (a.axes.size() == 1) {
    // 1D: the L1 distance of the cumulative distributions, exactly.
    std::int64_t cum = 0, sum = 0;
    for (int x = 0; x < k; ++x) cum += ma[static_cast<std::size_t>(x)] - mb[static_cast<std::size_t>(x)], sum += std::abs(cum);
    return static_cast<double>(sum) / static_cast<double>(kUnits) / k;
  }
  const std::size_t cells = static_cast<std::size_t>(k) * static_cast<std::size_t>(k);
  const std::size_t source = cells, sink = cells + 1;
  Graph g(cells + 2);
  for (int y = 0; y < k; ++y)
    for (int x = 0; x < k; ++x) {
      const std::size_t i = static_cast<std::size_t>(x + k * y);
      if (x + 1 < k) add_arc(g, i, i + 1, kUnits, 1), add_arc(g, i + 1, i, kUnits, 1);
      if (y + 1 < k) add_arc(g, i, i + static_cast<std::size_t>(k), kUnits, 1),
                     add_arc(g, i + static_cast<std::size_t>(k), i, kUnits, 1);
      const std::int64_t d = ma[i] - mb[i];
      if (d > 0) add_arc(g, source, i, d, 0);
      if (d < 0) add_arc(g, i, sink, -d, 0);
    }
  boost::successive_shortest_path_nonnegative_weights(g, source, sink);
  // The flow's cost: Σ flow × weight over the arcs (their reverses carry no capacity).
  const auto cap = boost::get(boost::edge_capacity, g);
  const auto residual = boost::get(boost::edge_residual_capacity, g);
  const auto weight = boost::get(boost::edge_weight, g);
  std::int64_t cost = 0;
  for (const auto e : boost::make_iterator_range(boost::edges(g)))
    if (cap[e] > 0) cost += (cap[e] - residual[e]) * weight[e];
  return static_cast<double>(cost) / static_cast<double>(kUnits) / k;
}

}  // namespace volsig::simplify
