// SPDX-License-Identifier: MIT
// Session renders (docs/SESSION.md): the snapshot of the document baked through the bake
// cache (only changed nodes are re-baked), the cached renderer of the step, and a
// cancellation flag per render that the next render sets (render.hpp: checked per tile).
#include "session_impl.hpp"
#include "volsig/error.hpp"
#include "volsig/scene.hpp"
#include "volsig/tf/histogram.hpp"

namespace volsig {

std::shared_ptr<std::atomic<bool>> Session::Impl::supersede(std::uint64_t lane,
                                                            std::shared_ptr<std::atomic<bool>> next) {
  if (!next) next = std::make_shared<std::atomic<bool>>(false);
  if (lane == RenderRequest::kOwnLane) return next;
  std::lock_guard lock(render_mutex);
  auto& current = current_render[lane];
  if (current) current->store(true);
  current = next;
  return next;
}

std::size_t Session::Impl::step_of(const RenderRequest& r) const {
  if (r.step) {
    if (*r.step >= data.steps.size())
      throw Error(data.source, "render/step", "expected a step below " + std::to_string(data.steps.size()));
    return *r.step;
  }
  if (r.time && data.steps.size() > 1) return render::step_at(data, *r.time);
  return 0;
}

std::shared_ptr<const tf::Table> Session::Impl::table(const RenderRequest& r, std::size_t step,
                                                      const tf::Document& doc, detail::JobState* job) {
  const std::string node = r.node.empty() ? doc.output : r.node;
  tf::BakeRequest bake;
  bake.node = node;
  bake.time = r.time;
  if (r.table_size > 0) bake.size.assign(static_cast<std::size_t>(doc.space_of(node).dims()), r.table_size);
  bake.histograms = reduction_histograms(doc, node, step, job);
  std::lock_guard lock(bake_mutex);
  return std::make_shared<const tf::Table>(tf::bake(doc, bake, &bake_cache));
}

// Reductions weigh by the counts of this step's histogram over the member's space, with
// the current estimator.
std::map<std::string, hist::Histogram> Session::Impl::reduction_histograms(const tf::Document& doc,
                                                                           const std::string& node,
                                                                           std::size_t step,
                                                                           detail::JobState* job) {
  std::map<std::string, hist::Histogram> out;
  for (const std::string& id : tf::reduction_spaces(doc, node)) {
    const tf::Space* space = doc.find_space(id);
    if (!space) throw Error("", "tf/spaces", "unknown space '" + id + "'");
    out.emplace(id, histogram_over(*space, step, job));
  }
  return out;
}

hist::Histogram Session::Impl::histogram_over(const tf::Space& space, std::size_t step, detail::JobState* job) {
  stats::HistogramRequest base;
  {
    std::lock_guard lock(estimator_mutex);
    base.estimator = estimator;
  }
  base.time_step = step;
  try {
    return histogram(tf::request_over(space, base), job).histogram;
  } catch (const Error& e) {
    // Say which space asked: the request's fields mean little to whoever drew the TF.
    throw Error(e.file(), "tf/spaces/" + space.id, e.detail());
  }
}

hist::Histogram Session::histogram_over(const tf::Space& space, std::size_t step) {
  return impl_->histogram_over(space, step, nullptr);
}

std::map<std::string, hist::Histogram> Session::reduction_histograms(const tf::Document& doc,
                                                                     const std::string& node,
                                                                     std::size_t step) {
  return impl_->reduction_histograms(doc, node.empty() ? doc.output : node, step, nullptr);
}

render::RenderOptions render_options(const RenderRequest& r, Quality quality) {
  render::RenderOptions o;
  o.camera = r.camera;
  o.step = r.step_length;
  o.lighting.enabled = r.shading;
  o.jitter = r.jitter;
  o.threads = r.threads;
  o.subsample = quality == Quality::preview ? r.preview_subsample : 1;
  return o;
}

Frame Session::Impl::render(const RenderRequest& r, Quality quality,
                            const std::shared_ptr<std::atomic<bool>>& cancel, detail::JobState* job) {
  std::shared_ptr<const tf::Document> doc;
  Frame f;
  {
    std::shared_lock lock(document_mutex);
    doc = snapshot;
    f.revision = revision;
  }
  stats::EstimatorOptions e;
  {
    std::lock_guard lock(estimator_mutex);
    e = estimator;
  }
  f.step = step_of(r);
  f.quality = quality;
  const auto cancelled = [&] {
    if (cancel->load() || (job && job->cancelled.load())) throw Cancelled();
  };
  const std::shared_ptr<const tf::Table> tbl = table(r, f.step, *doc, job);
  cancelled();
  render::ChannelNeeds needs = render::needs_for(*tbl, r.shading);
  if (r.highlight) needs.gradient = true;  // regions are over value × |∇f|
  const std::shared_ptr<const render::Renderer> caster = renderer(f.step, e, needs, job);
  cancelled();
  if (job) job->report("rendering", quality == Quality::preview ? 0.7 : 0.8);
  render::RenderOptions o = render_options(r, quality);
  o.cancel = cancel.get();
  f.image = caster->render(*tbl, o, &f.stats);
  if (r.highlight) {
    const std::vector<std::size_t> samples = select(*r.highlight, f.step, e);
    const render::View view(o.camera, caster->bounds());
    f.highlighted = render::draw_highlight(f.image, view, render::sample_positions(data, samples),
                                           r.highlight_style);
  }
  return f;
}

Frame Session::render(const RenderRequest& request, Quality quality) {
  return impl_->render(request, quality, impl_->supersede(request.lane), nullptr);
}

RenderClaim Session::claim_lane(std::uint64_t lane) { return {impl_->supersede(lane)}; }

Frame Session::render(const RenderRequest& request, Quality quality, const RenderClaim& claim) {
  if (!claim.cancelled) throw Error("", "render/claim", "expected a claim from claim_lane()");
  return impl_->render(request, quality, claim.cancelled, nullptr);
}

std::shared_ptr<Job<Frame>> Session::render_job(const RenderRequest& request,
                                                std::function<void(const Frame&)> on_frame) {
  Impl* impl = impl_.get();
  // The job's own flag is the render's: Job::cancel() and a newer render both stop it.
  auto state = std::make_shared<detail::JobState>();
  std::shared_ptr<std::atomic<bool>> cancel = impl->supersede(request.lane, {state, &state->cancelled});
  return impl->start<Frame>(
      [impl, request, cancel, on_frame](detail::JobState& job) {
        Frame preview = impl->render(request, Quality::preview, cancel, &job);
        if (on_frame) on_frame(preview);
        Frame full = impl->render(request, Quality::full, cancel, &job);
        if (on_frame) on_frame(full);
        return full;
      },
      state);
}

std::shared_ptr<const tf::Table> Session::table(const RenderRequest& request) {
  std::shared_ptr<const tf::Document> doc = document();
  return impl_->table(request, impl_->step_of(request), *doc, nullptr);
}

std::uint64_t Session::bakes() const {
  std::lock_guard lock(impl_->bake_mutex);
  return impl_->bake_cache.misses();
}

}  // namespace volsig
