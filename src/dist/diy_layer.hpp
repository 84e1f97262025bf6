// SPDX-License-Identifier: MIT
#pragma once
// Internal: the one place that speaks MPI and DIY (docs/DISTRIBUTED.md). DIY is VTK's
// vendored copy (vtkdiy2) today; this header names neither, so upstream DIY can replace it
// in diy_layer.cpp alone. That file is compiled as C++17, because vtkdiy2's headers do not
// build as C++20 (its small_vector uses allocator members C++20 removed), so this header
// uses nothing newer either, and no other volsig header.
//
// Without MPI at build time (VOLSIG_MPI off) DIY runs in its one-process mode: one rank,
// the same blocks and reductions.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace volsig::dist::layer {

// Whether an MPI launcher (mpirun, mpiexec, srun with PMIx) started this process, from the
// environment it sets; and whether this build has MPI at all.
bool launched_by_mpi();
bool built_with_mpi();

// MPI_Init_thread (funneled: only the main thread calls MPI; TBB's workers never do) and,
// at the end, MPI_Finalize. Calls without MPI, or a second initialise, do nothing.
void initialise(int* argc, char*** argv);
void finalise();
int rank();         // 0 when not initialised
int size();         // 1 when not initialised
int local_size();   // ranks on this machine (shared memory), 1 when not initialised

// One block of a regular decomposition: its core [lo, hi) in nodes, x fastest.
struct Block {
  int gid = 0;
  std::array<std::int64_t, 3> lo{0, 0, 0}, hi{0, 0, 0};
};
// DIY's regular decomposition of dims nodes into `blocks` blocks (RegularDecomposer, as
// even as the factors of `blocks` allow): every block, in gid order.
std::vector<Block> all_blocks(const std::array<std::int64_t, 3>& dims, int blocks);
// The gids of `count` units that ContiguousAssigner gives this rank (blocks, or
// (step, block) pairs).
std::vector<int> local_units(int count);

// All-reduces over the ranks, in place (exact: min, max and integer sums).
void all_min(std::vector<double>& v);
void all_max(std::vector<double>& v);
void all_sum(std::vector<std::uint64_t>& v);
// Rank 0's `text` on every rank.
void broadcast(std::string& text);
// Every rank waits here for the others.
void barrier();
// Whether any rank's `mine` is non-empty; then every rank gets the message of the lowest
// such rank (so that every rank throws the same error and none waits in a collective).
std::string first_error(const std::string& mine);

// What one rank sent in a reduction (the model of docs/DISTRIBUTED.md counts the same).
struct Traffic {
  int rounds = 0;               // rounds of the reduction
  std::uint64_t bytes_sent = 0; // payload bytes this rank enqueued to other blocks
  std::uint64_t messages = 0;
};
// Sums, element by element, one vector per rank (all the same length) with DIY's k-ary
// merge reduction (RegularMergePartners over one block per rank); the total ends on rank 0,
// which gets it back (the other ranks get an empty vector).
std::vector<std::uint64_t> merge_sum(std::vector<std::uint64_t> mine, int k, Traffic& traffic);

// Sort-last compositing (docs/DISTRIBUTED.md): one image per block of
// all_blocks(dims, blocks), `mine` holding this rank's, each premultiplied RGBA floats
// pixel after pixel, the block's share of the whole image. DIY's swap reduction
// (RegularSwapPartners, groups of up to k blocks adjacent along one axis, contiguous): in
// each round every block of a group takes one part of the group's pixels from all of them
// and composites it front to back ("over"), in the order the pixel's ray meets the group's
// boxes, which are disjoint slabs along the round's axis: first the box holding the ray's
// origin or nearest to it. `origins` holds each pixel's ray origin in the grid's index space
// (3 per pixel). Rank 0 gets the whole image; the others an empty vector. One process
// without MPI composites its blocks in the same groups.
struct BlockImage {
  int gid = 0;
  std::vector<float> rgba;
};
std::vector<float> composite_over(const std::array<std::int64_t, 3>& dims, int blocks, std::vector<BlockImage> mine,
                                  std::size_t pixels, const double* origins, int k, Traffic& traffic);

// A mesh point as the distributed statistics move it between ranks.
struct PointRecord {
  double x[3];
  std::uint64_t index;  // in the whole mesh
  float value;
  std::uint32_t pad;
  double operator[](int a) const { return x[a]; }
};
struct PointBlock {
  int gid = 0;
  std::vector<PointRecord> points;
};
// DIY's k-d tree decomposition (diy::kdtree, histogram splits) of every rank's points into
// `blocks` blocks (a power of two, at least the ranks), ContiguousAssigner's blocks on each
// rank; `domain` (xmin, xmax, ymin, ymax, zmin, zmax) holds every point. Returns this rank's
// blocks in gid order, each with its points. Without MPI `blocks` must be 1.
std::vector<PointBlock> kd_decompose(std::vector<PointRecord> mine, int blocks, const std::array<double, 6>& domain,
                                     Traffic& traffic);

// Payloads between the units of ContiguousAssigner(ranks, units): outgoing[i] holds this
// rank's i-th unit's (target unit, bytes), in local_units(units) order. Returns, for each of
// this rank's units, the payloads sent to it (in the senders' unit order). Without MPI one
// rank holds every unit.
using Payload = std::vector<char>;
std::vector<std::vector<Payload>> exchange(int units, std::vector<std::vector<std::pair<int, Payload>>> outgoing,
                                           Traffic& traffic);
// Every rank's `mine`, in rank order, on every rank.
std::vector<Payload> all_gather(const Payload& mine);

}  // namespace volsig::dist::layer
