// SPDX-License-Identifier: MIT
#pragma once
// What the binding files share: the Python Dataset (a dataset opened once, with the
// session that caches what is derived from it), estimator keywords, and waiting for a
// background job so that Ctrl+C cancels it.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

#include "volsig/session.hpp"
#include "volsig/statistics.hpp"

namespace volsig::python {

namespace py = pybind11;

// Keyword defaults: the library's own request structs, as the CLI's flags have them.
inline const stats::EstimatorOptions kEstimatorDefaults{};
inline const stats::HistogramRequest kHistogramDefaults{};
inline const RenderRequest kRenderDefaults{};

// A dataset in Python. Its session (docs/SESSION.md) is private to it: histograms, derived
// channels and renders of the same dataset reuse what earlier calls computed.
struct PyDataset {
  std::shared_ptr<Session> engine;
  const Dataset& data() const { return engine->dataset(); }
};

PyDataset open_dataset(Dataset data);
// One step's values' shape: (nz, ny, nx) on a grid, (n,) on a mesh.
std::vector<py::ssize_t> sample_shape(const Dataset& d);

// The estimator keywords of histogram(), derive() and Session.set_estimator().
stats::EstimatorOptions estimator_from(const std::optional<std::string>& gradient, const std::string& second,
                                       std::size_t k, const std::string& neighbourhood, int smooth,
                                       std::optional<double> outlier);

// A histogram request from the axis keywords of histogram() and Session.histogram()
// (the estimator is the caller's).
stats::HistogramRequest histogram_request(const std::string& x, const std::optional<std::string>& y,
                                          const std::optional<std::string>& z, const py::object& bins,
                                          const py::object& range_x, const py::object& range_y,
                                          const py::object& range_z, std::size_t step, bool all_steps);

// The view keywords of render() and Session.render(), as `volsig render` takes them.
struct View {
  double azimuth = 30, elevation = 20, zoom = 1;
  bool orthographic = false;
  int width = 512, height = 512;
  bool shading = true;
  double step_length = 0.5;
  std::string node;
  std::size_t step = 0;
  std::optional<double> time;
};
RenderRequest render_request(const View& view);
// Renders `request` on the session in the background (Ctrl+C cancels); the frame as a
// volsig.Image.
py::object render_frame(Session& session, const RenderRequest& request);

// Waits with the GIL released until `ready()`, looking for signals every ~20 ms. On a
// KeyboardInterrupt (Ctrl+C) it calls `cancel()`, waits until the work has stopped, and
// raises the interrupt, so nothing runs on behind the script.
template <class Ready, class Cancel>
void wait_interruptibly(Ready ready, Cancel cancel) {
  using namespace std::chrono_literals;
  for (;;) {
    bool done = false;
    {
      py::gil_scoped_release nogil;
      for (int i = 0; i < 10 && !(done = ready()); ++i) std::this_thread::sleep_for(2ms);
    }
    if (done) return;
    if (PyErr_CheckSignals() != 0) {
      cancel();
      {
        py::gil_scoped_release nogil;
        while (!ready()) std::this_thread::sleep_for(2ms);
      }
      throw py::error_already_set();
    }
  }
}

// A session job's result, waited for as above (Ctrl+C cancels the job).
template <class T>
T wait_for(const std::shared_ptr<Job<T>>& job) {
  wait_interruptibly([&] { return job->ready(); }, [&] { job->cancel(); });
  py::gil_scoped_release nogil;
  return job->get();
}

// Python values the bindings take and give: a path (str or os.PathLike, through
// os.fspath); a file, pattern or list of files as `volsig` takes them; JSON as text (a str
// as it is, anything else through json.dumps) and back (json.loads).
std::string path_of(const py::handle& path);
std::vector<std::string> inputs_of(const py::object& source);
std::string json_text(const py::object& value);
py::object parsed_json(const std::string& text);

// Session::memory_report() as a dict (budget, used, dataset, entries, hits, misses, evictions).
py::dict memory_of(const Session& session);

// The docstring text of a registry category's choices ("central, prewitt, …").
std::string choices(const char* category);
// A docstring's "Keywords:" block, one "name: summary" line each, from the request options
// (volsig/request_options.hpp): the same sentences as the CLI's --help.
std::string keywords(std::initializer_list<std::string_view> names);

void bind_dataset(py::module_& m);
void bind_statistics(py::module_& m);
void bind_transfer(py::module_& m);
void bind_rendering(py::module_& m);
void bind_session(py::module_& m);

}  // namespace volsig::python
