// SPDX-License-Identifier: MIT
// Session: opening, the estimator settings, the TF document with undo/redo and its
// subscribers, background jobs and the memory report (docs/SESSION.md).
#include <unistd.h>

#include <algorithm>
#include <cmath>

#include "session_impl.hpp"
#include "volsig/error.hpp"
#include "volsig/tf/compose.hpp"

namespace volsig {

void detail::JobState::report(std::string stage, double fraction) {
  std::lock_guard lock(mutex);
  progress.stage = std::move(stage);
  progress.fraction = std::clamp(fraction, progress.fraction, 1.0);  // never goes back
}

void detail::JobState::check() const {
  if (cancelled.load(std::memory_order_relaxed)) throw Cancelled();
}

namespace {

std::uint64_t default_budget() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return std::uint64_t{4} << 30;
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page) / 2;
}

// A first TF, as a volume tool shows on opening: a ramp over the value range of every step.
tf::Document default_document(const Dataset& d) {
  double lo = INFINITY, hi = -INFINITY;
  for (const ScalarField& s : d.steps)
    if (s.stats.finite > 0) {
      lo = std::min(lo, s.stats.min);
      hi = std::max(hi, s.stats.max);
    }
  if (!(lo <= hi)) lo = 0, hi = 1;
  if (lo == hi) lo -= 0.5, hi += 0.5;
  tf::Space space{.id = "value", .axes = {{.quantity = Quantity::value, .min = lo, .max = hi, .bins = 256}}};
  return tf::new_document(space);
}

std::uint64_t dataset_bytes(const Dataset& d) {
  std::uint64_t b = 0;
  for (const ScalarField& s : d.steps) b += s.values.size() * sizeof(float);
  if (!d.structured()) b += d.mesh().points.size() * sizeof(Vec3) + d.mesh().tets.size() * sizeof(Tet);
  return b;
}

}  // namespace

Session::Impl::Impl(Dataset d, const SessionOptions& o)
    : data(std::move(d)),
      options(o),
      cache(o.memory_budget > 0 ? o.memory_budget : default_budget()),
      runner(o.job_threads) {}

Session::Impl::~Impl() {
  // Running jobs stop at their next check; queued ones are dropped by the runner.
  std::lock_guard lock(live_mutex);
  for (const auto& w : live)
    if (auto s = w.lock()) s->cancelled = true;
}

Session::Session(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Session::~Session() {
  std::lock_guard lock(impl_->render_mutex);
  for (auto& [lane, flag] : impl_->current_render)
    if (flag) flag->store(true);
}

std::unique_ptr<Session> Session::open(Dataset data, const SessionOptions& options) {
  data.validate();
  if (options.job_threads < 1 || options.job_threads > 64)
    throw Error(data.source, "session/job_threads", "expected 1 to 64");
  auto impl = std::make_unique<Impl>(std::move(data), options);
  impl->editor = std::make_unique<tf::Editor>(default_document(impl->data));
  impl->snapshot = std::make_shared<const tf::Document>(impl->editor->document());
  return std::unique_ptr<Session>(new Session(std::move(impl)));
}

std::unique_ptr<Session> Session::open(const std::vector<std::string>& inputs, const io::ReadOptions& read,
                                       const SessionOptions& options) {
  return open(io::read_inputs(inputs, read), options);
}

const Dataset& Session::dataset() const { return impl_->data; }

// --- estimator ------------------------------------------------------------------------

void Session::set_estimator(const stats::EstimatorOptions& estimator) {
  estimator.validate(impl_->data);
  Impl* impl = impl_.get();
  std::shared_ptr<Job<bool>> previous;
  {
    std::lock_guard lock(impl->estimator_mutex);
    impl->estimator = estimator;
    previous = impl->warm_up;
    impl->warm_up = nullptr;
    // The derivatives of the first step (what the designer shows) at once, in the
    // background; histograms and renders asking meanwhile wait for the same entry.
    if (impl->options.warm_up)
      impl->warm_up = impl->start<bool>([impl, estimator](detail::JobState& job) {
        impl->gradient(0, estimator, &job);
        return true;
      });
  }
  if (previous) previous->cancel();
  impl->notify({.kind = Change::Kind::estimator, .revision = revision()});
}

stats::EstimatorOptions Session::estimator() const {
  std::lock_guard lock(impl_->estimator_mutex);
  return impl_->estimator;
}

std::shared_ptr<Job<bool>> Session::estimator_job() const {
  std::lock_guard lock(impl_->estimator_mutex);
  return impl_->warm_up;
}

// --- document -------------------------------------------------------------------------

std::shared_ptr<const tf::Document> Session::document() const {
  std::shared_lock lock(impl_->document_mutex);
  return impl_->snapshot;
}

std::uint64_t Session::revision() const {
  std::shared_lock lock(impl_->document_mutex);
  return impl_->revision;
}

void Session::Impl::notify(const Change& change) {
  std::vector<std::function<void(const Change&)>> to_call;
  {
    std::lock_guard lock(subscribers_mutex);
    for (const auto& [id, fn] : subscribers) to_call.push_back(fn);
  }
  for (const auto& fn : to_call) fn(change);
}

void Session::set_document(tf::Document doc) { set_document(tf::Editor(std::move(doc))); }

void Session::set_document(tf::Editor editor) {
  Change c{.kind = Change::Kind::replace};
  {
    std::unique_lock lock(impl_->document_mutex);
    impl_->editor = std::make_unique<tf::Editor>(std::move(editor));
    impl_->snapshot = std::make_shared<const tf::Document>(impl_->editor->document());
    c.revision = ++impl_->revision;
  }
  impl_->notify(c);
}

void Session::apply(const std::string& json_patch, const std::string& label, bool merge) {
  Change c{.kind = Change::Kind::edit, .label = label, .patch = json_patch};
  {
    std::unique_lock lock(impl_->document_mutex);
    impl_->editor->apply(json_patch, label, merge);  // throws and changes nothing when invalid
    impl_->snapshot = std::make_shared<const tf::Document>(impl_->editor->document());
    c.revision = ++impl_->revision;
  }
  impl_->notify(c);
}

// Undo (forward = false) or redo one edit; subscribers hear the patch that was applied.
bool Session::Impl::step_history(bool forward) {
  Change c{.kind = forward ? Change::Kind::redo : Change::Kind::undo};
  {
    std::unique_lock lock(document_mutex);
    tf::Editor& e = *editor;
    if (forward ? !e.can_redo() : !e.can_undo()) return false;
    const tf::Edit& edit = e.edits()[forward ? e.position() : e.position() - 1];
    c.label = edit.label;
    c.patch = forward ? edit.forward : edit.inverse;
    if (forward) e.redo();
    else e.undo();
    snapshot = std::make_shared<const tf::Document>(e.document());
    c.revision = ++revision;
  }
  notify(c);
  return true;
}

bool Session::undo() { return impl_->step_history(false); }
bool Session::redo() { return impl_->step_history(true); }

bool Session::can_undo() const {
  std::shared_lock lock(impl_->document_mutex);
  return impl_->editor->can_undo();
}
bool Session::can_redo() const {
  std::shared_lock lock(impl_->document_mutex);
  return impl_->editor->can_redo();
}

std::string Session::undo_label() const {
  std::shared_lock lock(impl_->document_mutex);
  const tf::Editor& e = *impl_->editor;
  return e.can_undo() ? e.edits()[e.position() - 1].label : std::string();
}
std::string Session::redo_label() const {
  std::shared_lock lock(impl_->document_mutex);
  const tf::Editor& e = *impl_->editor;
  return e.can_redo() ? e.edits()[e.position()].label : std::string();
}

std::string Session::save_document() const {
  std::shared_lock lock(impl_->document_mutex);
  return impl_->editor->save();
}

std::size_t Session::subscribe(std::function<void(const Change&)> on_change) {
  std::lock_guard lock(impl_->subscribers_mutex);
  const std::size_t id = impl_->next_subscriber++;
  impl_->subscribers.emplace(id, std::move(on_change));
  return id;
}

void Session::unsubscribe(std::size_t id) {
  std::lock_guard lock(impl_->subscribers_mutex);
  impl_->subscribers.erase(id);
}

MemoryReport Session::memory_report() const {
  const session::CacheStats s = impl_->cache.stats();
  return {.budget = s.budget, .used = s.used, .dataset = dataset_bytes(impl_->data), .entries = s.entries,
          .hits = s.hits, .misses = s.misses, .evictions = s.evictions};
}

}  // namespace volsig
