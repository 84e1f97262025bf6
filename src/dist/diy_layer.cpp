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
#include VTK_DIY2(diy/partners/swap.hpp)
#include VTK_DIY2(diy/algorithms.hpp)
// clang-format on

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>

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

namespace {

// A block's cells in index space, [lo, hi] per axis (a block's core nodes [lo, hi) own the
// cells up to the next block's first node).
struct Slab {
  std::array<std::int64_t, 3> lo{0, 0, 0}, hi{0, 0, 0};
};

Slab slab_of(const Block& b, const std::array<std::int64_t, 3>& dims) {
  Slab s;
  for (int a = 0; a < 3; ++a) {
    s.lo[a] = b.lo[a];
    s.hi[a] = std::min(b.hi[a], dims[a] - 1);
  }
  return s;
}

Slab united(const Slab& a, const Slab& b) {
  Slab s;
  for (int i = 0; i < 3; ++i) {
    s.lo[i] = std::min(a.lo[i], b.lo[i]);
    s.hi[i] = std::max(a.hi[i], b.hi[i]);
  }
  return s;
}

// Pixels [begin, end) of a group's parts (each part[i] starting at pixel `begin`), front to
// back: along a ray starting at coordinate e on `axis` the disjoint slabs are met nearest
// first (the box holding e, then outward; the slabs behind the origin the ray never meets
// add nothing, so the order among them does not matter).
std::vector<float> over_in_order(const std::vector<const float*>& parts, const std::vector<Slab>& boxes, int axis,
                                 std::size_t begin, std::size_t end, const double* origins) {
  const std::size_t n = parts.size();
  std::vector<float> out(4 * (end - begin));
  std::vector<std::size_t> order(n);
  std::vector<double> distance(n);
  for (std::size_t p = begin; p < end; ++p) {
    const double e = origins[3 * p + static_cast<std::size_t>(axis)];
    for (std::size_t i = 0; i < n; ++i) {
      const double lo = static_cast<double>(boxes[i].lo[axis]), hi = static_cast<double>(boxes[i].hi[axis]);
      distance[i] = e < lo ? lo - e : e > hi ? e - hi : 0.0;
      order[i] = i;
    }
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return distance[a] < distance[b]; });
    float acc[4] = {0, 0, 0, 0};
    const std::size_t at = 4 * (p - begin);
    for (const std::size_t i : order) {
      const float* c = parts[i] + at;
      const float w = 1.0f - acc[3];
      for (int j = 0; j < 4; ++j) acc[j] += w * c[j];
    }
    std::copy(acc, acc + 4, out.begin() + static_cast<std::ptrdiff_t>(at));
  }
  return out;
}

struct ImageBlock {
  std::vector<float> rgba;  // pixels [begin, end)
  std::uint64_t begin = 0, end = 0;
  Slab box;                 // the blocks composited into it so far
  std::vector<float> kept;  // the part of this round it sends itself
  std::uint64_t kept_begin = 0, kept_end = 0;
};

}  // namespace

std::vector<float> composite_over(const std::array<std::int64_t, 3>& dims, int blocks, std::vector<BlockImage> mine,
                                  std::size_t pixels, const double* origins, int k, Traffic& traffic) {
  const std::vector<Block> all = all_blocks(dims, blocks);
  diy::RegularDecomposer<diy::DiscreteBounds> decomposer(3, domain_of(dims), blocks);
  diy::RegularSwapPartners partners(decomposer, k, /*contiguous=*/true);
  traffic.rounds = static_cast<int>(partners.rounds());

  if (!g_initialised) {
    // One process holds every block: the same groups, round by round, on whole images.
    std::vector<std::shared_ptr<const std::vector<float>>> image(static_cast<std::size_t>(blocks));
    std::vector<Slab> box(static_cast<std::size_t>(blocks));
    for (BlockImage& m : mine) {
      image[static_cast<std::size_t>(m.gid)] = std::make_shared<const std::vector<float>>(std::move(m.rgba));
      box[static_cast<std::size_t>(m.gid)] = slab_of(all[static_cast<std::size_t>(m.gid)], dims);
    }
    for (int r = 0; r < static_cast<int>(partners.rounds()); ++r) {
      std::vector<bool> done(static_cast<std::size_t>(blocks), false);
      for (int gid = 0; gid < blocks; ++gid) {
        if (done[static_cast<std::size_t>(gid)]) continue;
        std::vector<int> group;
        partners.fill(r, gid, group);
        std::vector<const float*> parts;
        std::vector<Slab> boxes;
        Slab whole = box[static_cast<std::size_t>(group[0])];
        for (const int g : group) {
          parts.push_back(image[static_cast<std::size_t>(g)]->data());
          boxes.push_back(box[static_cast<std::size_t>(g)]);
          whole = united(whole, boxes.back());
        }
        auto result = std::make_shared<const std::vector<float>>(
            over_in_order(parts, boxes, partners.dim(r), 0, pixels, origins));
        for (const int g : group) {
          image[static_cast<std::size_t>(g)] = result;
          box[static_cast<std::size_t>(g)] = whole;
          done[static_cast<std::size_t>(g)] = true;
        }
      }
    }
    return *image[0];
  }

  diy::ContiguousAssigner assigner(size(), blocks);
  diy::Master master(
      world(), 1, -1, [] { return static_cast<void*>(new ImageBlock); },
      [](void* b) { delete static_cast<ImageBlock*>(b); });
  for (BlockImage& m : mine) {
    auto* b = new ImageBlock;
    b->rgba = std::move(m.rgba);
    b->end = pixels;
    b->box = slab_of(all[static_cast<std::size_t>(m.gid)], dims);
    master.add(m.gid, b, new diy::Link);
  }
  const int me = rank();
  diy::reduce(master, assigner, partners,
              [&](ImageBlock* b, const diy::ReduceProxy& rp, const diy::RegularSwapPartners& p) {
                if (rp.round() > 0) {
                  // The group's parts of this block's pixels, composited in each pixel's order.
                  std::vector<std::vector<float>> received;
                  std::vector<Slab> boxes;
                  std::uint64_t begin = 0, end = 0;
                  for (int i = 0; i < rp.in_link().size(); ++i) {
                    const int from = rp.in_link().target(i).gid;
                    if (from == rp.gid()) {
                      received.push_back(std::move(b->kept));
                      boxes.push_back(b->box);
                      begin = b->kept_begin;
                      end = b->kept_end;
                      continue;
                    }
                    std::vector<std::int64_t> head;
                    rp.dequeue(from, head);
                    Slab s;
                    for (int a = 0; a < 3; ++a) {
                      s.lo[a] = head[static_cast<std::size_t>(2 + a)];
                      s.hi[a] = head[static_cast<std::size_t>(5 + a)];
                    }
                    boxes.push_back(s);
                    received.emplace_back();
                    rp.dequeue(from, received.back());
                  }
                  std::vector<const float*> parts;
                  Slab whole = boxes[0];
                  for (std::size_t i = 0; i < received.size(); ++i) {
                    parts.push_back(received[i].data());
                    whole = united(whole, boxes[i]);
                  }
                  b->rgba = over_in_order(parts, boxes, p.dim(static_cast<int>(rp.round()) - 1), begin, end, origins);
                  b->begin = begin;
                  b->end = end;
                  b->box = whole;
                }
                if (rp.out_link().size() == 0) return;
                // Split this block's pixels into one part per member of the group.
                const auto group = static_cast<std::uint64_t>(rp.out_link().size());
                const std::uint64_t count = b->end - b->begin;
                for (std::uint64_t i = 0; i < group; ++i) {
                  const std::uint64_t from = b->begin + count * i / group, to = b->begin + count * (i + 1) / group;
                  const auto first = b->rgba.begin() + static_cast<std::ptrdiff_t>(4 * (from - b->begin));
                  std::vector<float> part(first, first + static_cast<std::ptrdiff_t>(4 * (to - from)));
                  const diy::BlockID target = rp.out_link().target(static_cast<int>(i));
                  if (target.gid == rp.gid()) {
                    b->kept = std::move(part);
                    b->kept_begin = from;
                    b->kept_end = to;
                    continue;
                  }
                  const std::vector<std::int64_t> head{static_cast<std::int64_t>(from), static_cast<std::int64_t>(to),
                                                       b->box.lo[0], b->box.lo[1], b->box.lo[2],
                                                       b->box.hi[0], b->box.hi[1], b->box.hi[2]};
                  rp.enqueue(target, head);
                  rp.enqueue(target, part);
                  if (target.proc != me) {
                    traffic.bytes_sent += head.size() * sizeof(std::int64_t) + part.size() * sizeof(float);
                    ++traffic.messages;
                  }
                }
              });

  // Every block holds one part of the final image: rank 0 gathers them.
  std::vector<std::uint64_t> ranges;
  std::vector<float> data;
  master.foreach([&](ImageBlock* b, const diy::Master::ProxyWithLink&) {
    ranges.push_back(b->begin);
    ranges.push_back(b->end);
    data.insert(data.end(), b->rgba.begin(), b->rgba.end());
  });
  if (me != 0) {
    diy::mpi::gather(world(), ranges, 0);
    diy::mpi::gather(world(), data, 0);
    traffic.bytes_sent += ranges.size() * sizeof(std::uint64_t) + data.size() * sizeof(float);
    ++traffic.messages;
    return {};
  }
  std::vector<std::vector<std::uint64_t>> all_ranges;
  std::vector<std::vector<float>> all_data;
  diy::mpi::gather(world(), ranges, all_ranges, 0);
  diy::mpi::gather(world(), data, all_data, 0);
  std::vector<float> image(4 * pixels, 0.0f);
  for (std::size_t r = 0; r < all_ranges.size(); ++r) {
    std::size_t at = 0;
    for (std::size_t i = 0; i + 1 < all_ranges[r].size(); i += 2) {
      const std::uint64_t n = 4 * (all_ranges[r][i + 1] - all_ranges[r][i]);
      std::copy(all_data[r].begin() + static_cast<std::ptrdiff_t>(at),
                all_data[r].begin() + static_cast<std::ptrdiff_t>(at + n),
                image.begin() + static_cast<std::ptrdiff_t>(4 * all_ranges[r][i]));
      at += n;
    }
  }
  return image;
}

std::vector<PointBlock> kd_decompose(std::vector<PointRecord> mine, int blocks, const std::array<double, 6>& domain,
                                     Traffic& traffic) {
  if (!g_initialised || blocks == 1) {  // one block holds every point (DIY's tree needs two)
    PointBlock only;
    only.points = std::move(mine);
    return {std::move(only)};
  }
  diy::ContiguousAssigner assigner(size(), blocks);
  diy::ContinuousBounds bounds(3);
  for (int a = 0; a < 3; ++a) {
    bounds.min[a] = static_cast<float>(domain[2 * a]);
    bounds.max[a] = static_cast<float>(domain[2 * a + 1]);
  }
  diy::Master master(
      world(), 1, -1, [] { return static_cast<void*>(new PointBlock); },
      [](void* b) { delete static_cast<PointBlock*>(b); });
  std::vector<int> gids;
  assigner.local_gids(rank(), gids);
  for (std::size_t i = 0; i < gids.size(); ++i) {
    auto* b = new PointBlock;
    b->gid = gids[i];
    if (i == 0) b->points = std::move(mine);  // the rank's share starts in its first block
    master.add(gids[i], b, new diy::RegularContinuousLink(3, bounds, bounds));
  }
  diy::kdtree(master, assigner, 3, bounds, &PointBlock::points, 1024);
  traffic.rounds = 0;
  for (int b = 1; b < blocks; b *= 2) ++traffic.rounds;
  std::vector<PointBlock> out;
  master.foreach([&](PointBlock* b, const diy::Master::ProxyWithLink&) { out.push_back(std::move(*b)); });
  std::sort(out.begin(), out.end(), [](const PointBlock& a, const PointBlock& b) { return a.gid < b.gid; });
  return out;
}

namespace {
struct PayloadBlock {
  std::vector<Payload> received;
};
}  // namespace

std::vector<std::vector<Payload>> exchange(int units, std::vector<std::vector<std::pair<int, Payload>>> outgoing,
                                           Traffic& traffic) {
  const std::vector<int> mine = local_units(units);
  std::vector<std::vector<Payload>> in(mine.size());
  if (!g_initialised) {  // one rank holds every unit
    for (std::size_t from = 0; from < outgoing.size(); ++from)
      for (auto& [to, bytes] : outgoing[from]) in[static_cast<std::size_t>(to)].push_back(std::move(bytes));
    return in;
  }
  diy::ContiguousAssigner assigner(size(), units);
  diy::Master master(
      world(), 1, -1, [] { return static_cast<void*>(new PayloadBlock); },
      [](void* b) { delete static_cast<PayloadBlock*>(b); });
  for (const int gid : mine) master.add(gid, new PayloadBlock, new diy::Link);
  const int me = rank();
  master.foreach([&](PayloadBlock*, const diy::Master::ProxyWithLink& cp) {
    const std::size_t i = static_cast<std::size_t>(master.lid(cp.gid()));
    for (auto& [to, bytes] : outgoing[i]) {
      const diy::BlockID target{to, assigner.rank(to)};
      if (target.proc != me) {
        traffic.bytes_sent += bytes.size();
        ++traffic.messages;
      }
      cp.enqueue(target, bytes);
    }
  });
  master.exchange(true);
  master.foreach([&](PayloadBlock* b, const diy::Master::ProxyWithLink& cp) {
    std::vector<int> from;
    cp.incoming(from);
    std::sort(from.begin(), from.end());
    for (const int g : from)
      while (cp.incoming(g)) {
        Payload bytes;
        cp.dequeue(g, bytes);
        b->received.push_back(std::move(bytes));
      }
  });
  for (std::size_t i = 0; i < mine.size(); ++i)
    in[i] = std::move(static_cast<PayloadBlock*>(master.block(static_cast<int>(master.lid(mine[i]))))->received);
  return in;
}

std::vector<Payload> all_gather(const Payload& mine) {
  if (!g_initialised) return {mine};
  std::vector<Payload> out;
  diy::mpi::all_gather(world(), mine, out);
  return out;
}

}  // namespace volsig::dist::layer
