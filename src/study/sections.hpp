// SPDX-License-Identifier: MIT
#pragma once
// Internal interface between run_study (study.cpp) and the section families
// (sections_*.cpp, conclusions.cpp). Not installed: the public API is volsig/study.hpp.
#include <cstdint>
#include <functional>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "volsig/dataset.hpp"
#include "volsig/study.hpp"

namespace volsig::study::detail {

// What every section needs: the options, the effective bin count, its own random engine
// seed (options.seed + section number) and a progress reporter taking the fraction of
// the current section done.
struct Context {
  const StudyOptions* options = nullptr;
  int bins = 512;
  bool quick = false;
  std::function<void(const std::string& stage, double section_fraction)> progress;
  const Dataset* data = nullptr;  // --data: sections 5–9 run on it
  std::uint64_t seed(int section) const {
    return options->seed + static_cast<std::uint64_t>(section);
  }
  void report(const std::string& stage, double f) const {
    if (progress) progress(stage, f);
  }
};

// Uniform double in [0, 1) from the top 53 bits: the same on every standard library
// (uniform_real_distribution is implementation-defined, which would break determinism
// across platforms).
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// Analytic maxima over the profile for boundary width b (METHODS.md §9): f' peaks at
// t = 0 with 12/(b√π); |f''| peaks at t = ±1/√2 with (12/b)²·√2·e^{−1/2}/√π.
double max_gradmag(double width);
double max_d2(double width);
// The analytic f'' arc as a function of f (METHODS.md §9): t from f' via
// f' = (12/b) e^{−t²}/√π, its sign from f − 1/2, then the sphere's d²f/dr² at radius
// R + b·t/12.
double d2_at_value(const synth::BlurredSphere& sphere, double f);

// Named constructors, so a field added to Section or Figure later needs no edit here.
inline Section make_section(int number, std::string id, std::string title) {
  Section s;
  s.number = number;
  s.id = std::move(id);
  s.title = std::move(title);
  return s;
}
inline Figure make_figure(std::string id, std::string title) {
  Figure f;
  f.id = std::move(id);
  f.title = std::move(title);
  return f;
}

// A 2D histogram over given ranges (x: value, y: f' or f'').
hist::Histogram histogram2(std::span<const float> x, std::span<const float> y, int bins,
                           double xmin, double xmax, Quantity y_quantity, double ymin,
                           double ymax, std::span<const std::uint8_t> excluded = {});
std::uint64_t nonempty_bins(const hist::Histogram& h);

// Per-sample data of the reconstruction sections, shared by 5, 6, 7 and 10.
struct MethodSamples {
  std::string method, data_kind;
  std::vector<double> dm, rm, ldv, dp;  // over the metric samples (the shell)
  std::vector<float> gradmag;           // |∇f| over the metric samples
};
struct Reconstruction {
  Section section;                     // 5 or 6, figures and values filled
  std::vector<MethodMetrics> metrics;  // empty in --data mode
  std::vector<MethodSamples> samples;  // per gradient method
};

Section section_sampling(const Context& ctx);            // 1
Section section_grids(const Context& ctx);               // 2
// k distinct indices below n, every k-subset equally likely (section 2's grid nodes).
std::vector<std::uint64_t> distinct_indices(std::mt19937_64& rng, std::uint64_t n, std::size_t k);
Section section_unstructured(const Context& ctx);        // 3
Section section_width(const Context& ctx);               // 4
Reconstruction grid_reconstruction(const Context& ctx);  // 5
Reconstruction mesh_reconstruction(const Context& ctx);  // 6
Section section_metrics(const Context& ctx, const Reconstruction& grid,
                        const Reconstruction& mesh);  // 7
Section section_smoothing(const Context& ctx);        // 8
Section section_outliers(const Context& ctx);         // 9
Section section_real_gradients(const Context& ctx);   // 11 (options.reference_case)
// 10: sentences from the measured numbers of the sections that ran.
std::vector<std::string> conclusions(const std::vector<Section>& sections,
                                     const std::vector<MethodMetrics>& metrics, bool data_mode);

}  // namespace volsig::study::detail
