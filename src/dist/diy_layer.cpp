// SPDX-License-Identifier: MIT
// The MPI and DIY layer (diy_layer.hpp): VTK's vtkdiy2, compiled as C++17.
#include <stdexcept>  // vtkdiy2's mpi/io.hpp throws std::runtime_error without including it

#include <vtk_diy2.h>
// clang-format off
#include VTK_DIY2(diy/mpi.hpp)
#include VTK_DIY2(diy/master.hpp)
#include VTK_DIY2(diy/assigner.hpp)
#include VTK_DIY2(diy/decomposition.hpp)
#include VTK_DIY2(diy/reduce.hpp)
#include VTK_DIY2(diy/partners/merge.hpp)
// clang-format on

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <functional>

#include "diy_layer.hpp"

namespace volsig::dist::layer {

namespace {

bool g_initialised = false;

// MPI_COMM_WORLD, only once MPI is initialised (the communicator asks MPI for its rank and
// size). Without it there is one rank and the functions below need no communicator.
diy::mpi::communicator& world() {
  static diy::mpi::communicator comm;
  return comm;
}

diy::DiscreteBounds domain_of(const std::array<std::int64_t, 3>& dims) {
  diy::DiscreteBounds d(3);
  for (int a = 0; a < 3; ++a) {
    d.min[a] = 0;
    d.max[a] = static_cast<int>(dims[a] - 1);  // DIY's discrete bounds are inclusive
  }
  return d;
}

struct CountsBlock {
  std::vector<std::uint64_t> counts;
};

}  // namespace

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

bool built_with_mpi() {
#ifdef DIY_NO_MPI
  return false;
#else
  return true;
#endif
}

void initialise(int* argc, char*** argv) {
  if (g_initialised) return;
#ifndef DIY_NO_MPI
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
#else
  (void)argc;
  (void)argv;
#endif
  g_initialised = true;
}

void finalise() {
  if (!g_initialised) return;
#ifndef DIY_NO_MPI
  MPI_Finalize();
#endif
  g_initialised = false;
}

int rank() { return g_initialised ? world().rank() : 0; }
int size() { return g_initialised ? world().size() : 1; }

int local_size() {
  if (!g_initialised) return 1;
#ifndef DIY_NO_MPI
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int n = 1;
  MPI_Comm_size(node, &n);
  MPI_Comm_free(&node);
  return n;
#else
  return 1;
#endif
}

namespace {

// The blocks that ContiguousAssigner gives rank `me` of `ranks`.
std::vector<Block> decomposed(const std::array<std::int64_t, 3>& dims, int blocks, int ranks, int me) {
  diy::ContiguousAssigner assigner(ranks, blocks);
  diy::RegularDecomposer<diy::DiscreteBounds> decomposer(3, domain_of(dims), blocks);
  std::vector<Block> out;
  decomposer.decompose(me, assigner,
                       [&](int gid, const diy::DiscreteBounds& core, const diy::DiscreteBounds&,
                           const diy::DiscreteBounds&, const diy::RegularGridLink&) {
                         Block b;
                         b.gid = gid;
                         for (int a = 0; a < 3; ++a) {
                           b.lo[a] = core.min[a];
                           b.hi[a] = std::int64_t{core.max[a]} + 1;
                         }
                         out.push_back(b);
                       });
  std::sort(out.begin(), out.end(), [](const Block& a, const Block& b) { return a.gid < b.gid; });
  return out;
}

}  // namespace

std::vector<Block> all_blocks(const std::array<std::int64_t, 3>& dims, int blocks) {
  return decomposed(dims, blocks, 1, 0);  // one rank holds them all
}

std::vector<int> local_units(int count) {
  std::vector<int> gids;
  diy::ContiguousAssigner(size(), count).local_gids(rank(), gids);
  return gids;
}

void all_min(std::vector<double>& v) {
  if (!g_initialised) return;
  std::vector<double> out;
  diy::mpi::all_reduce(world(), v, out, diy::mpi::minimum<double>());
  v = std::move(out);
}

void all_max(std::vector<double>& v) {
  if (!g_initialised) return;
  std::vector<double> out;
  diy::mpi::all_reduce(world(), v, out, diy::mpi::maximum<double>());
  v = std::move(out);
}

void all_sum(std::vector<std::uint64_t>& v) {
  if (!g_initialised) return;
  std::vector<std::uint64_t> out;
  diy::mpi::all_reduce(world(), v, out, std::plus<std::uint64_t>());
  v = std::move(out);
}

void broadcast(std::string& text) {
  if (!g_initialised) return;
  std::vector<char> bytes(text.begin(), text.end());
  diy::mpi::broadcast(world(), bytes, 0);
  text.assign(bytes.begin(), bytes.end());
}

void barrier() {
  if (g_initialised) world().barrier();
}

std::string first_error(const std::string& mine) {
  if (!g_initialised) return mine;
  // The lowest failing rank, then its message by broadcast.
  const int me = mine.empty() ? size() : rank();
  int first = me;
  diy::mpi::all_reduce(world(), me, first, diy::mpi::minimum<int>());
  if (first == size()) return {};
  std::vector<char> message;
  if (rank() == first) message.assign(mine.begin(), mine.end());
  diy::mpi::broadcast(world(), message, first);
  return std::string(message.begin(), message.end());
}

std::vector<std::uint64_t> merge_sum(std::vector<std::uint64_t> mine, int k, Traffic& traffic) {
  if (!g_initialised) {  // one rank: its counts are the total
    traffic.rounds = 0;
    return mine;
  }
  const int blocks = size();
  diy::ContiguousAssigner assigner(blocks, blocks);  // block r on rank r
  diy::DiscreteBounds domain(1);
  domain.min[0] = 0;
  domain.max[0] = blocks - 1;
  diy::RegularDecomposer<diy::DiscreteBounds> decomposer(1, domain, blocks);
  diy::Master master(
      world(), 1, -1, [] { return static_cast<void*>(new CountsBlock); },
      [](void* b) { delete static_cast<CountsBlock*>(b); });
  master.add(rank(), new CountsBlock{std::move(mine)}, new diy::Link);
  diy::RegularMergePartners partners(decomposer, k, /*contiguous=*/true);
  traffic.rounds = partners.rounds();
  diy::reduce(master, assigner, partners,
              [&traffic](CountsBlock* b, const diy::ReduceProxy& rp, const diy::RegularMergePartners&) {
                for (int i = 0; i < rp.in_link().size(); ++i) {
                  const int from = rp.in_link().target(i).gid;
                  if (from == rp.gid()) continue;
                  std::vector<std::uint64_t> in;
                  rp.dequeue(from, in);
                  for (std::size_t j = 0; j < in.size() && j < b->counts.size(); ++j) b->counts[j] += in[j];
                }
                if (rp.out_link().size() == 0) return;
                const diy::BlockID to = rp.out_link().target(0);
                if (to.gid == rp.gid()) return;
                rp.enqueue(to, b->counts);
                if (to.proc != rank()) {  // bytes that leave this rank
                  traffic.bytes_sent += b->counts.size() * sizeof(std::uint64_t);
                  ++traffic.messages;
                }
              });
  std::vector<std::uint64_t> total;
  master.foreach([&](CountsBlock* b, const diy::Master::ProxyWithLink& cp) {
    if (cp.gid() == 0) total = std::move(b->counts);
  });
  return total;
}

}  // namespace volsig::dist::layer
