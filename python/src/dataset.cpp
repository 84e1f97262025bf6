// SPDX-License-Identifier: MIT
// volsig.Dataset, read() and write(): grids and tetrahedral meshes between files, NumPy
// and the library. A grid's values are an array of shape (nz, ny, nx), x fastest, as the
// library stores them; spacing and origin are given in (x, y, z) order, as VTK and
// ParaView give them.
#include <atomic>
#include <chrono>
#include <filesystem>
#include <future>
#include <memory>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "volsig/error.hpp"
#include "volsig/io.hpp"
#include "volsig/read_cancel.hpp"
#include "volsig/summary.hpp"

namespace volsig::python {

namespace {

Vec3 triple(const std::vector<double>& v, const char* field) {
  if (v.size() != 3) throw Error("", field, "expected 3 numbers (x, y, z), got " + std::to_string(v.size()));
  return {v[0], v[1], v[2]};
}

// Holds a reference to `array` for as long as any buffer borrowing its memory lives. The
// last holder may let go on a session's worker thread: the reference is dropped with the
// GIL held, and left alone once the interpreter is shutting down (nothing can run then).
std::shared_ptr<const void> hold(py::object array) {
  return std::shared_ptr<const void>(new py::object(std::move(array)), [](const py::object* held) {
    if (!Py_IsInitialized() || _Py_IsFinalizing()) return;
    py::gil_scoped_acquire gil;
    delete held;
  });
}

// Steps from a float32 array whose leading axis (when `series`) is time. Unless `copy`, the
// steps borrow the array's memory (no copy; `values` is the caller's own array when it was
// float32 and C-contiguous already, else as_float32's converted copy, held the same way).
std::vector<ScalarField> steps_of(const py::array_t<float, py::array::c_style>& values, bool series,
                                  std::size_t per_step, const std::string& name,
                                  const std::optional<std::vector<double>>& times, ScalarType original,
                                  bool copy) {
  const std::size_t count = series ? static_cast<std::size_t>(values.shape(0)) : 1;
  if (count == 0) throw Error("", "values", "expected at least one time step");
  if (times && times->size() != count)
    throw Error("", "times", "expected " + std::to_string(count) + " times, one per step, got " +
                                 std::to_string(times->size()));
  std::vector<ScalarField> steps(count);
  const float* data = values.data();
  const std::shared_ptr<const void> owner = copy ? nullptr : hold(values);
  for (std::size_t s = 0; s < count; ++s) {
    ScalarField& f = steps[s];
    f.name = name;
    const std::span<const float> step(data + s * per_step, per_step);
    if (copy) f.values.assign(step.begin(), step.end());
    else f.values = FloatBuffer::borrow(step, owner);
    f.original_type = original;
    f.time = times ? (*times)[s] : static_cast<double>(s);
    update_stats(f);
    f.original = f.stats;
  }
  return steps;
}

ScalarType type_of(const py::array& a) {
  const auto t = parse_scalar_type(py::str(a.dtype()).cast<std::string>());
  return t ? *t : ScalarType::f32;
}

PyDataset from_numpy(const py::array& values, const std::vector<double>& spacing, const std::vector<double>& origin,
                     const std::string& name, const std::optional<std::vector<double>>& times, bool copy) {
  if (values.ndim() != 3 && values.ndim() != 4)
    throw Error("", "values", "expected an array of shape (nz, ny, nx), or (steps, nz, ny, nx) for a time "
                              "series, got " + std::to_string(values.ndim()) + " dimensions");
  const bool series = values.ndim() == 4;
  const auto f = as_float32(values, "values");
  const int o = series ? 1 : 0;
  Dataset d;
  GridGeometry g;
  g.dims = {f.shape(o + 2), f.shape(o + 1), f.shape(o)};
  g.spacing = triple(spacing, "spacing");
  g.origin = triple(origin, "origin");
  d.geometry = g;
  d.steps = steps_of(f, series, g.node_count(), name, times, type_of(values), copy);
  d.source = "numpy array";
  d.validate();
  return open_dataset(std::move(d));
}

PyDataset from_mesh(const py::array& points, const py::array& tets, const py::array& values, const std::string& name,
                    const std::optional<std::vector<double>>& times, bool copy) {
  const auto p = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(points);
  if (!p || p.ndim() != 2 || p.shape(1) != 3)
    throw Error("", "points", "expected a float array of shape (n, 3)");
  if (tets.dtype().kind() != 'i' && tets.dtype().kind() != 'u')
    throw Error("", "tets", "expected an integer array of shape (m, 4)");
  const auto t = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(tets);
  if (!t || t.ndim() != 2 || t.shape(1) != 4) throw Error("", "tets", "expected an integer array of shape (m, 4)");
  const std::size_t n = static_cast<std::size_t>(p.shape(0));
  TetMesh mesh;
  mesh.points.resize(n);
  const double* pd = p.data();
  for (std::size_t i = 0; i < n; ++i) mesh.points[i] = {pd[3 * i], pd[3 * i + 1], pd[3 * i + 2]};
  const std::int64_t* td = t.data();
  mesh.tets.resize(static_cast<std::size_t>(t.shape(0)));
  for (std::size_t i = 0; i < mesh.tets.size() * 4; ++i) {
    if (td[i] < 0 || static_cast<std::size_t>(td[i]) >= n)
      throw Error("", "tets", "tet " + std::to_string(i / 4) + " names point " + std::to_string(td[i]) +
                                  "; the mesh has " + std::to_string(n) + " points");
    mesh.tets[i / 4][i % 4] = static_cast<std::uint32_t>(td[i]);
  }
  if (values.ndim() != 1 && values.ndim() != 2)
    throw Error("", "values", "expected shape (n,), or (steps, n) for a time series");
  const bool series = values.ndim() == 2;
  const auto f = as_float32(values, "values");
  if (static_cast<std::size_t>(f.shape(series ? 1 : 0)) != n)
    throw Error("", "values", "expected one value per point (" + std::to_string(n) + "), got " +
                                  std::to_string(f.shape(series ? 1 : 0)));
  Dataset d;
  d.geometry = std::move(mesh);
  d.steps = steps_of(f, series, n, name, times, type_of(values), copy);
  d.source = "numpy arrays";
  d.validate();
  return open_dataset(std::move(d));
}

// Reads on a worker thread, so that Ctrl+C can stop the read: the readers stop at their
// next check (io::ReadCancelScope). A read that finished or failed meanwhile is dropped:
// the user asked to stop.
Dataset read_interruptibly(const std::vector<std::string>& inputs, const io::ReadOptions& options) {
  std::atomic<bool> cancel{false};
  std::future<Dataset> result = std::async(std::launch::async, [&] {
    io::ReadCancelScope scope(cancel);
    return io::read_inputs(inputs, options);
  });
  wait_interruptibly([&] { return result.wait_for(std::chrono::seconds(0)) == std::future_status::ready; },
                     [&] { cancel = true; });
  py::gil_scoped_release nogil;
  return result.get();
}

// The shape one step's values have: (nz, ny, nx) on a grid, (n,) on a mesh.
std::vector<py::ssize_t> step_shape(const Dataset& d) {
  if (d.structured()) {
    const Index3& n = d.grid().dims;
    return {n[2], n[1], n[0]};
  }
  return {static_cast<py::ssize_t>(d.mesh().points.size())};
}

}  // namespace

std::vector<py::ssize_t> sample_shape(const Dataset& d) { return step_shape(d); }

void bind_dataset(py::module_& m) {
  py::class_<PyDataset>(m, "Dataset",
                        "A grid or tetrahedral mesh with one or more time steps of scalars, opened once. "
                        "Histograms, derivatives and renders of it reuse what earlier calls derived.")
      .def_static("from_numpy", &from_numpy, py::arg("values"), py::arg("spacing") = std::vector<double>{1, 1, 1},
                  py::arg("origin") = std::vector<double>{0, 0, 0}, py::arg("name") = "values",
                  py::arg("times") = py::none(), py::arg("copy") = false,
                  "A grid from an array of shape (nz, ny, nx) (x fastest), or (steps, nz, ny, nx) for a time "
                  "series; spacing and origin in (x, y, z) order. A C-contiguous float32 array is used in "
                  "place, without a copy: do not write to it while the dataset lives, or pass copy=True. "
                  "Other numeric dtypes are converted to float32 once and remembered as the original type.")
      .def_static("from_mesh", &from_mesh, py::arg("points"), py::arg("tets"), py::arg("values"),
                  py::arg("name") = "values", py::arg("times") = py::none(), py::arg("copy") = false,
                  "A tetrahedral mesh from points (n, 3), tets (m, 4) of point indices and values (n,), or "
                  "(steps, n) for a time series. Values are used in place as from_numpy's are; points and "
                  "tets are converted to the mesh's own layout (float64 triples, uint32 indices).")
      .def_property_readonly("kind", [](const PyDataset& d) { return std::string(kind_name(d.data().kind())); },
                             "'structured' (a grid) or 'unstructured' (a tetrahedral mesh)")
      .def_property_readonly("structured", [](const PyDataset& d) { return d.data().structured(); })
      .def_property_readonly("shape", [](const PyDataset& d) { return py::tuple(py::cast(step_shape(d.data()))); },
                             "One step's values: (nz, ny, nx) on a grid, (n,) on a mesh")
      .def_property_readonly("steps", [](const PyDataset& d) { return d.data().steps.size(); },
                             "Number of time steps (1 for static data)")
      .def_property_readonly("times", [](const PyDataset& d) {
        std::vector<double> t;
        for (const ScalarField& s : d.data().steps) t.push_back(s.time);
        return t;
      }, "The time of each step")
      .def_property_readonly("name", [](const PyDataset& d) { return d.data().steps.front().name; },
                             "The scalar array's name")
      .def_property_readonly("source", [](const PyDataset& d) { return d.data().source; })
      .def_property_readonly("bounds", [](const PyDataset& d) { return d.data().bounds(); },
                             "(xmin, xmax, ymin, ymax, zmin, zmax)")
      .def_property_readonly("spacing", [](const PyDataset& d) {
        if (!d.data().structured()) throw Error("", "spacing", "a mesh has no spacing");
        return d.data().grid().spacing;
      }, "Grids: (sx, sy, sz)")
      .def_property_readonly("origin", [](const PyDataset& d) {
        if (!d.data().structured()) throw Error("", "origin", "a mesh has no origin");
        return d.data().grid().origin;
      }, "Grids: (x, y, z) of node (0, 0, 0)")
      .def_property_readonly("direction", [](const PyDataset& d) {
        if (!d.data().structured()) throw Error("", "direction", "a mesh has no direction");
        const auto& m = d.data().grid().direction;
        py::array_t<double> out({3, 3});
        std::copy(m.begin(), m.end(), out.mutable_data());
        return out;
      }, "Grids: the 3×3 direction matrix, one column per grid axis: node (i, j, k) is at "
         "origin + direction @ (i·sx, j·sy, k·sz)")
      .def_property_readonly("points", [](py::object self) {
        const PyDataset& d = self.cast<const PyDataset&>();
        if (d.data().structured()) throw Error("", "points", "a grid has no point list (see spacing, origin)");
        const auto& p = d.data().mesh().points;
        return view<double>(p.data()->data(), {static_cast<py::ssize_t>(p.size()), 3}, {sizeof(Vec3), sizeof(double)},
                            keep_alive(d.engine), false);
      }, "Meshes: the points, (n, 3) float64, a read-only view")
      .def_property_readonly("tets", [](py::object self) {
        const PyDataset& d = self.cast<const PyDataset&>();
        if (d.data().structured()) throw Error("", "tets", "a grid has no tets");
        const auto& t = d.data().mesh().tets;
        return view<std::uint32_t>(t.data()->data(), {static_cast<py::ssize_t>(t.size()), 4},
                                   {sizeof(Tet), sizeof(std::uint32_t)}, keep_alive(d.engine), false);
      }, "Meshes: the tets, (m, 4) uint32 point indices, a read-only view")
      .def("values", [](const PyDataset& d, std::size_t step) {
        const Dataset& data = d.data();
        if (step >= data.steps.size())
          throw Error("", "step", "expected a step below " + std::to_string(data.steps.size()) + ", got " +
                                      std::to_string(step));
        const auto shape = step_shape(data);
        return view<float>(data.steps[step].values.data(), shape, c_strides(shape, sizeof(float)),
                           keep_alive(d.engine), false);
      }, py::arg("step") = 0,
           "One step's values as float32 of `shape`: a read-only view of the dataset's own array (no copy)")
      .def("memory", [](const PyDataset& d) { return memory_of(*d.engine); },
           "What this dataset's cache of derived data holds: budget and bytes used, entries, hits, misses")
      .def("info", [](const PyDataset& d) {
        return parsed_json(summary_json(summarize(d.data()), d.data().source));
      }, "The summary `volsig info --json` prints, as a dict")
      .def("__repr__", [](const PyDataset& d) {
        const Dataset& data = d.data();
        std::ostringstream s;
        s << "<volsig.Dataset " << kind_name(data.kind()) << ", shape (";
        const auto shape = step_shape(data);
        for (std::size_t i = 0; i < shape.size(); ++i) s << (i ? ", " : "") << shape[i];
        s << (shape.size() == 1 ? ",), " : "), ") << data.steps.size() << " step(s), '" << data.steps.front().name << "' from " << data.source << ">";
        return s.str();
      });

  m.def("read", [](const py::object& path, const std::string& array, const std::optional<std::string>& q_file,
                   const py::object& max_memory) {
    io::ReadOptions options;
    options.array = array;
    if (q_file) options.q_file = *q_file;
    if (py::isinstance<py::str>(max_memory)) {
      options.max_memory = io::parse_memory_size(max_memory.cast<std::string>(), "max_memory");
    } else if (!max_memory.is_none()) {
      const long long bytes = max_memory.cast<long long>();
      if (bytes < 1) throw Error("", "max_memory", "expected a positive number of bytes, got " + std::to_string(bytes));
      options.max_memory = static_cast<std::uint64_t>(bytes);
    }
    return open_dataset(read_interruptibly(inputs_of(path), options));
  }, py::arg("path"), py::arg("array") = "", py::arg("q_file") = py::none(), py::arg("max_memory") = py::none(),
        ("Reads a file, a folder (a DICOM series or an OpenFOAM case), a printf-style pattern of a series, "
         "or a list of files (a series; several DICOM files are the slices of one volume): every format "
         "docs/FORMATS.md lists; array='' reads the first scalar array." + keywords({"array", "q_file", "max_memory"}))
            .c_str());

  m.def("write", [](const PyDataset& d, const py::object& path, std::size_t step, bool compress) {
    io::WriteOptions options;
    options.step = step;
    options.compress = compress;
    const std::string target = path_of(path);
    py::gil_scoped_release nogil;
    io::write(d.data(), target, options);
  }, py::arg("dataset"), py::arg("path"), py::arg("step") = 0, py::arg("compress") = true,
        "Writes one step to a file (.nrrd, .vti, .vtu, .vtk, …; the extension chooses), through a "
        "temporary name renamed at the end.");
}

}  // namespace volsig::python
