// SPDX-License-Identifier: MIT
#pragma once
// The design session: one dataset opened once, with everything derived from it kept, for
// the clients that stand on the library (the CLI, the browser designer's server, Python).
// docs/SESSION.md tells how it is organised; docs/ARCHITECTURE.md where it sits.
//
// - Derived channels (smoothed values, ∇f and |∇f|, f'', CoV, mesh neighbourhoods, ready
//   renderers) are cached, keyed by what they depend on (step, estimator settings), within
//   a memory budget; the least recently used entry goes first (memory_report()).
// - Histograms of every kind come from the cache (histogram()); histogram_job() runs one
//   in the background with progress and cancellation; set_estimator() starts computing
//   the new derivatives at once.
// - The TF document is edited by JSON Patch operations with undo/redo; subscribers hear
//   of every change. Readers get an immutable snapshot, so a render never blocks an edit.
// - Renders are cancellable: a newer render cancels an older one within one tile; a
//   progressive render delivers a subsampled frame first. Tables are re-baked only for
//   the TF nodes an edit changed (tf::BakeCache).
// - Linking: the samples of a histogram region (highlight) and the sample under a pixel
//   (pick) with its histogram bin.
// Thread safety: any method may be called from any thread. Document edits are serialised
// (one writer); histograms and renders read snapshots (many readers).
#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "volsig/arcs.hpp"
#include "volsig/dataset.hpp"
#include "volsig/highlight.hpp"
#include "volsig/io.hpp"
#include "volsig/render.hpp"
#include "volsig/statistics.hpp"
#include "volsig/tf.hpp"

namespace volsig {

struct SessionOptions {
  // Bytes the cache of derived channels may hold; 0: half of the machine's memory.
  std::uint64_t memory_budget = 0;
  int job_threads = 2;  // background jobs at once (each hands its loops to oneTBB)
  // set_estimator() starts computing the first step's ∇f in the background (the designer
  // shows it next); a batch command that may not need ∇f turns this off.
  bool warm_up = true;
};

// Where a background job stands.
struct Progress {
  std::string stage;    // "smoothing", "derivatives", "histogram", "channels", "rendering"
  double fraction = 0;  // of the whole job, in [0, 1]
};

namespace detail {
// Shared by a job and its handle: the progress it reports and the flag that cancels it.
struct JobState {
  mutable std::mutex mutex;
  Progress progress;
  std::atomic<bool> cancelled{false};
  void report(std::string stage, double fraction);
  void check() const;  // throws volsig::Cancelled once cancelled
};
}  // namespace detail

// A background job's handle: progress, cancellation and the result (get() waits and
// rethrows the job's volsig::Error, or volsig::Cancelled when it was cancelled).
template <class T>
class Job {
 public:
  Job(std::shared_ptr<detail::JobState> state, std::shared_future<T> result)
      : state_(std::move(state)), result_(std::move(result)) {}
  Progress progress() const {
    std::lock_guard lock(state_->mutex);
    return state_->progress;
  }
  void cancel() { state_->cancelled = true; }
  bool ready() const {
    return result_.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
  }
  const T& get() const { return result_.get(); }

 private:
  std::shared_ptr<detail::JobState> state_;
  std::shared_future<T> result_;
};

// The cache of derived channels, as the session reports it.
struct MemoryReport {
  std::uint64_t budget = 0;     // bytes
  std::uint64_t used = 0;       // bytes held by cached entries
  std::uint64_t dataset = 0;    // bytes of the dataset's own arrays (not in the budget)
  std::size_t entries = 0;
  std::uint64_t hits = 0, misses = 0, evictions = 0;
};

// One change of the session's state, as subscribers hear of it.
struct Change {
  enum class Kind { edit, undo, redo, replace, estimator } kind = Kind::edit;
  std::uint64_t revision = 0;  // of the document after the change
  std::string label;           // the edit's label (edit, undo, redo)
  std::string patch;           // JSON Patch that was applied (edit, undo, redo)
};

// What to render: the view, the TF node and time, and the step along the ray.
struct RenderRequest {
  render::Camera camera;
  std::string node;                  // empty: the document's output
  std::optional<double> time;        // the timeline's time; picks the series step nearest it
  std::optional<std::size_t> step;   // the series step (overrides `time` for the data)
  double step_length = 0.5;          // in voxels (grids) or mean edges (meshes)
  bool shading = true;
  bool jitter = true;                // grids: per-pixel ray-start offsets (render.hpp)
  int table_size = 0;                // entries per table axis; 0: the space's bins
  int threads = 0;                   // 0: oneTBB's default
  int preview_subsample = 4;         // Quality::preview traces every n-th pixel: 2, 4 or 8
  std::optional<render::Region> highlight;  // samples of a value × |∇f| region, drawn over
  render::HighlightStyle highlight_style;
  // A newer render cancels the older ones of its lane only: each of the designer's tabs
  // is a lane, so one tab's drag does not starve another's frames. kOwnLane: cancelled by
  // nothing but itself (a one-off request).
  std::uint64_t lane = 0;
  static constexpr std::uint64_t kOwnLane = ~std::uint64_t{0};
};

// A render's place in its lane, taken when the request arrives (Session::claim_lane): the
// next claim or render of the lane cancels the renders made with it. A server receives
// requests on one thread and renders them on others; claiming on the receiving thread
// makes the order of arrival, not the order the renders happen to start in, decide which
// is the newest.
struct RenderClaim {
  std::shared_ptr<std::atomic<bool>> cancelled;
};

// preview: every n-th pixel traced in x and y (RenderRequest::preview_subsample), the rest
// filled bilinearly; full: every pixel.
enum class Quality { preview, full };

// The renderer's options for a request: its camera, step, shading, jitter and threads, and
// at preview quality its subsampling (no cancellation flag).
render::RenderOptions render_options(const RenderRequest& request, Quality quality = Quality::full);

struct Frame {
  RgbaFloatImage image;
  render::RenderStats stats;
  Quality quality = Quality::full;
  std::uint64_t revision = 0;  // of the document it shows
  std::size_t step = 0;        // the dataset step it shows
  std::size_t highlighted = 0; // samples drawn by the highlight
};

// The sample under an image pixel: the first one along the ray where the accumulated
// opacity reaches one half (docs/SESSION.md), with its histogram bin.
struct Pick {
  std::size_t sample = 0;         // grid node or mesh point index
  Vec3 position{};                // world position of that sample
  double depth = 0;               // distance from the eye along the ray
  double value = 0, gradmag = 0;  // the sample's value and |∇f| (current estimator)
  int bin_x = -1, bin_y = -1;     // its bin in the given histogram's first two axes
};

class Session {
 public:
  // Any input `volsig info` reads: one file, a printf pattern or several files (a series).
  static std::unique_ptr<Session> open(const std::vector<std::string>& inputs,
                                       const io::ReadOptions& read = {},
                                       const SessionOptions& options = {});
  static std::unique_ptr<Session> open(Dataset data, const SessionOptions& options = {});
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  const Dataset& dataset() const;

  // --- estimator settings (renders and the background warm-up use the current ones) ---
  // Validates (volsig::Error with field "estimator/…"), notifies subscribers and starts
  // computing the current step's derivatives in the background (estimator_job()).
  void set_estimator(const stats::EstimatorOptions& estimator);
  stats::EstimatorOptions estimator() const;
  // The warm-up started by the last set_estimator(), if any.
  std::shared_ptr<Job<bool>> estimator_job() const;

  // --- histograms ----------------------------------------------------------------------
  // Every kind stats::compute_histogram gives, bin for bin the same, from cached channels.
  stats::HistogramResult histogram(const stats::HistogramRequest& request);
  // The boundaries of one step (docs/ARCS.md): its value × |∇f| histogram, 256² bins with
  // the current estimator, and the arcs found in it (the CLI's and the designer's).
  struct FoundArcs {
    hist::Histogram histogram;
    std::vector<arcs::Arc> arcs;
  };
  FoundArcs find_arcs(std::size_t step = 0);
  std::shared_ptr<Job<stats::HistogramResult>> histogram_job(const stats::HistogramRequest& request);
  // The histogram over a TF space (its quantities, bins and ranges) of one step, with the
  // current estimator: what a TF is drawn over, and what reductions weigh by.
  hist::Histogram histogram_over(const tf::Space& space, std::size_t step = 0);
  // Every histogram baking `node` of `doc` needs (tf::reduction_spaces), by space id.
  std::map<std::string, hist::Histogram> reduction_histograms(const tf::Document& doc,
                                                              const std::string& node,
                                                              std::size_t step = 0);
  // The per-sample arrays of one step (for `volsig derive`), from the cache.
  stats::DeriveResult derive(const stats::DeriveRequest& request);
  // One step's values after the estimator's smoothing (for `volsig smooth`).
  std::vector<float> smoothed(std::size_t step, const stats::EstimatorOptions& estimator);
  // The same two in the background, with progress by stage; a cancel stops them between
  // smoothing levels and between stages. Bad requests throw here, not from the job.
  std::shared_ptr<Job<stats::DeriveResult>> derive_job(const stats::DeriveRequest& request);
  std::shared_ptr<Job<std::vector<float>>> smoothed_job(std::size_t step, const stats::EstimatorOptions& estimator);

  // --- the TF document ------------------------------------------------------------------
  std::shared_ptr<const tf::Document> document() const;  // an immutable snapshot
  std::uint64_t revision() const;                        // +1 per change
  // Replaces the document (validated) and clears the history.
  void set_document(tf::Document doc);
  void set_document(tf::Editor editor);
  // One operation (a JSON Patch, tf/document.hpp); volsig::Error (field: the JSON path)
  // and nothing changes when the result does not validate.
  // merge: join the last edit when it has the same label (tf::Editor::apply).
  void apply(const std::string& json_patch, const std::string& label = {}, bool merge = false);
  bool undo();
  bool redo();
  bool can_undo() const;
  bool can_redo() const;
  std::string undo_label() const;  // the label of the edit undo() takes back ("" if none)
  std::string redo_label() const;
  std::string save_document() const;  // the document with its history (tf::Editor::save)
  // Subscribers are called after each change, outside the session's locks, on the thread
  // that made the change. Returns an id for unsubscribe().
  std::size_t subscribe(std::function<void(const Change&)> on_change);
  void unsubscribe(std::size_t id);

  // --- rendering ------------------------------------------------------------------------
  // Renders at the given quality. A later render() or render_job() call of the same lane
  // cancels this one (it then throws volsig::Cancelled) within one tile.
  Frame render(const RenderRequest& request, Quality quality = Quality::full);
  // The lane's next place: cancels the lane's current render now. request.lane is then
  // ignored by render(request, quality, claim); a claim may serve several renders (a
  // preview and its full frame).
  RenderClaim claim_lane(std::uint64_t lane);
  Frame render(const RenderRequest& request, Quality quality, const RenderClaim& claim);
  // The preview frame, then the full one, each passed to on_frame as it is ready; the
  // job's result is the full frame.
  std::shared_ptr<Job<Frame>> render_job(const RenderRequest& request,
                                         std::function<void(const Frame&)> on_frame = {});
  // The baked table a render of `request` uses (range map composed, at its time).
  std::shared_ptr<const tf::Table> table(const RenderRequest& request);
  std::uint64_t bakes() const;  // tables baked so far (not taken from the bake cache)

  // --- linking --------------------------------------------------------------------------
  // The samples of one step inside a value × |∇f| region, and their world positions.
  std::vector<std::size_t> select(const render::Region& region, std::size_t step = 0);
  std::vector<Vec3> positions(const std::vector<std::size_t>& samples) const;
  // The sample under pixel (px, py) of `request`'s view, nullopt when the ray meets no
  // opacity; bins are those of `histogram`'s first two axes.
  std::optional<Pick> pick(const RenderRequest& request, double px, double py,
                           const hist::Histogram* histogram = nullptr);

  MemoryReport memory_report() const;

 private:
  struct Impl;
  explicit Session(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace volsig
