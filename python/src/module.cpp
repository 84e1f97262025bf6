// SPDX-License-Identifier: MIT
// volsig._core: the extension module behind `import volsig` (docs/PYTHON.md). Library
// errors become volsig.Error with the file and field they name; a cancelled job becomes
// KeyboardInterrupt.
#include <Python.h>

#include <sstream>

#include "bindings.hpp"
#include "volsig/error.hpp"
#include "volsig/registry.hpp"
#include "volsig/request_options.hpp"

namespace volsig::python {

std::string choices(const char* category) { return registry::choice_list(category); }

std::string keywords(std::initializer_list<std::string_view> names) {
  std::ostringstream out;
  out << "\n\nKeywords:\n";
  for (const std::string_view name : names) out << "  " << name << ": " << registry::summary(name) << "\n";
  return out.str();
}

stats::EstimatorOptions estimator_from(const std::optional<std::string>& gradient, const std::string& second,
                                       std::size_t k, const std::string& neighbourhood, int smooth,
                                       std::optional<double> outlier) {
  stats::EstimatorOptions e;
  if (gradient) e.gradient = registry::gradient_named(*gradient, "gradient");
  e.second = registry::second_derivative_named(second, "second");
  e.k = k;
  e.neighbourhood = registry::neighbourhood_named(neighbourhood, "neighbourhood");
  e.smooth_levels = smooth;
  e.outlier_sigmas = outlier;
  return e;
}

std::string path_of(const py::handle& path) {
  return py::module_::import("os").attr("fspath")(path).cast<std::string>();
}

std::vector<std::string> inputs_of(const py::object& source) {
  if (py::isinstance<py::str>(source) || py::hasattr(source, "__fspath__")) return {path_of(source)};
  std::vector<std::string> inputs;
  for (const py::handle item : source) inputs.push_back(path_of(item));
  if (inputs.empty()) throw Error("", "path", "expected a file, a pattern or a list of files");
  return inputs;
}

std::string json_text(const py::object& value) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  return py::module_::import("json").attr("dumps")(value).cast<std::string>();
}

py::object parsed_json(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

py::dict memory_of(const Session& session) {
  const MemoryReport r = session.memory_report();
  py::dict d;
  d["budget"] = r.budget;
  d["used"] = r.used;
  d["dataset"] = r.dataset;
  d["entries"] = r.entries;
  d["hits"] = r.hits;
  d["misses"] = r.misses;
  d["evictions"] = r.evictions;
  return d;
}

PyDataset open_dataset(Dataset data) {
  // No warm-up: a script asks for what it needs; nothing computes behind its back.
  SessionOptions options;
  options.warm_up = false;
  return PyDataset{std::shared_ptr<Session>(Session::open(std::move(data), options))};
}

namespace {

// Never released: the type must outlive every module object, up to interpreter exit.
PyObject* error_type = nullptr;

}  // namespace

}  // namespace volsig::python

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  using namespace volsig::python;
  m.doc() = "volsig: function statistics, transfer functions and volume rendering of 3D scalar fields.";

  error_type = PyErr_NewExceptionWithDoc(
      "volsig.Error",
      "Bad input or a failed operation. Attributes: file (the file it concerns, or ''), field "
      "(the keyword, file field or document path at fault, or ''), detail (the message without "
      "the file and field).",
      PyExc_ValueError, nullptr);
  m.attr("Error") = py::handle(error_type);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const volsig::Error& e) {
      py::object exc = py::reinterpret_steal<py::object>(PyObject_CallFunction(error_type, "s", e.what()));
      if (!exc) return;  // the call's own error is set
      exc.attr("file") = e.file();
      exc.attr("field") = e.field();
      exc.attr("detail") = e.detail();
      PyErr_SetObject(error_type, exc.ptr());
    } catch (const volsig::Cancelled&) {
      PyErr_SetString(PyExc_KeyboardInterrupt, "cancelled");
    }
  });

  bind_dataset(m);
  bind_statistics(m);
  bind_transfer(m);
  bind_rendering(m);
  bind_session(m);

  m.def("methods", [] { return volsig::registry::to_json(); },
        "Every method volsig offers (estimators, filters, operators, curves, presets), with its "
        "parameters and defaults, as the JSON text `volsig methods --json` prints.");
}
