// SPDX-License-Identifier: MIT
// Half-edge collapses on a tet mesh: the rules that keep it valid and the cost that keeps
// its value × |∇f| histogram (docs/SIMPLIFY.md "Rules" and "Cost").
#include "simplify/collapse_mesh.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "simplify/tet_geometry.hpp"
#include "volsig/error.hpp"
#include "volsig/sample_gradient.hpp"

namespace volsig::simplify::detail {

namespace {

using Face = std::array<std::uint32_t, 3>;

bool holds(const std::array<std::uint32_t, 4>& t, std::uint32_t v) {
  return t[0] == v || t[1] == v || t[2] == v || t[3] == v;
}
bool holds(const Face& f, std::uint32_t v) { return f[0] == v || f[1] == v || f[2] == v; }

void sort_unique(std::vector<std::uint32_t>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

Face sorted(Face f) {
  std::sort(f.begin(), f.end());
  return f;
}

// Removes t from a star (order does not matter).
void drop(std::vector<std::uint32_t>& star, std::uint32_t t) {
  const auto it = std::find(star.begin(), star.end(), t);
  if (it != star.end()) {
    *it = star.back();
    star.pop_back();
  }
}

// The tet of `tets` that holds x, or the nearest in barycentric terms (the largest
// smallest coordinate), with x's coordinates in it.
std::pair<std::size_t, std::array<double, 4>> locate(const Vec3& x, const std::vector<std::array<std::uint32_t, 4>>& tets,
                                                     const std::vector<Vec3>& p) {
  std::size_t best = 0;
  std::array<double, 4> wb{};
  double inside = -kInvalid;
  for (std::size_t k = 0; k < tets.size(); ++k) {
    const auto& m = tets[k];
    const auto w = barycentric(x, p[m[0]], p[m[1]], p[m[2]], p[m[3]]);
    const double least = std::min({w[0], w[1], w[2], w[3]});
    if (least > inside) inside = least, best = k, wb = w;
    if (least >= 0) break;
  }
  return {best, wb};
}

}  // namespace

CollapseMesh::CollapseMesh(const TetMesh& mesh, std::span<const float> values, const FeatureZone& zone,
                           const SimplifyOptions& options)
    : p_(mesh.points), f_(values.begin(), values.end()), tets_(mesh.tets), zone_(zone), o_(options) {
  const std::size_t n = p_.size();
  star_.resize(n);
  inside_.resize(tets_.size());
  orient_.resize(tets_.size());
  tet_alive_.assign(tets_.size(), 1);
  for (std::size_t t = 0; t < tets_.size(); ++t) {
    for (std::uint32_t v : tets_[t]) star_[v].push_back(static_cast<std::uint32_t>(t));
    const double vol = signed_volume(tets_[t]);
    orient_[t] = static_cast<std::int8_t>(vol > 0 ? 1 : vol < 0 ? -1 : 0);
  }
  alive_tets_ = tets_.size();
  // The boundary: faces in one tet only.
  boundary_.assign(n, 0);
  rings_.resize(n);
  tbb::enumerable_thread_specific<Scratch> scratch;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024), [&](const auto& r) {
    std::vector<Face> faces;
    Scratch& s = scratch.local();
    for (std::size_t v = r.begin(); v != r.end(); ++v) {
      boundary_faces(static_cast<std::uint32_t>(v), faces);
      boundary_[v] = faces.empty() ? 0 : 1;
      ring(static_cast<std::uint32_t>(v), rings_[v], s);
    }
  });
  g0_ = ring_gradient_magnitude(mesh, values, o_.gradient);
  gcur_ = g0_;
  float fmin = std::numeric_limits<float>::infinity(), fmax = -fmin, gmax = 0;
  for (std::size_t v = 0; v < n; ++v) {
    if (star_[v].empty() || !std::isfinite(f_[v])) continue;
    fmin = std::min(fmin, f_[v]), fmax = std::max(fmax, f_[v]);
    if (std::isfinite(g0_[v])) gmax = std::max(gmax, g0_[v]);
  }
  value_min_ = fmin;
  value_range_ = fmax > fmin ? fmax - fmin : 1.0;
  // The |∇f| axis the histogram would draw (automatic range: robust end; from 0).
  const hist::Axis axis = hist::make_gradient_axis(o_.cost_bins, {}, g0_);
  gradient_range_ = axis.max > 0 ? axis.max : (gmax > 0 ? gmax : 1.0);
  // The coarse histogram the cost keeps close to the original's shape.
  counts_.assign(static_cast<std::size_t>(o_.cost_bins) * static_cast<std::size_t>(o_.cost_bins), 0);
  bin_.assign(n, 0);
  samples_ = 0;
  for (std::size_t v = 0; v < n; ++v) {
    if (star_[v].empty()) continue;
    bin_[v] = bin_of(static_cast<std::uint32_t>(v), g0_[v]);
    ++counts_[bin_[v]];
    ++samples_;
  }
  share0_.resize(counts_.size());
  for (std::size_t k = 0; k < counts_.size(); ++k) share0_[k] = static_cast<double>(counts_[k]) / static_cast<double>(samples_);
  in_zone_.assign(n, 0);
  if (!zone_.empty())
    for (std::size_t v = 0; v < n; ++v)
      in_zone_[v] = !star_[v].empty() && zone_.contains(f_[v], g0_[v]) ? 1 : 0;
  const auto b = mesh.bounds();
  tolerance_ = o_.surface_tolerance *
               std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4]));
}

double CollapseMesh::signed_volume(const std::array<std::uint32_t, 4>& t) const {
  return tet_volume(p_[t[0]], p_[t[1]], p_[t[2]], p_[t[3]]);
}

double CollapseMesh::tet_quality(const std::array<std::uint32_t, 4>& t) const {
  return mean_ratio(p_[t[0]], p_[t[1]], p_[t[2]], p_[t[3]]);
}

void CollapseMesh::ring(std::uint32_t v, std::vector<std::uint32_t>& out, Scratch& s) const {
  // Each neighbour appears in several tets of the star: marked once (a stamp per call)
  // rather than sorted out of the ~4× longer list.
  if (s.mark.size() != p_.size()) s.mark.assign(p_.size(), 0), s.stamp = 0;
  if (++s.stamp == 0) std::fill(s.mark.begin(), s.mark.end(), 0), s.stamp = 1;
  out.clear();
  for (std::uint32_t t : star_[v])
    for (std::uint32_t w : tets_[t])
      if (w != v && s.mark[w] != s.stamp) s.mark[w] = s.stamp, out.push_back(w);
  std::sort(out.begin(), out.end());
}

// Faces of v's star that hold v and no other tet: the boundary surface around v.
void CollapseMesh::boundary_faces(std::uint32_t v, std::vector<Face>& out) const {
  out.clear();
  thread_local std::vector<std::pair<Face, Face>> seen;  // (sorted key, face as in its tet)
  seen.clear();
  for (std::uint32_t t : star_[v]) {
    const auto& q = tets_[t];
    for (int k = 0; k < 4; ++k) {
      if (q[static_cast<std::size_t>(k)] == v) continue;
      // The face opposite vertex k holds v.
      Face face{};
      int m = 0;
      for (int j = 0; j < 4; ++j)
        if (j != k) face[static_cast<std::size_t>(m++)] = q[static_cast<std::size_t>(j)];
      Face key = face;
      std::sort(key.begin(), key.end());
      seen.emplace_back(key, face);
    }
  }
  std::sort(seen.begin(), seen.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  for (std::size_t i = 0; i < seen.size();) {
    std::size_t j = i + 1;
    while (j < seen.size() && seen[j].first == seen[i].first) ++j;
    if (j - i == 1) out.push_back(seen[i].second);
    i = j;
  }
}

double CollapseMesh::fit_magnitude(std::uint32_t v, const std::vector<std::uint32_t>& ring) const {
  const Vec3 g = deriv::sample_gradient(o_.gradient, p_, f_, v, ring);
  return std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
}

Candidate CollapseMesh::best(std::uint32_t a, Scratch& s) const {
  Candidate c;
  if (star_[a].empty()) return c;
  prepare(a, s);
  for (std::size_t i = 0; i < s.ring_a.size(); ++i) {
    const std::uint32_t b = s.ring_a[i];  // evaluate_prepared leaves ring_a and rings as they are
    const double cost = evaluate_prepared(a, b, s);
    if (cost < c.cost) c = {b, cost};
  }
  return c;
}

double CollapseMesh::evaluate(std::uint32_t a, std::uint32_t b, Scratch& s) const {
  prepare(a, s);
  return evaluate_prepared(a, b, s);
}

// What every collapse of a needs: its ring and its star's worst tet.
void CollapseMesh::prepare(std::uint32_t a, Scratch& s) const {
  s.ring_a = rings_[a];
  s.rings.resize(s.ring_a.size());
  for (std::size_t i = 0; i < s.ring_a.size(); ++i) s.rings[i] = &rings_[s.ring_a[i]];
  s.worst_before = 1;
  for (std::uint32_t t : star_[a]) s.worst_before = std::min(s.worst_before, tet_quality(tets_[t]));
}

double CollapseMesh::evaluate_prepared(std::uint32_t a, std::uint32_t b, Scratch& s) const {
  if (a == b || star_[a].empty() || star_[b].empty()) return kInvalid;
  // A boundary vertex moves only along the boundary, onto a boundary neighbour.
  if (boundary_[a] && !boundary_[b]) return kInvalid;
  const auto at = std::lower_bound(s.ring_a.begin(), s.ring_a.end(), b);
  if (at == s.ring_a.end() || *at != b) return kInvalid;
  const std::vector<std::uint32_t>& ring_b = *s.rings[static_cast<std::size_t>(at - s.ring_a.begin())];
  // Link condition (vertices): the common neighbours of a and b are exactly those of the
  // tets on the edge ab; otherwise the collapse pinches the mesh.
  s.link.clear();
  s.moved.clear();
  for (std::uint32_t t : star_[a]) {
    const auto& q = tets_[t];
    if (holds(q, b)) {
      for (std::uint32_t w : q)
        if (w != a && w != b) s.link.push_back(w);
    } else {
      auto m = q;
      for (auto& w : m)
        if (w == a) w = b;
      s.moved.push_back(m);
    }
  }
  sort_unique(s.link);
  s.common.clear();
  std::set_intersection(s.ring_a.begin(), s.ring_a.end(), ring_b.begin(), ring_b.end(),
                        std::back_inserter(s.common));
  if (s.common != s.link) return kInvalid;

  // Every tet a's star keeps turns the same way as before, and none falls below the
  // quality bound (or the star's worst tet, where that is lower already).
  const double bound = std::min(o_.min_quality, s.worst_before);
  std::size_t k = 0;
  for (std::uint32_t t : star_[a]) {
    if (holds(tets_[t], b)) continue;
    const auto& m = s.moved[k++];
    const double vol = signed_volume(m);
    if (orient_[t] > 0 ? !(vol > 0) : orient_[t] < 0 ? !(vol < 0) : vol == 0) return kInvalid;
    if (tet_quality(m) < bound) return kInvalid;
  }

  // The boundary: ab must be a boundary edge of a manifold surface, the surface's own link
  // condition must hold, no boundary face may flip, and the removed boundary points must
  // stay within the tolerance of the new surface.
  if (boundary_[a]) {
    boundary_faces(a, s.faces_a);
    boundary_faces(b, s.faces_b);
    s.bring_a.clear();
    s.bring_b.clear();
    std::uint32_t opposite[2] = {kNone, kNone};
    int on_edge = 0;
    for (const Face& f : s.faces_a) {
      for (std::uint32_t w : f)
        if (w != a) s.bring_a.push_back(w);
      if (holds(f, b)) {
        if (on_edge == 2) return kInvalid;
        for (std::uint32_t w : f)
          if (w != a && w != b) opposite[on_edge] = w;
        ++on_edge;
      }
    }
    if (on_edge != 2) return kInvalid;
    for (const Face& f : s.faces_b)
      for (std::uint32_t w : f)
        if (w != b) s.bring_b.push_back(w);
    sort_unique(s.bring_a);
    sort_unique(s.bring_b);
    s.common.clear();
    std::set_intersection(s.bring_a.begin(), s.bring_a.end(), s.bring_b.begin(), s.bring_b.end(),
                          std::back_inserter(s.common));
    std::uint32_t want[2] = {std::min(opposite[0], opposite[1]), std::max(opposite[0], opposite[1])};
    if (s.common.size() != 2 || s.common[0] != want[0] || s.common[1] != want[1]) return kInvalid;
    s.fan.clear();
    for (const Face& f : s.faces_a) {
      if (holds(f, b)) continue;
      Face g = f;
      for (auto& w : g)
        if (w == a) w = b;
      const Vec3 n0 = triangle_normal(p_[f[0]], p_[f[1]], p_[f[2]]);
      const Vec3 n1 = triangle_normal(p_[g[0]], p_[g[1]], p_[g[2]]);
      if (!(dot(n0, n1) > 0)) return kInvalid;
      s.fan.push_back(g);
    }
    for (const Face& f : s.faces_b)
      if (!holds(f, a)) s.fan.push_back(f);
    auto near_surface = [&](std::uint32_t x) {
      double d = kInvalid;
      for (const Face& f : s.fan) d = std::min(d, point_triangle_distance(p_[x], p_[f[0]], p_[f[1]], p_[f[2]]));
      return d <= tolerance_;
    };
    // a, and the boundary vertices removed before whose surface face is one of a's.
    if (!near_surface(a)) return kInvalid;
    for (const Face& f : s.faces_a)
      if (const auto it = on_surface_.find(sorted(f)); it != on_surface_.end())
        for (std::uint32_t x : it->second)
          if (!near_surface(x)) return kInvalid;
  }

  // f's error: at a and at every vertex removed before that lies in a's star (each is
  // kept with the tet that holds it, or the nearest one), the new tets' interpolant
  // against its original value. A star with no tet left (a moved onto a lone edge) has
  // nothing to interpolate with.
  if (s.moved.empty()) return kInvalid;
  double error = 0;
  auto error_at = [&](std::uint32_t x) {
    const auto [k, w] = locate(p_[x], s.moved, p_);
    const auto& m = s.moved[k];
    error = std::max(error, std::abs(interpolate(w, f_[m[0]], f_[m[1]], f_[m[2]], f_[m[3]]) - static_cast<double>(f_[x])));
  };
  error_at(a);
  for (std::uint32_t t : star_[a])
    for (std::uint32_t x : inside_[t]) error_at(x);
  double cost = error / value_range_;

  // The histogram: each neighbour of a refitted on its ring after the collapse (a gone, b
  // in). One that was in the zone must stay in it (METHODS.md §11). The cost: how much
  // farther the neighbours' samples move from where they were at the start, in coarse
  // bins of |∇f|, and how far a's coarse bin is short of its share of the samples left
  // (negative where it holds more), so that removals spread over the histogram as it is.
  const double bin_height = gradient_range_ / o_.cost_bins;
  double shift = 0;
  for (std::size_t i = 0; i < s.ring_a.size(); ++i) {
    const std::uint32_t v = s.ring_a[i];
    s.ring_v.clear();
    if (v == b) {
      std::set_union(s.ring_a.begin(), s.ring_a.end(), ring_b.begin(), ring_b.end(), std::back_inserter(s.ring_v));
      s.ring_v.erase(std::remove_if(s.ring_v.begin(), s.ring_v.end(), [&](std::uint32_t w) { return w == a || w == b; }),
                     s.ring_v.end());
    } else {
      for (std::uint32_t w : *s.rings[i])
        if (w != a) s.ring_v.push_back(w);
      s.ring_v.insert(std::lower_bound(s.ring_v.begin(), s.ring_v.end(), b), b);
      s.ring_v.erase(std::unique(s.ring_v.begin(), s.ring_v.end()), s.ring_v.end());
    }
    const double g = fit_magnitude(v, s.ring_v);
    if (in_zone_[v] && !zone_.contains(f_[v], g)) return kInvalid;
    shift += (std::abs(g - g0_[v]) - std::abs(static_cast<double>(gcur_[v]) - g0_[v])) / bin_height;
  }
  // The bin's shortage: how far below its share of the samples left it is (relative).
  const double share = share0_[bin_[a]] * static_cast<double>(samples_);
  const double shortage = (share - static_cast<double>(counts_[bin_[a]])) / std::max(share, 1.0);
  cost += o_.histogram_weight * shift + o_.balance_weight * shortage;
  if (in_zone_[a]) cost += o_.feature_weight;
  return cost;
}

void CollapseMesh::apply(std::uint32_t a, std::uint32_t b, std::vector<std::uint32_t>& touched) {
  // The boundary points on a's surface faces (and a) go to the nearest face of the new fan
  // around b: each removed boundary vertex stays with a face of the surface, within the
  // tolerance of it (evaluate checked).
  if (boundary_[a]) {
    std::vector<Face> faces_a, faces_b, fan;
    boundary_faces(a, faces_a);
    boundary_faces(b, faces_b);
    std::vector<std::uint32_t> points{a};
    for (const Face& f : faces_a) {
      if (const auto it = on_surface_.find(sorted(f)); it != on_surface_.end()) {
        points.insert(points.end(), it->second.begin(), it->second.end());
        on_surface_.erase(it);
      }
      if (holds(f, b)) continue;
      Face g = f;
      for (auto& w : g)
        if (w == a) w = b;
      fan.push_back(g);
    }
    for (const Face& f : faces_b)
      if (!holds(f, a)) fan.push_back(f);
    for (std::uint32_t x : points) {
      std::size_t nearest = 0;
      double d = kInvalid;
      for (std::size_t k = 0; k < fan.size(); ++k) {
        const double e = point_triangle_distance(p_[x], p_[fan[k][0]], p_[fan[k][1]], p_[fan[k][2]]);
        if (e < d) d = e, nearest = k;
      }
      on_surface_[sorted(fan[nearest])].push_back(x);
    }
  }
  const std::vector<std::uint32_t> star = star_[a];
  std::vector<std::uint32_t> points{a}, kept;
  std::vector<std::array<std::uint32_t, 4>> moved;
  for (std::uint32_t t : star) {
    auto& q = tets_[t];
    points.insert(points.end(), inside_[t].begin(), inside_[t].end());
    inside_[t].clear();
    if (holds(q, b)) {
      tet_alive_[t] = 0;
      --alive_tets_;
      for (std::uint32_t w : q)
        if (w != a) drop(star_[w], t);
    } else {
      for (auto& w : q)
        if (w == a) w = b;
      star_[b].push_back(t);
      kept.push_back(t);
      moved.push_back(q);
    }
  }
  star_[a].clear();
  // The removed vertices of the star go with the new tet that holds them (or the nearest).
  for (std::uint32_t x : points) inside_[kept[locate(p_[x], moved, p_).first]].push_back(x);
  --counts_[bin_[a]];
  --samples_;
  // The stars changed for b and a's neighbours (all of them b's now): their rings anew.
  ring(b, touched, scratch_);
  touched.push_back(b);
  rings_[a].clear();
  rings_[a].shrink_to_fit();
  for (std::uint32_t v : touched) {
    ring(v, rings_[v], scratch_);
    gcur_[v] = static_cast<float>(fit_magnitude(v, rings_[v]));
    const std::uint32_t to = bin_of(v, gcur_[v]);
    --counts_[bin_[v]], ++counts_[to];
    bin_[v] = to;
  }
}

std::uint32_t CollapseMesh::bin_of(std::uint32_t v, double g) const {
  const int n = o_.cost_bins;
  const double fx = (f_[v] - value_min_) / value_range_ * n, gy = g / gradient_range_ * n;
  const int x = std::isfinite(fx) ? static_cast<int>(std::clamp(fx, 0.0, n - 1.0)) : 0;
  const int y = std::isfinite(gy) ? static_cast<int>(std::clamp(gy, 0.0, n - 1.0)) : 0;
  return static_cast<std::uint32_t>(x + n * y);
}

double CollapseMesh::min_quality() const {
  double q = 1;
  for (std::size_t t = 0; t < tets_.size(); ++t)
    if (tet_alive_[t]) q = std::min(q, tet_quality(tets_[t]));
  return q;
}

void CollapseMesh::extract(SimplifyResult& r) const {
  std::vector<std::uint32_t> index(p_.size(), kNone);
  r.mesh = {};
  r.values.clear();
  r.kept.clear();
  r.removed.clear();
  for (std::size_t v = 0; v < p_.size(); ++v) {
    if (star_[v].empty()) continue;
    index[v] = static_cast<std::uint32_t>(r.kept.size());
    r.kept.push_back(static_cast<std::uint32_t>(v));
    r.mesh.points.push_back(p_[v]);
    r.values.push_back(f_[v]);
  }
  for (std::size_t t = 0; t < tets_.size(); ++t)
    if (tet_alive_[t])
      r.mesh.tets.push_back({index[tets_[t][0]], index[tets_[t][1]], index[tets_[t][2]], index[tets_[t][3]]});
  // Removed: every vertex collapsed away, each kept with a tet.
  for (const auto& list : inside_) r.removed.insert(r.removed.end(), list.begin(), list.end());
  std::sort(r.removed.begin(), r.removed.end());
}

}  // namespace volsig::simplify::detail
