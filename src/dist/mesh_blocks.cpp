// SPDX-License-Identifier: MIT
// The blocks of a distributed mesh and their ghosts (mesh_blocks.hpp).
//
// Why the own points' k nearest neighbours are all present: an own point's radius is its
// k-th neighbour distance among the block's own points alone, an upper bound of its true
// k-th distance (more points can only bring neighbours nearer). The own points are grouped
// in cells, each with its box and its points' largest radius; every point within a cell's
// radius of the cell's box is sent to the block, so every point within the true k-th
// distance of an own point is there. knn_neighbours keeps the k smallest (distance, index)
// pairs, and the local points are ordered by their index in the whole mesh, so ties break
// alike and the rows are the single process's. A block with no more than k own positions
// has infinite radii and receives every point.
#include "dist/mesh_blocks.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <unordered_map>

#include "deriv/mesh_fit.hpp"
#include "dist/agreed.hpp"
#include "volsig/error.hpp"
#include "volsig/neighbours.hpp"

namespace volsig::dist::detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

template <class T>
layer::Payload bytes_of(const std::vector<T>& v) {
  layer::Payload p(v.size() * sizeof(T));
  if (!v.empty()) std::memcpy(p.data(), v.data(), p.size());
  return p;
}
template <class T>
std::vector<T> from_bytes(const layer::Payload& p) {
  std::vector<T> v(p.size() / sizeof(T));
  if (!v.empty()) std::memcpy(v.data(), p.data(), v.size() * sizeof(T));
  return v;
}

struct Box {
  double lo[3] = {kInf, kInf, kInf}, hi[3] = {-kInf, -kInf, -kInf};
  bool empty() const { return lo[0] > hi[0]; }
  void grow(const Vec3& p) {
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  }
};
double distance(const Box& b, const Vec3& p) {
  double s = 0;
  for (int a = 0; a < 3; ++a) {
    const double d = p[a] < b.lo[a] ? b.lo[a] - p[a] : p[a] > b.hi[a] ? p[a] - b.hi[a] : 0.0;
    s += d * d;
  }
  return std::sqrt(s);
}
double distance(const Box& a, const Box& b) {
  double s = 0;
  for (int i = 0; i < 3; ++i) {
    const double d = std::max({0.0, a.lo[i] - b.hi[i], b.lo[i] - a.hi[i]});
    s += d * d;
  }
  return std::sqrt(s);
}

// What every rank learns of every block: the boxes of its own points in cells of up to
// kCellPoints, each with the largest radius of its points. A point is sent to a block when
// it lies within some cell's radius of that cell's box: every point within an own point's
// radius of it is, and a graded mesh's sparse corner does not widen the reach of the rest.
struct Reach {
  std::int64_t gid;
  Box box;
  double radius;
};
constexpr std::size_t kCellPoints = 256;

// The k-th neighbour distance of each own point among the own points: an upper bound of
// its true one; infinite where the block has no more than k positions of its own.
std::vector<double> own_radii(const std::vector<Vec3>& own, std::size_t k) {
  std::vector<double> r(own.size(), 0.0);
  if (own.empty()) return r;
  const deriv::Neighbours nb = deriv::knn_neighbours(own, k);
  for (std::size_t i = 0; i < nb.size(); ++i) {
    const auto d = nb.distances_of(i);
    // The distances are floats: a hair more, so that no point at the k-th distance is missed.
    r[i] = d.size() < k ? kInf : static_cast<double>(d.back()) * (1 + 1e-6) + std::numeric_limits<double>::min();
  }
  return r;
}

// The own points in cells (median splits along the longest side), each with its box and
// largest radius; `members` gets each cell's points.
void split_cells(const std::vector<Vec3>& p, const std::vector<double>& radius, std::vector<std::uint32_t>& idx,
                 std::size_t lo, std::size_t hi, std::int64_t gid, std::vector<Reach>& cells,
                 std::vector<std::vector<std::uint32_t>>& members) {
  Box box;
  double r = 0;
  for (std::size_t a = lo; a < hi; ++a) {
    box.grow(p[idx[a]]);
    r = std::max(r, radius[idx[a]]);
  }
  if (hi - lo <= kCellPoints) {
    cells.push_back({gid, box, r});
    members.emplace_back(idx.begin() + static_cast<std::ptrdiff_t>(lo), idx.begin() + static_cast<std::ptrdiff_t>(hi));
    return;
  }
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (box.hi[a] - box.lo[a] > box.hi[axis] - box.lo[axis]) axis = a;
  const std::size_t mid = lo + (hi - lo) / 2;
  std::nth_element(idx.begin() + static_cast<std::ptrdiff_t>(lo), idx.begin() + static_cast<std::ptrdiff_t>(mid),
                   idx.begin() + static_cast<std::ptrdiff_t>(hi),
                   [&](std::uint32_t x, std::uint32_t y) { return p[x][axis] < p[y][axis]; });
  split_cells(p, radius, idx, lo, mid, gid, cells, members);
  split_cells(p, radius, idx, mid, hi, gid, cells, members);
}

// Inserts records into a block, keeping `index` ascending and unique.
void merge_points(MeshBlock& b, std::vector<layer::PointRecord> in) {
  std::sort(in.begin(), in.end(), [](const auto& x, const auto& y) { return x.index < y.index; });
  MeshBlock out;
  out.gid = b.gid;
  std::size_t i = 0, j = 0;
  const auto take_old = [&] {
    out.index.push_back(b.index[i]);
    out.points.push_back(b.points[i]);
    out.values.push_back(b.values[i]);
    ++i;
  };
  while (i < b.index.size() || j < in.size()) {
    if (j == in.size() || (i < b.index.size() && b.index[i] <= in[j].index)) {
      if (j < in.size() && b.index[i] == in[j].index) ++j;
      take_old();
    } else {
      if (out.index.empty() || out.index.back() != in[j].index) {
        out.index.push_back(in[j].index);
        out.points.push_back({in[j].x[0], in[j].x[1], in[j].x[2]});
        out.values.push_back(in[j].value);
      }
      ++j;
    }
  }
  b.index = std::move(out.index);
  b.points = std::move(out.points);
  b.values = std::move(out.values);
}

std::uint32_t place(const MeshBlock& b, std::uint64_t g) {
  const auto it = std::lower_bound(b.index.begin(), b.index.end(), g);
  return static_cast<std::uint32_t>(it - b.index.begin());
}

// The tets of every rank's share that hold one of `wanted[i]` (global point indices, per
// local block), sent to the blocks that want them.
std::vector<std::vector<Tet>> tets_holding(const std::vector<MeshBlock>& blocks,
                                           const std::vector<std::vector<std::uint64_t>>& wanted,
                                           const MeshShare& share, int nblocks, layer::Traffic& traffic) {
  std::vector<std::uint64_t> mine;  // per block: gid, count, ids
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    mine.push_back(static_cast<std::uint64_t>(blocks[i].gid));
    mine.push_back(wanted[i].size());
    mine.insert(mine.end(), wanted[i].begin(), wanted[i].end());
  }
  std::unordered_map<std::uint64_t, std::vector<int>> who;
  for (const layer::Payload& p : layer::all_gather(bytes_of(mine))) {
    const std::vector<std::uint64_t> v = from_bytes<std::uint64_t>(p);
    for (std::size_t at = 0; at < v.size();) {
      const int gid = static_cast<int>(v[at]);
      const std::uint64_t n = v[at + 1];
      for (std::uint64_t a = 0; a < n; ++a) who[v[at + 2 + a]].push_back(gid);
      at += 2 + n;
    }
  }
  std::unordered_map<int, std::vector<Tet>> to;
  std::vector<int> targets;
  for (const Tet& t : share.tets) {
    targets.clear();
    for (const std::uint32_t v : t)
      if (const auto it = who.find(v); it != who.end()) targets.insert(targets.end(), it->second.begin(), it->second.end());
    std::sort(targets.begin(), targets.end());
    targets.erase(std::unique(targets.begin(), targets.end()), targets.end());
    for (const int g : targets) to[g].push_back(t);
  }
  std::vector<std::vector<std::pair<int, layer::Payload>>> out(blocks.size());
  for (auto& [g, tets] : to) out[0].emplace_back(g, bytes_of(tets));
  std::vector<std::vector<Tet>> got(blocks.size());
  const auto in = layer::exchange(nblocks, std::move(out), traffic);
  for (std::size_t i = 0; i < in.size(); ++i)
    for (const layer::Payload& p : in[i]) {
      const std::vector<Tet> t = from_bytes<Tet>(p);
      got[i].insert(got[i].end(), t.begin(), t.end());
    }
  return got;
}

// The points `wanted[i]` (global indices, per local block) from the ranks whose shares
// hold them.
std::vector<std::vector<layer::PointRecord>> points_by_index(const std::vector<MeshBlock>& blocks,
                                                             const std::vector<std::vector<std::uint64_t>>& wanted,
                                                             const MeshShare& share, std::uint64_t n, int nblocks,
                                                             layer::Traffic& traffic) {
  const int ranks = layer::size();
  std::vector<std::uint64_t> starts;  // each rank's first point
  for (int r = 0; r < ranks; ++r) starts.push_back(share_start(n, r, ranks));
  // Requests to the ranks: the asking block, then the indices.
  std::vector<std::vector<std::uint64_t>> ask(static_cast<std::size_t>(ranks));
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    std::vector<std::vector<std::uint64_t>> by_rank(static_cast<std::size_t>(ranks));
    for (const std::uint64_t g : wanted[i]) {
      const auto r = std::upper_bound(starts.begin(), starts.end(), g) - starts.begin() - 1;
      by_rank[static_cast<std::size_t>(r)].push_back(g);
    }
    for (int r = 0; r < ranks; ++r) {
      auto& q = by_rank[static_cast<std::size_t>(r)];
      if (q.empty()) continue;
      auto& a = ask[static_cast<std::size_t>(r)];
      a.push_back(static_cast<std::uint64_t>(blocks[i].gid));
      a.push_back(q.size());
      a.insert(a.end(), q.begin(), q.end());
    }
  }
  std::vector<std::vector<std::pair<int, layer::Payload>>> requests(1);
  for (int r = 0; r < ranks; ++r)
    if (!ask[static_cast<std::size_t>(r)].empty()) requests[0].emplace_back(r, bytes_of(ask[static_cast<std::size_t>(r)]));
  const auto asked = layer::exchange(ranks, std::move(requests), traffic);
  // Replies to the asking blocks.
  std::vector<std::vector<std::pair<int, layer::Payload>>> replies(blocks.size());
  for (const layer::Payload& p : asked.at(0)) {
    const std::vector<std::uint64_t> v = from_bytes<std::uint64_t>(p);
    for (std::size_t at = 0; at < v.size();) {
      const int gid = static_cast<int>(v[at]);
      const std::uint64_t count = v[at + 1];
      std::vector<layer::PointRecord> rec;
      for (std::uint64_t a = 0; a < count; ++a) {
        const std::uint64_t g = v[at + 2 + a];
        const std::size_t l = static_cast<std::size_t>(g - share.first_point);
        const Vec3& x = share.points.at(l);
        rec.push_back({{x[0], x[1], x[2]}, g, share.values[l], 0});
      }
      replies[0].emplace_back(gid, bytes_of(rec));
      at += 2 + count;
    }
  }
  std::vector<std::vector<layer::PointRecord>> got(blocks.size());
  const auto in = layer::exchange(nblocks, std::move(replies), traffic);
  for (std::size_t i = 0; i < in.size(); ++i)
    for (const layer::Payload& p : in[i]) {
      const auto r = from_bytes<layer::PointRecord>(p);
      got[i].insert(got[i].end(), r.begin(), r.end());
    }
  return got;
}

}  // namespace

std::vector<MeshBlock> mesh_blocks(const MeshSource& source, MeshShare share, int nblocks, std::size_t k,
                                   deriv::Gradient gradient, Ghosts ghosts, MeshGathering& g) {
  // The k-d tree over every rank's share.
  std::vector<layer::PointRecord> mine(share.points.size());
  std::vector<double> lo{kInf, kInf, kInf}, hi{-kInf, -kInf, -kInf};
  for (std::size_t i = 0; i < share.points.size(); ++i) {
    const Vec3& p = share.points[i];
    mine[i] = {{p[0], p[1], p[2]}, share.first_point + i, share.values[i], 0};
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  }
  layer::all_min(lo);
  layer::all_max(hi);
  std::array<double, 6> domain{};
  for (int a = 0; a < 3; ++a) {
    // Padded, so that DIY's float bounds hold every point and no axis is flat.
    const double pad = 1e-4 * std::max({1.0, hi[a] - lo[a], std::abs(lo[a]), std::abs(hi[a])});
    domain[static_cast<std::size_t>(2 * a)] = lo[a] - pad;
    domain[static_cast<std::size_t>(2 * a + 1)] = hi[a] + pad;
  }
  layer::Traffic kd;
  std::vector<layer::PointBlock> decomposed = layer::kd_decompose(std::move(mine), nblocks, domain, kd);
  g.kd_rounds = kd.rounds;

  std::vector<MeshBlock> blocks(decomposed.size());
  std::vector<Reach> cells;                                        // this rank's blocks' cells
  std::vector<std::vector<std::vector<std::uint32_t>>> members(decomposed.size());  // per block, per cell
  std::vector<std::size_t> first_cell(decomposed.size() + 1, 0);
  std::vector<std::vector<std::uint64_t>> own_index(decomposed.size());
  agreed([&] {
    for (std::size_t i = 0; i < decomposed.size(); ++i) {
      auto& pts = decomposed[i].points;
      std::sort(pts.begin(), pts.end(), [](const auto& x, const auto& y) { return x.index < y.index; });
      MeshBlock& b = blocks[i];
      b.gid = decomposed[i].gid;
      for (const auto& r : pts) {
        b.index.push_back(r.index);
        b.points.push_back({r.x[0], r.x[1], r.x[2]});
        b.values.push_back(r.value);
      }
      own_index[i] = b.index;
      first_cell[i] = cells.size();
      if (!b.points.empty()) {
        const std::vector<double> radius = own_radii(b.points, k);
        std::vector<std::uint32_t> idx(b.points.size());
        for (std::size_t a = 0; a < idx.size(); ++a) idx[a] = static_cast<std::uint32_t>(a);
        split_cells(b.points, radius, idx, 0, idx.size(), b.gid, cells, members[i]);
      }
      first_cell[i + 1] = cells.size();
    }
  });
  decomposed.clear();

  // Every block's cells on every rank; each own point to every other block that has a cell
  // within whose radius it lies (cell against cell first, then point by point).
  std::vector<Reach> all;
  for (const layer::Payload& p : layer::all_gather(bytes_of(cells))) {
    const auto r = from_bytes<Reach>(p);
    all.insert(all.end(), r.begin(), r.end());
  }
  std::vector<std::vector<std::pair<int, layer::Payload>>> out(blocks.size());
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    std::unordered_map<std::int64_t, std::vector<std::uint32_t>> to;  // target block → own points
    for (std::size_t c = first_cell[i]; c < first_cell[i + 1]; ++c) {
      const Reach& mine_cell = cells[c];
      for (const Reach& other : all) {
        if (other.gid == blocks[i].gid || !(distance(mine_cell.box, other.box) <= other.radius)) continue;
        auto& list = to[other.gid];
        for (const std::uint32_t a : members[i][c - first_cell[i]])
          if (distance(other.box, blocks[i].points[a]) <= other.radius) list.push_back(a);
      }
    }
    for (auto& [gid, list] : to) {
      std::sort(list.begin(), list.end());
      list.erase(std::unique(list.begin(), list.end()), list.end());
      std::vector<layer::PointRecord> send;
      for (const std::uint32_t a : list) {
        const Vec3& x = blocks[i].points[a];
        send.push_back({{x[0], x[1], x[2]}, blocks[i].index[a], blocks[i].values[a], 0});
      }
      if (!send.empty()) out[i].emplace_back(static_cast<int>(gid), bytes_of(send));
    }
  }
  if (ghosts == Ghosts::none) out.assign(blocks.size(), {});  // the tests' control
  const auto in = layer::exchange(nblocks, std::move(out), g.traffic);
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    std::vector<layer::PointRecord> received;
    for (const layer::Payload& p : in[i]) {
      const auto r = from_bytes<layer::PointRecord>(p);
      received.insert(received.end(), r.begin(), r.end());
    }
    merge_points(blocks[i], std::move(received));
  }

  // The own points whose k-NN fit is ill-conditioned, where the mesh has tets to widen to.
  std::vector<std::vector<std::uint64_t>> ill(blocks.size());
  if (source.tets > 0 && ghosts == Ghosts::points_and_cells) {
    agreed([&] {
      for (std::size_t i = 0; i < blocks.size(); ++i) {
        MeshBlock& b = blocks[i];
        if (b.index.empty()) continue;
        b.knn = deriv::knn_neighbours(b.points, k);
        const deriv::Neighbours& nb = *b.knn;
        std::vector<std::uint32_t> own;
        for (const std::uint64_t x : own_index[i]) own.push_back(place(b, x));
        const std::size_t n = b.points.size();
        std::vector<float> gx(n), gy(n), gz(n), conditioning(n, 1.0f);
        std::vector<std::uint8_t> flags(n, 0);
        deriv::mesh::linear_fit(gradient, {b.points, nb}, b.values, gx, gy, gz, flags, conditioning, own);
        for (const std::uint32_t a : own)
          if (conditioning[a] < deriv::mesh::kIllConditionedRatio) ill[i].push_back(b.index[a]);
      }
    });
  }
  std::vector<std::uint64_t> ill_count{0};
  for (const auto& v : ill) ill_count[0] += v.size();
  layer::all_sum(ill_count);
  g.ill_conditioned = ill_count[0];

  if (g.ill_conditioned > 0) {
    // The tets around the ill-conditioned points (their 1-ring), then those around the
    // 1-ring's points (the 2-ring's), and every point of them.
    std::vector<std::vector<Tet>> cells = tets_holding(blocks, ill, share, nblocks, g.traffic);
    std::vector<std::vector<std::uint64_t>> ring1(blocks.size());
    for (std::size_t i = 0; i < blocks.size(); ++i) {
      for (const Tet& t : cells[i]) ring1[i].insert(ring1[i].end(), t.begin(), t.end());
      std::sort(ring1[i].begin(), ring1[i].end());
      ring1[i].erase(std::unique(ring1[i].begin(), ring1[i].end()), ring1[i].end());
    }
    const std::vector<std::vector<Tet>> outer = tets_holding(blocks, ring1, share, nblocks, g.traffic);
    std::vector<std::vector<std::uint64_t>> missing(blocks.size());
    for (std::size_t i = 0; i < blocks.size(); ++i) {
      cells[i].insert(cells[i].end(), outer[i].begin(), outer[i].end());
      std::sort(cells[i].begin(), cells[i].end());
      cells[i].erase(std::unique(cells[i].begin(), cells[i].end()), cells[i].end());
      for (const Tet& t : cells[i])
        for (const std::uint32_t v : t)
          if (!std::binary_search(blocks[i].index.begin(), blocks[i].index.end(), std::uint64_t{v}))
            missing[i].push_back(v);
      std::sort(missing[i].begin(), missing[i].end());
      missing[i].erase(std::unique(missing[i].begin(), missing[i].end()), missing[i].end());
    }
    auto found = points_by_index(blocks, missing, share, source.points, nblocks, g.traffic);
    for (std::size_t i = 0; i < blocks.size(); ++i) {
      if (!found[i].empty()) blocks[i].knn.reset();  // more points: other rows for the ghosts
      merge_points(blocks[i], std::move(found[i]));
      for (const Tet& t : cells[i])
        blocks[i].tets.push_back({place(blocks[i], t[0]), place(blocks[i], t[1]), place(blocks[i], t[2]),
                                  place(blocks[i], t[3])});
      g.ghost_tets += blocks[i].tets.size();
    }
  }
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    for (const std::uint64_t x : own_index[i]) blocks[i].own.push_back(place(blocks[i], x));
    g.ghost_points += blocks[i].index.size() - blocks[i].own.size();
  }
  return blocks;
}

}  // namespace volsig::dist::detail
