// SPDX-License-Identifier: MIT
#pragma once
// Session's state, shared by the files of src/session/ (one concern each: session.cpp the
// document and the estimator, derived.cpp the cached channels, histograms.cpp,
// rendering.cpp, linking.cpp).
#include <map>
#include <memory>
#include <mutex>
#include <shared_mutex>
#include <string>
#include <vector>

#include "channel_cache.hpp"
#include "job_runner.hpp"
#include "point_locator.hpp"
#include "volsig/derivatives.hpp"
#include "volsig/error.hpp"
#include "volsig/neighbours.hpp"
#include "volsig/session.hpp"
#include "volsig/tf/bake.hpp"
#include "volsig/tf/document.hpp"

namespace volsig {

namespace session {

using Array = std::vector<float>;
using ArrayPtr = std::shared_ptr<const Array>;
// A step's values: the dataset's own buffer (possibly borrowed), or a smoothed copy.
using ValuesPtr = std::shared_ptr<const FloatBuffer>;

// ∇f of one step (world coordinates) and |∇f|.
struct GradientArrays {
  Array gx, gy, gz, gradmag;
  std::size_t degenerate = 0;  // mesh neighbourhoods solved by pseudo-inverse
  std::size_t widened = 0;     // mesh samples fitted on their ring instead of k-NN
};


}  // namespace session

struct Session::Impl {
  Impl(Dataset d, const SessionOptions& o);
  ~Impl();

  Dataset data;
  SessionOptions options;
  session::ChannelCache cache;

  // --- derived channels (derived.cpp); `job`, when given, is checked between stages ---
  session::ValuesPtr values(std::size_t step, const stats::EstimatorOptions& e,
                            detail::JobState* job = nullptr);
  std::shared_ptr<const session::GradientArrays> gradient(std::size_t step,
                                                          const stats::EstimatorOptions& e,
                                                          detail::JobState* job = nullptr);
  bool has_gradient(std::size_t step, const stats::EstimatorOptions& e);  // cached already
  session::ArrayPtr d2(std::size_t step, const stats::EstimatorOptions& e,
                       detail::JobState* job = nullptr);
  session::ArrayPtr cov(const stats::EstimatorOptions& e, detail::JobState* job = nullptr);
  // Session::derive's work (histograms.cpp), the request checked already.
  stats::DeriveResult derive(const stats::DeriveRequest& request, detail::JobState* job);
  std::shared_ptr<const deriv::Neighbours> neighbours(deriv::NeighbourhoodKind kind, std::size_t k);
  double mean_edge();
  // The channels a table needs, for a renderer.
  render::SampleChannels channels(std::size_t step, const stats::EstimatorOptions& e,
                                  const render::ChannelNeeds& needs, detail::JobState* job);
  // The renderer of a step for the given needs, cached with its channels.
  std::shared_ptr<const render::Renderer> renderer(std::size_t step, const stats::EstimatorOptions& e,
                                                   const render::ChannelNeeds& needs,
                                                   detail::JobState* job);

  // --- histograms (histograms.cpp, rendering.cpp) ---
  stats::HistogramResult histogram(const stats::HistogramRequest& r, detail::JobState* job);
  hist::Histogram histogram_over(const tf::Space& space, std::size_t step, detail::JobState* job);
  std::map<std::string, hist::Histogram> reduction_histograms(const tf::Document& doc,
                                                              const std::string& node,
                                                              std::size_t step, detail::JobState* job);

  // --- estimator and document (session.cpp) ---
  mutable std::mutex estimator_mutex;
  stats::EstimatorOptions estimator;
  std::shared_ptr<Job<bool>> warm_up;

  mutable std::shared_mutex document_mutex;  // editor, snapshot, revision
  std::unique_ptr<tf::Editor> editor;
  std::shared_ptr<const tf::Document> snapshot;
  std::uint64_t revision = 0;
  void notify(const Change& change);
  bool step_history(bool forward);  // undo (false) or redo (true)
  std::mutex subscribers_mutex;
  std::map<std::size_t, std::function<void(const Change&)>> subscribers;
  std::size_t next_subscriber = 1;

  // --- rendering (rendering.cpp) ---
  std::shared_ptr<const tf::Table> table(const RenderRequest& request, std::size_t step,
                                         const tf::Document& doc, detail::JobState* job);
  Frame render(const RenderRequest& request, Quality quality,
               const std::shared_ptr<std::atomic<bool>>& cancel, detail::JobState* job);
  // Installs `next` (a fresh flag when null) as the current render's flag and sets the
  // previous one: the render it belonged to stops within one tile.
  std::shared_ptr<std::atomic<bool>> supersede(std::uint64_t lane,
                                               std::shared_ptr<std::atomic<bool>> next = nullptr);
  std::size_t step_of(const RenderRequest& request) const;
  std::mutex bake_mutex;
  tf::BakeCache bake_cache;
  std::mutex render_mutex;
  std::map<std::uint64_t, std::shared_ptr<std::atomic<bool>>> current_render;  // by lane

  // --- linking (linking.cpp) ---
  std::vector<std::size_t> select(const render::Region& region, std::size_t step,
                                  const stats::EstimatorOptions& e);
  std::once_flag locator_once;
  std::unique_ptr<session::PointLocator> locator;
  std::once_flag mean_edge_once;
  double mean_edge_value = 0;

  // --- background jobs: the runner is destroyed first (it is declared last) ---
  // `state`, when given, is the job's (a render's cancellation flag can then be its own).
  template <class T>
  std::shared_ptr<Job<T>> start(std::function<T(detail::JobState&)> work,
                                std::shared_ptr<detail::JobState> state = nullptr);
  std::mutex live_mutex;
  std::vector<std::weak_ptr<detail::JobState>> live;  // cancelled when the session closes
  session::JobRunner runner;
};

template <class T>
std::shared_ptr<Job<T>> Session::Impl::start(std::function<T(detail::JobState&)> work,
                                             std::shared_ptr<detail::JobState> state) {
  if (!state) state = std::make_shared<detail::JobState>();
  auto promise = std::make_shared<std::promise<T>>();
  auto job = std::make_shared<Job<T>>(state, promise->get_future().share());
  {
    std::lock_guard lock(live_mutex);
    std::erase_if(live, [](const std::weak_ptr<detail::JobState>& w) { return w.expired(); });
    live.push_back(state);
  }
  runner.submit(
      [state, promise, work = std::move(work)] {
        try {
          state->check();
          T result = work(*state);
          state->report("done", 1.0);  // before the result, so a waiter sees it
          promise->set_value(std::move(result));
        } catch (...) {
          promise->set_exception(std::current_exception());
        }
      },
      [promise] { promise->set_exception(std::make_exception_ptr(Cancelled())); });
  return job;
}

}  // namespace volsig
