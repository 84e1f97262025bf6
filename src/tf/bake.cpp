// SPDX-License-Identifier: MIT
// Baking a TF document node into an RGBA table (METHODS.md §7). Every node is evaluated
// at a grid of coordinates (one coordinate list per axis, x fastest), not by resampling
// tables, so each step is exact where it can be:
// - the range map warps the value coordinates before anything is looked up;
// - a member over fewer axes (extrusion) is evaluated at the matching coordinates only;
// - a member over more axes (reduction) is baked at its own space's bins, where the
//   histogram counts live, reduced with those counts, and then looked up (multilinear,
//   clamped) at the target coordinates;
// - key-frames blend the two keys' values at the same (warped) coordinates.
// Each output entry is computed on its own, so the result is the same for any thread
// count. With a BakeCache, each node's values at a grid are looked up by content before
// they are computed (bake_cache.hpp), so after an edit only the edited node and the
// ensembles above it are evaluated again.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <variant>

#include "bake_cache.hpp"
#include "volsig/error.hpp"
#include "volsig/tf/bake.hpp"

namespace volsig::tf {

namespace {

constexpr std::size_t kParallelMin = std::size_t{1} << 14;  // entries: below, threads don't pay
constexpr double kRangeTolerance = 1e-9;  // relative: histogram and space ranges must agree

// Coordinates of the entries of a table-to-be, per axis, and what each axis measures.
struct Grid {
  std::vector<Quantity> q;
  std::vector<std::vector<double>> c;
  int dims() const { return static_cast<int>(q.size()); }
  std::size_t size() const {
    std::size_t n = 1;
    for (const auto& v : c) n *= v.size();
    return n;
  }
  // The coordinates of flat entry i (x fastest); unused axes are 0.
  void point(std::size_t i, double* p) const {
    for (int a = 0; a < 3; ++a) p[a] = 0;
    for (int a = 0; a < dims(); ++a) {
      const std::size_t n = c[a].size();
      p[a] = c[a][i % n];
      i /= n;
    }
  }
};
using Values = std::vector<Rgba>;

// Runs f(begin, end) over [0, n); in parallel when large.
template <class F>
void for_range(std::size_t n, const F& f) {
  if (n < kParallelMin) {
    f(std::size_t{0}, n);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096),
                    [&](const tbb::blocked_range<std::size_t>& r) { f(r.begin(), r.end()); });
}

// Entry centres of an axis split into n entries, as histogram bin centres.
std::vector<double> centres(const SpaceAxis& a, int n) {
  std::vector<double> c(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) c[static_cast<std::size_t>(i)] = a.min + (i + 0.5) * (a.max - a.min) / n;
  return c;
}

Grid grid_of(const std::vector<SpaceAxis>& axes) {
  Grid g;
  for (const auto& a : axes) {
    g.q.push_back(a.quantity);
    g.c.push_back(centres(a, a.bins));
  }
  return g;
}

int find_axis(const std::vector<Quantity>& qs, Quantity q) {
  const auto it = std::find(qs.begin(), qs.end(), q);
  return it == qs.end() ? -1 : static_cast<int>(it - qs.begin());
}

std::vector<Quantity> quantities(const Space& s) {
  std::vector<Quantity> qs;
  for (const auto& a : s.axes) qs.push_back(a.quantity);
  return qs;
}

std::string kind_of(const std::vector<Quantity>& qs) {
  std::string out;
  for (const Quantity q : qs) out += (out.empty() ? "" : "-") + std::string(quantity_name(q));
  return out;
}

// The range map as a warp of the value coordinates (axis 0): v → x over the value axis
// of the baked node's space → y = f(x) → v' in the same units (METHODS.md §7).
Grid warp(Grid g, const RangeMap& m, const SpaceAxis& value_axis) {
  if (m.kind == RangeMap::Kind::identity) return g;
  const double lo = value_axis.min, span = value_axis.max - value_axis.min;
  if (span == 0) return g;
  for (double& v : g.c[0]) v = lo + m.apply((v - lo) / span) * span;
  return g;
}

// Who asks for a node: for error messages, a sentence and a JSON path.
struct Asker {
  std::string what, field;
};

class Baker {
 public:
  Baker(const Document& doc, const BakeRequest& req, detail::BakeStore* cache)
      : doc_(doc), req_(req), cache_(cache), keys_(doc, req) {}

  // `node` at the coordinates of `g`, with extrusion or reduction to g's quantities.
  Values evaluate(const std::string& node, const Grid& g, const Asker& asker);
  // `node` at a grid over exactly its own space's axes, in their order.
  Values native(const std::string& node, const Grid& g);
  Values timeline(const Grid& g, const Space& s);

 private:
  Values tf_values(const TransferFunction& tf, const Space& s, const Grid& g) const;
  Values ensemble_values(const Ensemble& e, const Grid& g);
  Values reduce(const std::string& node, const Space& s, const Grid& g, const Asker& asker);
  const hist::Histogram& histogram_for(const Space& s, const Asker& asker) const;

  const Document& doc_;
  const BakeRequest& req_;
  detail::BakeStore* cache_;  // nullptr: no cache
  detail::BakeKeys keys_;
  std::vector<std::string> stack_;  // nodes being evaluated: seeing one again is a cycle
};

Values Baker::evaluate(const std::string& node, const Grid& g, const Asker& asker) {
  if (!doc_.find_tf(node) && !doc_.find_ensemble(node))
    throw Error("", asker.field, asker.what + ": no TF or ensemble has this id");
  const Space& s = doc_.space_of(node);
  std::vector<int> pos(s.axes.size());
  bool subset = true;
  for (std::size_t a = 0; a < s.axes.size(); ++a) {
    pos[a] = find_axis(g.q, s.axes[a].quantity);
    subset = subset && pos[a] >= 0;
  }
  if (!subset) {
    const auto sq = quantities(s);
    for (const Quantity q : g.q)
      if (find_axis(sq, q) < 0)
        throw Error("", asker.field,
                    asker.what + ": space '" + s.id + "' (" + s.kind() +
                        ") neither extrudes nor reduces to " + kind_of(g.q));
    return reduce(node, s, g, asker);
  }
  // Extrusion: evaluate over the node's own axes only, then replicate.
  Grid sub;
  bool same = s.axes.size() == g.q.size();
  for (std::size_t a = 0; a < s.axes.size(); ++a) {
    sub.q.push_back(g.q[pos[a]]);
    sub.c.push_back(g.c[pos[a]]);
    same = same && pos[a] == static_cast<int>(a);
  }
  Values v = native(node, sub);
  if (same) return v;
  Values out(g.size());
  for_range(out.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      std::size_t idx[3] = {0, 0, 0}, rest = i;
      for (int a = 0; a < g.dims(); ++a) {
        idx[a] = rest % g.c[a].size();
        rest /= g.c[a].size();
      }
      std::size_t flat = 0, stride = 1;
      for (std::size_t a = 0; a < pos.size(); ++a) {
        flat += idx[pos[a]] * stride;
        stride *= sub.c[a].size();
      }
      out[i] = v[flat];
    }
  });
  return out;
}

Values Baker::native(const std::string& node, const Grid& g) {
  if (std::find(stack_.begin(), stack_.end(), node) != stack_.end())
    throw Error("", node, "ensemble cycle: '" + node + "' contains itself");
  const TransferFunction* tf = doc_.find_tf(node);
  const Ensemble* e = tf != nullptr ? nullptr : doc_.find_ensemble(node);
  if (tf == nullptr && e == nullptr) throw Error("", node, "no TF or ensemble has this id");
  Values v;
  std::string key;
  if (cache_ != nullptr) {
    key = keys_.key(node, g.c);
    if (cache_->find(key, v)) return v;
  }
  stack_.push_back(node);
  v = tf != nullptr ? tf_values(*tf, doc_.space_of(node), g) : ensemble_values(*e, g);
  stack_.pop_back();
  if (cache_ != nullptr) cache_->insert(std::move(key), v);
  return v;
}

Values Baker::tf_values(const TransferFunction& tf, const Space& s, const Grid& g) const {
  Values out(g.size());
  const auto fill = [&](const auto& eval) {
    for_range(out.size(), [&](std::size_t b, std::size_t e) {
      double p[3];
      for (std::size_t i = b; i < e; ++i) {
        g.point(i, p);
        out[i] = eval(p);
      }
    });
  };
  if (const auto* c = std::get_if<Curve1D>(&tf.body)) {
    fill([&](const double* p) { return c->at(p[0]); });
  } else if (const auto* w = std::get_if<WidgetSet>(&tf.body)) {
    if (s.dims() < 2)
      throw Error("", tf.id, "widgets need a 2D or 3D space, not '" + s.kind() + "'");
    fill([&](const double* p) { return w->at(p, s.dims()); });
  } else {
    // Samples at the space's bin centres are a table over the space's axes.
    Table t;
    t.axes = s.axes;
    t.rgba = std::get<SampledTF>(tf.body).values;
    std::size_t n = 1;
    for (const auto& a : s.axes) n *= static_cast<std::size_t>(std::max(a.bins, 0));
    if (t.rgba.size() != n || n == 0)
      throw Error("", tf.id,
                  "has " + std::to_string(t.rgba.size()) + " samples; its space's bins need " +
                      std::to_string(n));
    fill([&](const double* p) { return t.lookup(p[0], p[1], p[2]); });
  }
  return out;
}

Values Baker::ensemble_values(const Ensemble& e, const Grid& g) {
  const auto index = static_cast<std::size_t>(&e - doc_.ensembles.data());
  Values acc(g.size());
  for (std::size_t m = 0; m < e.members.size(); ++m) {
    const Member& mem = e.members[m];
    const Asker asker{"ensemble '" + e.id + "', member '" + mem.ref + "'",
                      "ensembles[" + std::to_string(index) + "].members[" + std::to_string(m) + "]"};
    const Values v = evaluate(mem.ref, g, asker);
    for_range(acc.size(), [&](std::size_t b, std::size_t end) {
      for (std::size_t i = b; i < end; ++i) {
        const Rgba w = weighted(v[i], mem.weight);
        acc[i] = m == 0 ? w : combine(mem.op, acc[i], w);  // left to right, clamped per step
      }
    });
  }
  // A lone member with weight > 1 never went through combine(): clamp so that every
  // table stays within [0, 1] (a no-op after any combine).
  if (e.members.size() == 1)
    for (Rgba& c : acc) c = combine(Operator::max, c, Rgba{});
  return acc;
}

const hist::Histogram& Baker::histogram_for(const Space& s, const Asker& asker) const {
  const auto it = req_.histograms.find(s.id);
  if (it == req_.histograms.end())
    throw Error("", asker.field,
                asker.what + " needs the histogram of space '" + s.id +
                    "' (pass --histogram-of FILE)");
  const hist::Histogram& h = it->second;
  const std::string field = "histogram of space '" + s.id + "'";
  if (h.axes.size() != s.axes.size())
    throw Error("", field,
                "has " + std::to_string(h.axes.size()) + " axes; the space has " +
                    std::to_string(s.axes.size()) + " (" + s.kind() + ")");
  const auto close = [](double a, double b, double span) {
    return std::abs(a - b) <= kRangeTolerance * std::max({std::abs(a), std::abs(b), span});
  };
  std::size_t n = 1;
  for (std::size_t a = 0; a < s.axes.size(); ++a) {
    const SpaceAxis& want = s.axes[a];
    const hist::Axis& got = h.axes[a];
    const std::string axis = "axis " + std::to_string(a) + " ";
    const std::string got_name = quantity_name(got.quantity);
    if (got.quantity != want.quantity)
      throw Error("", field,
                  axis + "is '" + got_name + "'; the space wants '" + quantity_name(want.quantity) +
                      "'");
    if (got.bins != want.bins)
      throw Error("", field,
                  axis + "(" + got_name + ") has " + std::to_string(got.bins) +
                      " bins; the space has " + std::to_string(want.bins));
    const double span = std::abs(want.max - want.min);
    if (!close(got.min, want.min, span) || !close(got.max, want.max, span))
      throw Error("", field,
                  axis + "(" + got_name + ") covers [" + std::to_string(got.min) + ", " +
                      std::to_string(got.max) + "]; the space covers [" +
                      std::to_string(want.min) + ", " + std::to_string(want.max) + "]");
    n *= static_cast<std::size_t>(got.bins);
  }
  if (h.counts.size() != n)
    throw Error("", field, "has " + std::to_string(h.counts.size()) + " counts, not " +
                               std::to_string(n));
  return h;
}

// METHODS.md §7 dimensional reduction: T_red(rest) = Σ_extra T·H / Σ_extra H per colour
// channel and opacity, at the space's own bins; 0 where no sample fell (nothing to show).
// `t` holds the member at every bin of `s`; `kept[a]` is the axis of s behind axis a of
// the reduced table.
Table reduce_by_counts(const Space& s, const Values& t, const hist::Histogram& h,
                       const std::vector<int>& kept) {
  std::vector<SpaceAxis> axes;
  for (const int k : kept) axes.push_back(s.axes[static_cast<std::size_t>(k)]);
  Table red = make_table(axes);
  std::vector<double> sum(red.rgba.size() * 4, 0.0), weight(red.rgba.size(), 0.0);
  for (std::size_t i = 0; i < t.size(); ++i) {  // serial: a fixed summation order
    const double c = static_cast<double>(h.counts[i]);
    if (c == 0) continue;
    std::size_t idx[3] = {0, 0, 0}, rest = i;
    for (std::size_t a = 0; a < s.axes.size(); ++a) {
      idx[a] = rest % static_cast<std::size_t>(s.axes[a].bins);
      rest /= static_cast<std::size_t>(s.axes[a].bins);
    }
    std::size_t flat = 0, stride = 1;
    for (std::size_t a = 0; a < kept.size(); ++a) {
      flat += idx[kept[a]] * stride;
      stride *= static_cast<std::size_t>(axes[a].bins);
    }
    sum[4 * flat + 0] += c * t[i].r;
    sum[4 * flat + 1] += c * t[i].g;
    sum[4 * flat + 2] += c * t[i].b;
    sum[4 * flat + 3] += c * t[i].a;
    weight[flat] += c;
  }
  for (std::size_t j = 0; j < red.rgba.size(); ++j) {
    const double w = weight[j];
    if (w == 0) continue;
    red.rgba[j] = Rgba{static_cast<float>(sum[4 * j] / w), static_cast<float>(sum[4 * j + 1] / w),
                       static_cast<float>(sum[4 * j + 2] / w), static_cast<float>(sum[4 * j + 3] / w)};
  }
  return red;
}

// Bakes `node` at its own space's bins, reduces it to g's axes and looks the reduced
// table up (multilinear, clamped) at g's coordinates.
Values Baker::reduce(const std::string& node, const Space& s, const Grid& g, const Asker& asker) {
  const hist::Histogram& h = histogram_for(s, asker);
  make_table(s.axes);  // the member's own table must respect the size limits too
  const Values t = native(node, grid_of(s.axes));
  const auto sq = quantities(s);
  std::vector<int> kept;  // the target's axes, in its order
  for (const Quantity q : g.q) kept.push_back(find_axis(sq, q));
  const Table red = reduce_by_counts(s, t, h, kept);
  Values out(g.size());
  for_range(out.size(), [&](std::size_t b, std::size_t e) {
    double p[3];
    for (std::size_t i = b; i < e; ++i) {
      g.point(i, p);
      out[i] = red.lookup(p[0], p[1], p[2]);
    }
  });
  return out;
}

// Key-frames (METHODS.md §7): between keys k and k + 1, w = curve_k(s) blends both the
// keys' values and their range maps; before the first key the first holds, after the
// last the last.
Values Baker::timeline(const Grid& g, const Space& s) {
  const Timeline& tl = *doc_.timeline;
  if (tl.keys.empty()) throw Error("", "timeline.keys", "the timeline has no keys");
  const double t = req_.time.value_or(tl.keys.front().time);
  std::size_t k0 = 0, k1 = 0;
  double w = 0;
  if (t >= tl.keys.back().time) {
    k0 = k1 = tl.keys.size() - 1;
  } else if (t > tl.keys.front().time) {
    while (!(t < tl.keys[k0 + 1].time)) ++k0;
    k1 = k0 + 1;
    if (tl.curves.size() != tl.keys.size() - 1)
      throw Error("", "timeline.curves", "needs one curve per pair of consecutive keys");
    const double span = tl.keys[k1].time - tl.keys[k0].time;
    w = tl.curves[k0]((t - tl.keys[k0].time) / span);
  }
  const auto map_of = [&](std::size_t k) {
    if (tl.keys[k].range_map) return *tl.keys[k].range_map;
    return doc_.range_map.value_or(RangeMap{});
  };
  Grid at = g;
  if (req_.apply_range_map) {
    const RangeMap m = w == 0 ? map_of(k0) : w == 1 ? map_of(k1) : blend(map_of(k0), map_of(k1), w);
    at = warp(std::move(at), m, s.axes[0]);
  }
  const auto key_values = [&](std::size_t k) {
    return evaluate(tl.keys[k].ref, at,
                    Asker{"timeline key " + std::to_string(k) + " ('" + tl.keys[k].ref + "')",
                          "timeline.keys[" + std::to_string(k) + "]"});
  };
  if (w == 0) return key_values(k0);
  if (w == 1) return key_values(k1);
  Values a = key_values(k0);
  const Values b = key_values(k1);
  const auto wf = static_cast<float>(w);
  for_range(a.size(), [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i)
      a[i] = Rgba{(1 - wf) * a[i].r + wf * b[i].r, (1 - wf) * a[i].g + wf * b[i].g,
                  (1 - wf) * a[i].b + wf * b[i].b, (1 - wf) * a[i].a + wf * b[i].a};
  });
  return a;
}

bool is_timeline(const Document& doc, std::string_view node) {
  return node == kTimelineId && doc.timeline && !doc.find_tf(node) && !doc.find_ensemble(node);
}

// reduction_spaces: walks the nodes as Baker does, collecting the reduced spaces.
void collect(const Document& doc, const std::string& node, const std::vector<Quantity>& target,
             std::vector<std::string>& stack, std::vector<std::string>& out) {
  if (std::find(stack.begin(), stack.end(), node) != stack.end())
    throw Error("", node, "ensemble cycle: '" + node + "' contains itself");
  const Space& s = doc.space_of(node);
  const auto sq = quantities(s);
  bool subset = true;
  for (const Quantity q : sq) subset = subset && find_axis(target, q) >= 0;
  if (!subset && std::find(out.begin(), out.end(), s.id) == out.end()) out.push_back(s.id);
  if (const Ensemble* e = doc.find_ensemble(node)) {
    stack.push_back(node);
    for (const Member& m : e->members) collect(doc, m.ref, sq, stack, out);
    stack.pop_back();
  }
}

}  // namespace

Table bake(const Document& doc, const BakeRequest& request) { return bake(doc, request, nullptr); }

Table bake(const Document& doc, const BakeRequest& request, BakeCache* cache) {
  const std::string node = request.node.empty() ? doc.output : request.node;
  if (node.empty())
    throw Error("", "node", "nothing to bake: no node given and the document has no output");
  const Space& s = doc.space_of(node);
  std::vector<SpaceAxis> axes = s.axes;
  if (!request.size.empty()) {
    if (request.size.size() != axes.size())
      throw Error("", "size",
                  "gives " + std::to_string(request.size.size()) + " sizes for the " +
                      std::to_string(axes.size()) + " axes of space '" + s.id + "'");
    for (std::size_t a = 0; a < axes.size(); ++a) axes[a].bins = request.size[a];
  }
  Table table = make_table(std::move(axes));
  const Grid g = grid_of(table.axes);
  Baker baker(doc, request, cache != nullptr ? cache->store_.get() : nullptr);
  if (is_timeline(doc, node)) {
    table.rgba = baker.timeline(g, s);
  } else if (request.apply_range_map && doc.range_map) {
    table.rgba = baker.native(node, warp(g, *doc.range_map, s.axes[0]));
  } else {
    table.rgba = baker.native(node, g);
  }
  return table;
}

std::vector<std::string> reduction_spaces(const Document& doc, std::string_view node) {
  const std::string id(node.empty() ? std::string_view(doc.output) : node);
  const auto target = quantities(doc.space_of(id));
  std::vector<std::string> found, stack;
  if (is_timeline(doc, id)) {
    for (const Key& k : doc.timeline->keys) collect(doc, k.ref, target, stack, found);
  } else {
    collect(doc, id, target, stack, found);
  }
  std::vector<std::string> ordered;  // document order
  for (const Space& s : doc.spaces)
    if (std::find(found.begin(), found.end(), s.id) != found.end()) ordered.push_back(s.id);
  return ordered;
}

}  // namespace volsig::tf
