// SPDX-License-Identifier: MIT
#pragma once
// The semi-automatic boundary TF of Kindlmann & Durkin (1998), METHODS.md §7: from the
// histogram volume (value × |∇f| × f''), g(v) and h(v), σ, the position p(v) and an
// opacity α = b(p) for a boundary emphasis function b. The output is an ordinary document.
#include <span>
#include <string>
#include <vector>

#include "volsig/histogram.hpp"
#include "volsig/statistics.hpp"
#include "volsig/tf/model.hpp"

namespace volsig::tf {

// b(p) with p in units of σ (so one emphasis suits any data): tent: max(0, 1 − |p − o|/w);
// box: 1 for |p − o| ≤ w; gaussian: exp(−((p − o)/w)²/2); peak scales it. p is the
// signed distance to the boundary along ∇f, so o > 0 moves the emphasis to the boundary's
// high-value side and o < 0 to its low-value side.
struct Emphasis {
  enum class Kind { tent, box, gaussian } kind = Kind::tent;
  double width = 1;   // in σ
  double offset = 0;  // in σ
  double peak = 1;    // opacity at the top
  double operator()(double p_in_sigma) const;
};
// The one table of emphasis names, in enum order (the registry, volsig/registry.hpp, and
// parse_emphasis read it).
struct EmphasisInfo {
  Emphasis::Kind id;
  const char* name;
  const char* summary;
};
std::span<const EmphasisInfo> emphasis_registry();
// "tent:W", "box:W", "gaussian:W", each optionally ":O" (offset) and ":P" (peak), e.g.
// "tent:1.5:0:0.8". Throws volsig::Error(field = option) on bad text or W ≤ 0.
Emphasis parse_emphasis(const std::string& text, const std::string& option = "--emphasis");

// The request for the histogram volume the analysis reads: value × |∇f| × f'' at the given
// bins, with `base`'s derivative options. f'' has long tails at sharp edges, so its axis
// spans the 0.5–99.5 percentiles, which keeps the bins on the boundary arcs.
stats::HistogramRequest histogram_volume_request(int bins_value = 256, int bins_gradmag = 256,
                                                 int bins_d2 = 64,
                                                 const stats::HistogramRequest& base = {});

// Per value bin of the histogram volume (axes value, gradmag, d2).
struct BoundaryAnalysis {
  std::vector<double> value;   // bin centres
  std::vector<double> g, h;    // mean |∇f| and mean f'' of the samples in the bin
  std::vector<double> p;       // −σ² h / g (NaN where the bin is empty or g is below
                               // min_gradient·g_max: flat regions, where h/g is noise)
  std::vector<std::uint64_t> count;
  double sigma = 0, g_max = 0, h_max = 0;  // σ = g_max / (√e · |h|_max)
};
// Throws volsig::Error when the histogram is not value × gradmag × d2 or holds no sample.
// min_gradient: the fraction of g_max below which a bin (1D) or a |∇f| (2D) counts as
// flat rather than as a boundary; raise it for noisy data (e.g. 0.2 for CT background).
inline constexpr double kDefaultMinGradient = 0.2;
BoundaryAnalysis analyse_boundaries(const hist::Histogram& volume,
                                    double min_gradient = kDefaultMinGradient);

// A document with spaces "value" (the volume's value axis) and "value-gradmag" (its first
// two axes), TF "boundary" (1D: opacity b(p(v)/σ) at the bin centres, colour from the
// colour preset) and TF "boundary-2d" (sampled: α(v, g) = b(−σ² h(v) / g / σ)); output
// is "boundary" for dims = 1, "boundary-2d" for dims = 2; in 2D, |∇f| below
// min_gradient·g_max is transparent too.
Document automatic_boundary_tf(const hist::Histogram& volume, const Emphasis& emphasis,
                               int dims = 1, const std::string& colour_preset = "cool-warm",
                               double min_gradient = kDefaultMinGradient);

}  // namespace volsig::tf
