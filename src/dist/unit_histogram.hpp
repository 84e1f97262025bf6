// SPDX-License-Identifier: MIT
#pragma once
// The distributed histogram over units of work (blocks, or (step, block) pairs), whatever
// the units compute: each unit gives one column per axis for the samples it owns; the axis
// ranges are agreed over every rank (min and max by all-reduce, the robust rule's sketch
// summed, percentiles by exact selection), each rank counts its units and DIY's merge
// reduction adds the ranks' counts on rank 0. The same rules as hist::make_axis and
// hist::histogram, so that the counts are the single-process ones.
#include <cstdint>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include "dist/agreed.hpp"
#include "hist/tail_sketch.hpp"
#include "volsig/dist.hpp"
#include "volsig/histogram.hpp"

namespace volsig::dist::detail {

struct AxisPlan {
  Quantity quantity;
  int bins;
  hist::RangeSpec range;
  bool from_zero;  // an automatic or exact range starts at 0 (|∇f|)
};

// One unit's samples: a column per axis, all the same length.
struct Columns {
  std::vector<std::vector<float>> columns;
  std::vector<float> filter;    // |∇f| for the outlier filter (when it is asked for)
  std::uint64_t undefined = 0;  // samples whose statistic is undefined (CoV where E = 0)
};

struct UnitResult {
  hist::Histogram histogram;    // on rank 0; empty elsewhere
  std::uint64_t undefined = 0;  // over every rank's units (every rank gets it)
  std::uint64_t outliers = 0;   // samples the outlier filter dropped (every rank gets it)
};

// Passes over a rank's units. Each pass calls fn(data) for every unit, with the data kept
// since the first pass where `keep`, else made again by make(unit). A pass is agreed: a
// unit that fails (a read) fails the pass on every rank.
template <class Data, class Make>
class UnitPasses {
 public:
  UnitPasses(const std::vector<int>& units, Make make, bool keep, Report& report)
      : units_(units), make_(std::move(make)), keep_(keep), report_(report), kept_(units.size()) {}

  template <class Fn>
  void each(Fn&& fn) {
    ++report_.passes;
    agreed([&] {
      for (std::size_t i = 0; i < units_.size(); ++i) {
        if (kept_[i]) {
          fn(*kept_[i]);
          continue;
        }
        Data d = make_(units_[i]);
        fn(d);
        if (keep_) kept_[i] = std::move(d);
      }
    });
  }
  void release() { kept_.clear(); }

 private:
  const std::vector<int>& units_;
  Make make_;
  bool keep_;
  Report& report_;
  std::vector<std::optional<Data>> kept_;
};

// The bytes a rank may keep between passes: Options::keep_bytes, or a quarter of the
// available memory shared by the ranks of this machine.
std::uint64_t keep_limit(const Options& options);

// The axes of `plan` agreed over the ranks from each rank's extents: automatic and exact
// ranges from lo, hi (finite samples; lo > hi: none) and, for a robust axis, its sketch
// (summed); given ranges as given. Percentile axes are left for the caller.
std::vector<hist::Axis> agreed_axes(const std::vector<AxisPlan>& plan, std::vector<double> lo,
                                    std::vector<double> hi,
                                    const std::vector<std::optional<hist::detail::TailSketch>>& sketch,
                                    Report& report);

// A rank's counts over the agreed axes, summed over its units, then merged over the ranks
// by DIY's merge reduction into rank 0.
class RankCounts {
 public:
  explicit RankCounts(const std::vector<hist::Axis>& axes);
  void add(const hist::Histogram& h);
  // The histogram over every rank, on rank 0 (empty elsewhere). A collective.
  hist::Histogram merged(const Options& options, Report& report);

 private:
  std::vector<hist::Axis> axes_;
  std::size_t cells_ = 1, row_ = 1;
  std::vector<std::uint64_t> counts_;  // the bins, four totals, both edge rows in full
};

// `units` are this rank's; compute(u) gives unit u's columns (it may be called once per
// pass when the columns are not kept). `owned_samples`: this rank's samples over its units.
// With `outlier_sigmas`, the outlier filter of hist::outlier_mask over every rank's filter
// column (its μ and s from exact sums, so the same as one process's) drops samples from
// the ranges and the counts, as stats::histogram_of_arrays does.
UnitResult histogram_of_units(const std::vector<int>& units, const std::function<Columns(int)>& compute,
                              std::uint64_t owned_samples, const std::vector<AxisPlan>& plan,
                              std::optional<double> outlier_sigmas, const Options& options, Report& report);

}  // namespace volsig::dist::detail
