// SPDX-License-Identifier: MIT
// Histogram ↔ space linking in the session (METHODS.md §11): the samples of a histogram
// region, and the inverse, the sample under a pixel with its histogram bin.
//
// Pick (docs/SESSION.md): the ray of the pixel is marched at the render's step; at each
// point the nearest sample (grid node, or mesh point within one mean edge) is classified
// by the render's table and its opacity, corrected for the step, accumulated front to
// back; the pick is the sample where the accumulated opacity first reaches one half, the
// point a person sees as the surface under the cursor.
#include <algorithm>
#include <cmath>

#include "session_impl.hpp"
#include "volsig/error.hpp"

namespace volsig {


namespace {

bool gradmag_open(const render::Region& r) {
  return r.polygon.empty() && r.gradmag_min == -INFINITY && r.gradmag_max == INFINITY;
}

// Ray parameter interval inside axis-aligned bounds, or false when the ray misses them.
bool clip(const render::Ray& ray, const std::array<double, 6>& b, double& t0, double& t1) {
  t0 = 0;
  t1 = INFINITY;
  for (int a = 0; a < 3; ++a) {
    const double o = ray.origin[a], d = ray.direction[a];
    const double lo = b[2 * a], hi = b[2 * a + 1];
    if (d == 0) {
      if (o < lo || o > hi) return false;
      continue;
    }
    double ta = (lo - o) / d, tb = (hi - o) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 < t1;
}

// The grid node nearest p, or -1 outside the grid. Direction matrices are orthonormal
// (dataset validation), so world → index is the transpose, then the spacing.
std::int64_t nearest_node(const GridGeometry& g, const Vec3& p) {
  std::int64_t idx[3];
  for (int a = 0; a < 3; ++a) {
    double u = 0;
    for (int r = 0; r < 3; ++r) u += g.direction[3 * r + a] * (p[r] - g.origin[r]);
    idx[a] = std::llround(u / g.spacing[a]);
    if (idx[a] < 0 || idx[a] >= g.dims[a]) return -1;
  }
  return static_cast<std::int64_t>(g.index(idx[0], idx[1], idx[2]));
}

}  // namespace

std::vector<std::size_t> Session::Impl::select(const render::Region& region, std::size_t step,
                                               const stats::EstimatorOptions& e) {
  const session::ValuesPtr v = values(step, e);
  std::shared_ptr<const session::GradientArrays> g;
  if (!gradmag_open(region)) g = gradient(step, e);
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < v->size(); ++i)
    if (region.contains((*v)[i], g ? g->gradmag[i] : 0.0)) out.push_back(i);
  return out;
}

std::vector<std::size_t> Session::select(const render::Region& region, std::size_t step) {
  return impl_->select(region, step, estimator());
}

std::vector<Vec3> Session::positions(const std::vector<std::size_t>& samples) const {
  return render::sample_positions(impl_->data, samples);
}

std::optional<Pick> Session::pick(const RenderRequest& request, double px, double py,
                                  const hist::Histogram* histogram) {
  Impl& m = *impl_;
  const std::shared_ptr<const tf::Document> doc = document();
  const stats::EstimatorOptions e = estimator();
  const std::size_t step = m.step_of(request);
  const std::shared_ptr<const tf::Table> table = m.table(request, step, *doc, nullptr);
  render::ChannelNeeds needs = render::needs_for(*table, false);
  const auto caster = m.renderer(step, e, needs, nullptr);
  const render::SampleChannels& ch = caster->channels();
  const render::View view(request.camera, caster->bounds());
  const render::Ray ray = view.ray(px, py);
  double t0 = 0, t1 = 0;
  if (!clip(ray, caster->bounds(), t0, t1)) return std::nullopt;

  const double ds = request.step_length * caster->reference_length();
  if (!(ds > 0)) throw Error("", "render/step_length", "must be > 0");
  const bool grid = m.data.structured();
  double max_d2 = 0;
  if (!grid) {
    std::call_once(m.locator_once, [&] { m.locator = std::make_unique<session::PointLocator>(m.data.mesh().points); });
    max_d2 = m.mean_edge() * m.mean_edge();
  }
  const std::vector<const FloatBuffer*> axis_channel = [&] {
    std::vector<const FloatBuffer*> c;
    for (const tf::SpaceAxis& a : table->axes) c.push_back(ch.channel(a.quantity));
    return c;
  }();
  double accumulated = 0;
  for (double t = t0 + 0.5 * ds; t < t1; t += ds) {
    const Vec3 p{ray.origin[0] + t * ray.direction[0], ray.origin[1] + t * ray.direction[1],
                 ray.origin[2] + t * ray.direction[2]};
    std::int64_t s = -1;
    if (grid) {
      s = nearest_node(m.data.grid(), p);
    } else {
      const auto [i, d2] = m.locator->nearest(p);
      if (d2 <= max_d2) s = i;
    }
    if (s < 0) continue;
    const auto at = [&](std::size_t a) {
      return a < axis_channel.size() ? static_cast<double>((*axis_channel[a])[static_cast<std::size_t>(s)]) : 0.0;
    };
    const double alpha = std::clamp(static_cast<double>(table->lookup(at(0), at(1), at(2)).a), 0.0, 1.0);
    // α of one reference step (render.hpp), corrected for this step (METHODS.md §8).
    accumulated += (1 - accumulated) * (1 - std::pow(1 - alpha, request.step_length));
    if (accumulated < 0.5) continue;

    Pick pick;
    pick.sample = static_cast<std::size_t>(s);
    pick.position = render::sample_positions(m.data, {pick.sample}).front();
    pick.depth = t;
    pick.value = (*m.values(step, e))[pick.sample];
    const auto g = m.gradient(step, e);
    pick.gradmag = g->gradmag[pick.sample];
    if (histogram) {
      const auto quantity_at = [&](Quantity q) -> double {
        switch (q) {
          case Quantity::value: return pick.value;
          case Quantity::gradmag: return pick.gradmag;
          case Quantity::d2: return (*m.d2(step, e))[pick.sample];
          case Quantity::cov: return (*m.cov(e))[pick.sample];
          case Quantity::time: return static_cast<double>(step);
        }
        return NAN;
      };
      const auto& axes = histogram->axes;
      if (!axes.empty()) pick.bin_x = axes[0].bin(quantity_at(axes[0].quantity));
      if (axes.size() > 1) pick.bin_y = axes[1].bin(quantity_at(axes[1].quantity));
    }
    return pick;
  }
  return std::nullopt;
}

}  // namespace volsig
