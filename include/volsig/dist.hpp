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
#include <variant>
#include <vector>

#include "volsig/geometry.hpp"
#include "volsig/io.hpp"
#include "volsig/render.hpp"
#include "volsig/statistics.hpp"
#include "volsig/synth.hpp"

namespace volsig::dist {

// The MPI world for the life of the object: initialised when an MPI launcher started the
// process (mpirun sets its environment), finalised at the end. Without a launcher nothing
// is initialised and there is one rank. Under a launcher each rank's worker threads are
// its share of the machine's cores (the cores over the ranks on this machine), so that
// ranks and threads do not oversubscribe the cores between them.
class World {
 public:
  World(int& argc, char**& argv);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

 private:
  std::shared_ptr<void> threads_;  // the thread limit (tbb::global_control) while it lives
};
bool launched_by_mpi();  // an MPI launcher started this process
bool built_with_mpi();
int rank();              // this process's rank, 0 without MPI
int ranks();             // the number of ranks, 1 without MPI

// Where a rank gets the samples of a box of the grid, at each time step.
struct GridSource {
  GridGeometry geometry;
  std::size_t steps = 1;    // time steps (a series)
  std::string name;         // the file or what generated the data (error messages, titles)
  std::string field = "scalars";
  // Fills `out` with the samples of the nodes [lo, hi) at `step`, x fastest; `out` has the
  // box's size.
  std::function<void(std::size_t step, const Index3& lo, const Index3& hi, std::span<float> out)> read;
  // How it reads: "box reads" (only the box's bytes), "whole file" (each rank reads the
  // whole file once: a format whose layout volsig cannot address by offset) or "generated".
  std::string access;
};

// A grid file as a source. Uncompressed NRRD (attached or one detached data file) and
// headerless raw volumes are read box by box with pread at their offsets (io::grid_layout);
// every other grid format is read whole, once per rank, and cropped (a .pvd series too).
// Throws volsig::Error for a mesh.
GridSource file_source(const std::filesystem::path& path, const io::ReadOptions& options = {});
// A series, one file per step, each read as above; every step must have the first one's
// grid (Error naming the file that differs).
GridSource file_source(const std::vector<std::filesystem::path>& steps, const io::ReadOptions& options = {});
// Synthetic data made box by box (data larger than any one process holds): the blurred
// sphere on an n³ grid (synth::sphere_grid's samples) and the pulse series
// (synth::pulse_series's).
GridSource sphere_source(const synth::BlurredSphere& sphere, std::int64_t n);
GridSource pulse_source(const synth::Pulse& pulse);

// A rank's share of a tetrahedral mesh: a run of its points (by index) with their values at
// one step, and a run of its tets (by index, in the mesh's point indices).
struct MeshShare {
  std::uint64_t first_point = 0;  // the points are [first_point, first_point + points.size())
  std::vector<Vec3> points;
  std::vector<float> values;
  std::vector<Tet> tets;
};
// Where the ranks get a mesh: share(rank, ranks, step) gives rank `rank` of `ranks` the
// points [⌊rank·n/ranks⌋, ⌊(rank+1)·n/ranks⌋) and the tets likewise.
struct MeshSource {
  std::uint64_t points = 0, tets = 0;
  std::size_t steps = 1;
  std::string name;
  std::function<MeshShare(int rank, int ranks, std::size_t step)> share;
  std::string access;  // "whole file" (each rank decodes the file once and keeps its share) or "memory"
};
// A mesh file (.vtu, .vtk, …, what io::read reads): each rank decodes the whole file once
// (the mesh readers have no partial reads) and keeps its share. Throws volsig::Error for a
// grid.
MeshSource mesh_file_source(const std::filesystem::path& path, const io::ReadOptions& options = {});
// A file as the source it is, a grid's (file_source) or a mesh's (mesh_file_source),
// decoded once; several files are a grid series.
std::variant<GridSource, MeshSource> open_source(const std::vector<std::filesystem::path>& files,
                                                 const io::ReadOptions& options = {});
// A mesh held in memory (tests, generated data), shared by the ranks' shares.
MeshSource mesh_source(std::shared_ptr<const Dataset> mesh);
// The first point of rank `rank`'s share of n points.
std::uint64_t share_start(std::uint64_t n, int rank, int ranks);

struct Options {
  int blocks = 0;        // blocks of the decomposition of the grid; 0 = one per rank (a
                         // series' steps are (step, block) pairs where steps are pooled)
  int ghost_layers = -1; // -1: what the request's stencils need (ghost_layers()); a smaller
                         // number gives wrong results near block faces (the tests' control).
                         // Meshes: 0 gathers no ghosts, 1 the ghost points but no cells
                         // (the controls of the mesh tests)
  int merge_k = 2;       // arity of the merge reduction (k-ary tree)
  // Blocks' arrays kept between the range pass and the counting pass when they fit in this
  // many bytes per rank (0: a quarter of the available memory, shared by the ranks of the
  // machine); otherwise each block is computed again for the counts.
  std::uint64_t keep_bytes = 0;
};

// The ghost layers the request's stencils need around a block (METHODS.md §2–§3): the
// smoothing cut-off per level, plus 1 for the gradient, or 2 for f'' (the second-difference
// stencils are centred one node in at the grid's faces; the gradient applied twice reads
// the neighbours' gradients).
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
  std::uint64_t peak_rank_bytes = 0;   // the largest peak resident memory of any rank
  // Meshes: the ghosts the blocks gathered (points, cells and the bytes sent for them, all
  // ranks), the own points whose k-NN fit was ill-conditioned (their rings' cells were
  // gathered), and the k-d tree's rounds.
  std::uint64_t ghost_points = 0, ghost_cells = 0, ghost_bytes = 0, ill_conditioned = 0;
  int kd_rounds = 0;
};

// The histogram of stats::compute_histogram over a grid source, with every rank taking
// part; rank 0 gets the result (the other ranks get an empty histogram and the report).
// Every request compute_histogram takes on a grid: value, |∇f|, f'' of one step or pooled
// over all steps, the histogram volume, CoV and value × CoV, and the time histogram (with
// its dynamics), with the outlier filter (its mean and deviation from exact sums, as in one
// process). Errors are agreed: every rank throws the same volsig::Error, so none is left
// waiting.
stats::HistogramResult histogram(const GridSource& source, const stats::HistogramRequest& request,
                                 const Options& options = {}, Report* report = nullptr);

// The histogram of stats::compute_histogram over a tetrahedral mesh, with every rank taking
// part (docs/DISTRIBUTED.md): DIY's k-d tree cuts the points into blocks (a power of two,
// at least Options::blocks and the ranks); each block gathers the ghost points within the
// k-th neighbour radius of its own points from the others, so that every own point's k
// nearest neighbours are present and its LS / WLS fit is the single process's; where a
// fit is ill-conditioned the tets around the point and its 1-ring are gathered too (ghost
// cells), so that the widened 1-ring / 2-ring fits are the single process's. The counts,
// ranges, degenerate and widened totals are the single-process ones bit for bit. Value,
// |∇f| and f'' (the Hessian path) of one step, 1D, 2D and the volume, every range kind and
// the outlier filter; the k-NN neighbourhood only, without smoothing (Error otherwise).
// Without MPI there is one block.
stats::HistogramResult histogram(const MeshSource& source, const stats::HistogramRequest& request,
                                 const Options& options = {}, Report* report = nullptr);

// `volsig derive` over the ranks: f (after smoothing), ∇f, |∇f| and f'' of one step, each
// rank writing its blocks' rows of every array at their offsets into one .vti (VTK XML
// image, raw appended data, the arrays in the serial command's order). The file is written
// under a temporary name and renamed when every rank is done. The values are the
// single-process ones bit for bit. Errors are agreed, as for the histograms.
void derive(const GridSource& source, const stats::DeriveRequest& request, const std::filesystem::path& output,
            const Options& options = {}, Report* report = nullptr);

// What a distributed render draws: the step, the channels its table (and shading) need
// (render::needs_for), and the estimator that makes them, as render::make_channels takes.
struct GridRequest {
  std::size_t step = 0;
  render::ChannelNeeds needs;
  stats::EstimatorOptions estimator;
};

// `volsig render` over the ranks, for grids. Every rank reads its blocks' boxes (the ghost
// layers of the channels' stencils, plus the two nodes that sampling reads past a block's
// own cells), makes the render channels there as render::make_channels does, and ray-casts
// each block as a piece of the whole image (render::GridPiece). The blocks' images are
// composited sort-last by DIY's swap reduction (groups of up to options.merge_k blocks),
// each pixel front to back in the order its ray meets the blocks. Rank 0 gets the image;
// the other ranks an empty one.
//
// The image is the single-process GridRenderer's up to the compositing's float rounding
// when rays are not stopped early (options.termination ≥ 1). With early termination at
// A ≥ t a pixel may differ by up to 1 − t per channel: a block does not know the opacity
// in front of it, so it never stops where the single process would. Errors are agreed, as
// for the histograms; options.subsample must be 1.
RgbaFloatImage render(const GridSource& source, const tf::Table& table, const render::RenderOptions& options,
                      const GridRequest& request, const Options& o = {}, Report* report = nullptr);

}  // namespace volsig::dist
