// SPDX-License-Identifier: MIT
#pragma once
// volsig::dist: volsig's statistics past one process, on MPI with DIY (docs/DISTRIBUTED.md).
// A grid is cut into blocks (DIY's regular decomposition, more blocks than ranks allowed);
// each rank reads only its blocks plus the ghost layers its stencils need, straight from
// the file, computes smoothing, derivatives and range statistics per block, agrees the
// axis ranges with all-reduces and merges the counts with DIY's merge reduction. The result
// is bit for bit the single-process one (stats::compute_histogram).
//
// Without an MPI launcher (or in a build without MPI) there is one rank, and the same code
// runs on the blocks of one process.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <string>

#include "volsig/geometry.hpp"
#include "volsig/io.hpp"
#include "volsig/statistics.hpp"
#include "volsig/synth.hpp"

namespace volsig::dist {

// The MPI world for the life of the object: initialised when an MPI launcher started the
// process (mpirun sets its environment), finalised at the end. Without a launcher nothing
// is initialised and there is one rank.
class World {
 public:
  World(int& argc, char**& argv);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;
};
bool launched_by_mpi();  // an MPI launcher started this process
bool built_with_mpi();
int rank();              // this process's rank, 0 without MPI
int ranks();             // the number of ranks, 1 without MPI

// Where a rank gets the samples of a box of the grid.
struct GridSource {
  GridGeometry geometry;
  std::string name;         // the file or what generated the data (error messages, titles)
  std::string field = "scalars";
  // Fills `out` with the samples of the nodes [lo, hi), x fastest; `out` has the box's size.
  std::function<void(const Index3& lo, const Index3& hi, std::span<float> out)> read;
  // How it reads: "box reads" (only the box's bytes) or "whole file" (the whole file read
  // once by each rank: a format whose layout volsig cannot address by offset).
  std::string access;
};

// A grid file as a source. Uncompressed NRRD (attached or one detached data file) and
// headerless raw volumes are read box by box with pread at their offsets (io::grid_layout);
// every other grid format is read whole, once per rank, and cropped. Throws volsig::Error
// for a mesh or a series.
GridSource file_source(const std::filesystem::path& path, const io::ReadOptions& options = {});
// The blurred sphere on an n³ grid (synth::sphere_grid's samples), made box by box: data
// larger than any one process holds.
GridSource sphere_source(const synth::BlurredSphere& sphere, std::int64_t n);

struct Options {
  int blocks = 0;        // blocks of the decomposition; 0 = one per rank
  int ghost_layers = -1; // -1: what the request's stencils need (ghost_layers()); a smaller
                         // number gives wrong results near block faces (the tests' control)
  int merge_k = 2;       // arity of the merge reduction (k-ary tree)
  // Blocks' arrays kept between the range pass and the counting pass when they fit in this
  // many bytes per rank (0: a quarter of the available memory, shared by the ranks of the
  // machine); otherwise each block is computed again for the counts.
  std::uint64_t keep_bytes = 0;
};

// The ghost layers the request's stencils need around a block (METHODS.md §2–§3): the
// smoothing cut-off per level, plus 1 for the gradient and the Hessian or Laplacian
// stencils, or 2 for f'' by the gradient applied twice.
int ghost_layers(const stats::HistogramRequest& request);

// What a distributed run did, for the JSON summary and docs/DISTRIBUTED.md's model.
struct Report {
  int ranks = 1, blocks = 1, ghost_layers = 0;
  std::uint64_t nodes_read = 0;        // all ranks: the blocks with their ghosts
  std::uint64_t passes = 0;            // passes over the blocks (computed again when not kept)
  bool kept = true;                    // arrays kept between passes
  int reduction_rounds = 0;            // rounds of the merge reduction
  std::uint64_t reduction_bytes = 0;   // all ranks: counts sent between ranks
  std::uint64_t all_reduce_bytes = 0;  // per rank: bytes contributed to the all-reduces
  int all_reduces = 0;
  double seconds = 0;                  // wall time on rank 0
};

// The histogram of stats::compute_histogram over a grid source, with every rank taking
// part; rank 0 gets the result (the other ranks get an empty histogram and the report).
// Single-step value/|∇f|/f'' histograms; the outlier filter and time statistics are not
// distributed (they throw volsig::Error naming the field). Errors are agreed: every rank
// throws the same volsig::Error, so none is left waiting.
stats::HistogramResult histogram(const GridSource& source, const stats::HistogramRequest& request,
                                 const Options& options = {}, Report* report = nullptr);

}  // namespace volsig::dist
