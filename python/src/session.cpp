// SPDX-License-Identifier: MIT
// volsig.Session: the live design session the designer runs on (docs/SESSION.md), for
// interactive use from Python: one dataset, one TF document with undo, an estimator, and
// histograms and renders that reuse every derived channel.
#include <string>

#include "arrays.hpp"
#include "bindings.hpp"
#include "volsig/atomic_file.hpp"
#include "volsig/error.hpp"
#include "volsig/io.hpp"
#include "volsig/tf.hpp"

namespace volsig::python {

namespace {

struct PySession {
  std::shared_ptr<Session> session;
};

py::dict change_state(const Session& s) {
  py::dict d;
  d["revision"] = s.revision();
  d["can_undo"] = s.can_undo();
  d["can_redo"] = s.can_redo();
  d["undo_label"] = s.undo_label();
  d["redo_label"] = s.redo_label();
  return d;
}

}  // namespace

void bind_session(py::module_& m) {
  py::class_<PySession>(m, "Session",
                        "A live design session: a dataset opened once, a TF document with undo and redo, and "
                        "histograms and renders that reuse what was derived (the designer's engine).")
      .def(py::init([](const py::object& source, const std::optional<tf::Editor>& document) {
        std::shared_ptr<Session> s;
        if (py::isinstance<PyDataset>(source)) {
          // A session of its own: the dataset's arrays are copied once, so its document and
          // estimator stay apart from the Dataset's.
          Dataset copy = source.cast<const PyDataset&>().data();
          py::gil_scoped_release nogil;
          s = std::shared_ptr<Session>(Session::open(std::move(copy)));
        } else {
          const std::vector<std::string> inputs = inputs_of(source);
          py::gil_scoped_release nogil;
          s = std::shared_ptr<Session>(Session::open(inputs));
        }
        if (document) s->set_document(*document);
        return PySession{std::move(s)};
      }), py::arg("source"), py::arg("document") = py::none(),
           "From a Dataset (copied), a file, a pattern or a list of files; `document` starts the TF document")
      .def_property_readonly("dataset", [](const PySession& p) { return PyDataset{p.session}; },
                             "The session's dataset, sharing the session: histogram(session.dataset, …) reuses its cache, and "
                             "render(session.dataset, doc) makes doc the session's document")
      .def_property_readonly("document", [](const PySession& p) {
        return parsed_json(tf::serialise_document(*p.session->document()));
      }, "The current document, as a dict")
      .def_property_readonly("revision", [](const PySession& p) { return p.session->revision(); },
                             "+1 per change of the document or the estimator")
      .def("state", [](const PySession& p) { return change_state(*p.session); },
           "revision, can_undo, can_redo, undo_label, redo_label")
      .def("set_document", [](PySession& p, const tf::Editor& document) { p.session->set_document(document); },
           py::arg("document"), "Replaces the document, and its history with the Document's")
      .def("apply", [](PySession& p, const py::object& patch, const std::string& label, bool merge) {
        p.session->apply(json_text(patch), label, merge);
      }, py::arg("patch"), py::arg("label") = "", py::arg("merge") = false,
           "Applies a JSON Patch to the document as one undo step (merge=True: joined to the last step of the "
           "same label)")
      .def("undo", [](PySession& p) { return p.session->undo(); })
      .def("redo", [](PySession& p) { return p.session->redo(); })
      .def("save_document", [](const PySession& p, const py::object& path) {
        write_file_atomically(path_of(path), p.session->save_document());
      }, py::arg("path"), "Writes the document with its history (atomically)")
      .def("set_estimator", [](PySession& p, const std::optional<std::string>& gradient, const std::string& second,
                               std::size_t k, const std::string& neighbourhood, int smooth,
                               std::optional<double> outlier) {
        p.session->set_estimator(estimator_from(gradient, second, k, neighbourhood, smooth, outlier));
        wait_for(p.session->estimator_job());
      }, py::arg("gradient") = py::none(),
           py::arg("second") = std::string(deriv::second_derivative_name(kEstimatorDefaults.second)),
           py::arg("k") = kEstimatorDefaults.k,
           py::arg("neighbourhood") = std::string(deriv::neighbourhood_name(kEstimatorDefaults.neighbourhood)),
           py::arg("smooth") = kEstimatorDefaults.smooth_levels, py::arg("outlier") = py::none(),
           "The estimator of the session's histograms and renders (as histogram()'s keywords); returns once "
           "the new derivatives are computed (Ctrl+C cancels)")
      .def("histogram", [](PySession& p, const std::string& x, const std::optional<std::string>& y,
                           const std::optional<std::string>& z, const py::object& bins, const py::object& range_x,
                           const py::object& range_y, const py::object& range_z, std::size_t step, bool all_steps) {
        stats::HistogramRequest r = histogram_request(x, y, z, bins, range_x, range_y, range_z, step, all_steps);
        r.estimator = p.session->estimator();
        return wait_for(p.session->histogram_job(r));
      }, py::arg("x") = std::string(quantity_name(kHistogramDefaults.x)),
           py::arg("y") = std::string(quantity_name(*kHistogramDefaults.y)), py::arg("z") = py::none(),
           py::arg("bins") = kHistogramDefaults.bins_x, py::arg("range_x") = py::none(),
           py::arg("range_y") = py::none(), py::arg("range_z") = py::none(), py::arg("step") = 0,
           py::arg("all_steps") = false,
           "As volsig.histogram(), with the session's estimator")
      .def("render", [](PySession& p, double azimuth, double elevation, double zoom, int width, int height,
                        bool orthographic, bool shading, double step_length, const std::string& node, std::size_t step,
                        std::optional<double> time) {
        return render_frame(*p.session, render_request({azimuth, elevation, zoom, orthographic, width, height, shading,
                                                        step_length, node, step, time}));
      }, py::arg("azimuth") = kRenderDefaults.camera.azimuth, py::arg("elevation") = kRenderDefaults.camera.elevation,
           py::arg("zoom") = kRenderDefaults.camera.zoom, py::arg("width") = kRenderDefaults.camera.width,
           py::arg("height") = kRenderDefaults.camera.height,
           py::arg("orthographic") = kRenderDefaults.camera.orthographic,
           py::arg("shading") = kRenderDefaults.shading, py::arg("step_length") = kRenderDefaults.step_length,
           py::arg("node") = "", py::arg("step") = 0, py::arg("time") = py::none(),
           "As volsig.render(), with the session's document and estimator")
      .def("memory", [](const PySession& p) { return memory_of(*p.session); }, "The derived-data cache: budget and bytes used, entries, hits, misses, evictions");
}

}  // namespace volsig::python
