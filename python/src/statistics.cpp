// SPDX-License-Identifier: MIT
// histogram(), derive() and smooth() on a Dataset, and volsig.Histogram. Counts come back
// without a copy, indexed [ix, iy, iz] as numpy.histogramdd's are.
#include <cmath>
#include <sstream>
#include <string>
#include <variant>

#include "arrays.hpp"
#include "bindings.hpp"
#include "volsig/error.hpp"
#include "volsig/picture.hpp"
#include "volsig/request_options.hpp"

namespace volsig::python {

namespace {

Quantity quantity(const std::string& name, const char* field) { return registry::quantity_named(name, field); }

// None: automatic; (min, max): given; a string: as --range-x takes it ("p1:p99", "0:10",
// "exact").
hist::RangeSpec range_of(const py::object& r, const char* field) {
  if (r.is_none()) return {};
  if (py::isinstance<py::str>(r)) return hist::parse_range(r.cast<std::string>(), field);
  const auto pair = r.cast<std::vector<double>>();
  if (pair.size() != 2 || !(pair[0] < pair[1]))
    throw Error("", field, "expected (min, max) with min < max");
  return {.kind = hist::RangeSpec::Kind::given, .a = pair[0], .b = pair[1]};
}

std::vector<int> bins_of(const py::object& bins, std::size_t dims) {
  if (py::isinstance<py::int_>(bins)) return std::vector<int>(dims, bins.cast<int>());
  auto b = bins.cast<std::vector<int>>();
  if (b.size() != dims)
    throw Error("", "bins", "expected " + std::to_string(dims) + " bin counts, one per axis, got " + std::to_string(b.size()));
  return b;
}

py::array_t<double> edges(const hist::Axis& a) {
  std::vector<double> e(static_cast<std::size_t>(a.bins) + 1);
  const double step = (a.max - a.min) / a.bins;
  for (int i = 0; i < a.bins; ++i) e[static_cast<std::size_t>(i)] = a.min + i * step;
  e.back() = a.max;  // as the binning's last edge, exactly
  return adopt(std::move(e), {static_cast<py::ssize_t>(a.bins) + 1});
}

py::bytes png_of(const hist::Histogram& h, bool log_counts) {
  picture::HistogramPictureOptions o;
  o.log_counts = log_counts;
  const std::vector<std::uint8_t> png = picture::encode_png(picture::render_histogram(h, o));
  return py::bytes(reinterpret_cast<const char*>(png.data()), png.size());
}

// Histogram.overflow / underflow: the row over the axes before the last, as counts are.
py::array edge_row(py::object self, bool over) {
  const hist::Histogram& h = self.cast<const stats::HistogramResult&>().histogram;
  std::vector<int> bins;
  for (std::size_t a = 0; a + 1 < h.axes.size(); ++a) bins.push_back(h.axes[a].bins);
  if (bins.empty()) bins.push_back(1);
  const std::vector<std::uint64_t>& row = over ? h.overflow : h.underflow;
  const Layout l = x_fastest(bins, sizeof(std::uint64_t));
  if (row.empty()) {
    std::size_t n = 1;
    for (int b : bins) n *= static_cast<std::size_t>(b);
    return adopt(std::vector<std::uint64_t>(n, 0), l.shape);
  }
  return view<std::uint64_t>(row.data(), l.shape, l.strides, self, false);
}

// A derived per-sample array (moved out of the result) in the dataset's shape.
py::object sample_array(std::vector<float>& v, const std::vector<py::ssize_t>& shape) {
  if (v.empty()) return py::none();
  return adopt(std::move(v), shape);
}

}  // namespace

stats::HistogramRequest histogram_request(const std::string& x, const std::optional<std::string>& y,
                                          const std::optional<std::string>& z, const py::object& bins,
                                          const py::object& range_x, const py::object& range_y,
                                          const py::object& range_z, std::size_t step, bool all_steps) {
  stats::HistogramRequest r;
  r.x = quantity(x, "x");
  r.y = y ? std::optional<Quantity>(quantity(*y, "y")) : std::nullopt;
  r.z = z ? std::optional<Quantity>(quantity(*z, "z")) : std::nullopt;
  if (r.z && !r.y) throw Error("", "z", "a third axis needs a second (y)");
  const std::vector<int> b = bins_of(bins, r.z ? 3 : r.y ? 2 : 1);
  r.bins_x = b[0];
  if (b.size() > 1) r.bins_y = b[1];
  if (b.size() > 2) r.bins_z = b[2];
  r.range_x = range_of(range_x, "range_x");
  r.range_y = range_of(range_y, "range_y");
  r.range_z = range_of(range_z, "range_z");
  r.time_step = step;
  r.all_steps = all_steps;
  return r;
}

void bind_statistics(py::module_& m) {
  py::class_<stats::HistogramResult>(m, "Histogram",
                                     "A 1D, 2D or 3D histogram of a dataset's value, |∇f|, f'', CoV or time.")
      .def_property_readonly("counts", [](py::object self) {
        const hist::Histogram& h = self.cast<const stats::HistogramResult&>().histogram;
        std::vector<int> bins;
        for (const hist::Axis& a : h.axes) bins.push_back(a.bins);
        const Layout l = x_fastest(bins, sizeof(std::uint64_t));
        return view<std::uint64_t>(h.counts.data(), l.shape, l.strides, self, false);
      }, "uint64 counts indexed [ix, iy, iz] (numpy.histogramdd's layout), a read-only view")
      .def_property_readonly("edges", [](const stats::HistogramResult& r) {
        py::list out;
        for (const hist::Axis& a : r.histogram.axes) out.append(edges(a));
        return out;
      }, "The bin edges of each axis (bins + 1 each); a bin holds [edge, next edge), the last one both")
      .def_property_readonly("quantities", [](const stats::HistogramResult& r) {
        std::vector<std::string> q;
        for (const hist::Axis& a : r.histogram.axes) q.emplace_back(quantity_name(a.quantity));
        return q;
      })
      .def_property_readonly("ranges", [](const stats::HistogramResult& r) {
        std::vector<std::pair<double, double>> out;
        for (const hist::Axis& a : r.histogram.axes) out.emplace_back(a.min, a.max);
        return out;
      })
      .def_property_readonly("exact_ranges", [](const stats::HistogramResult& r) {
        std::vector<std::pair<double, double>> out;
        for (const hist::Axis& a : r.histogram.axes)
          out.emplace_back(a.clipped ? std::pair{a.exact_min, a.exact_max} : std::pair{a.min, a.max});
        return out;
      }, "Each axis's data extent where the automatic range cut a vanishing tail (range=\"exact\" "
         "draws it), else its range")
      .def_property_readonly("clipped", [](const stats::HistogramResult& r) {
        std::vector<bool> out;
        for (const hist::Axis& a : r.histogram.axes) out.push_back(a.clipped);
        return out;
      }, "Per axis: whether the automatic range ended before the data (METHODS.md §5)")
      .def_property_readonly("overflow", [](py::object self) { return edge_row(self, true); },
                             "Counts of the samples above the last axis, per bin of the others "
                             "(indexed [ix, iy]; a 1-element array for 1D), a read-only view; "
                             "zeros when there are none")
      .def_property_readonly("underflow", [](py::object self) { return edge_row(self, false); },
                             "As overflow, for the samples below the last axis")
      .def_property_readonly("samples", [](const stats::HistogramResult& r) { return r.histogram.samples; },
                             "Samples counted in a bin")
      .def_property_readonly("out_of_range", [](const stats::HistogramResult& r) { return r.histogram.out_of_range; })
      .def_property_readonly("nonfinite", [](const stats::HistogramResult& r) { return r.histogram.nonfinite; })
      .def_property_readonly("excluded", [](const stats::HistogramResult& r) { return r.histogram.excluded; },
                             "Samples the outlier filter dropped")
      .def_property_readonly("degenerate", [](const stats::HistogramResult& r) { return r.degenerate; },
                             "Mesh neighbourhoods solved by pseudo-inverse")
      .def_property_readonly("widened", [](const stats::HistogramResult& r) { return r.widened; },
                             "Mesh samples whose ill-conditioned k-NN fit was refitted on the mesh's 1- or 2-ring")
      .def_property_readonly("gradient", [](const stats::HistogramResult& r) { return r.gradient; },
                             "The gradient estimator used ('' when no axis needs one)")
      .def("png", [](const stats::HistogramResult& r, bool log_counts) { return png_of(r.histogram, log_counts); },
           py::arg("log_counts") = true, "The picture `volsig hist -o FILE.png` draws, as PNG bytes")
      .def("_repr_png_", [](const stats::HistogramResult& r) { return png_of(r.histogram, true); })
      .def("__repr__", [](const stats::HistogramResult& r) {
        std::ostringstream s;
        s << "<volsig.Histogram";
        for (const hist::Axis& a : r.histogram.axes) s << " " << quantity_name(a.quantity) << "[" << a.bins << "]";
        s << ", " << r.histogram.samples << " samples>";
        return s.str();
      });

  m.def("histogram", [](const PyDataset& d, const std::string& x, const std::optional<std::string>& y,
                        const std::optional<std::string>& z, const py::object& bins, const py::object& range_x,
                        const py::object& range_y, const py::object& range_z, const std::optional<std::string>& gradient,
                        const std::string& second, std::size_t k, const std::string& neighbourhood, int smooth,
                        std::optional<double> outlier, std::size_t step, bool all_steps) {
    stats::HistogramRequest r = histogram_request(x, y, z, bins, range_x, range_y, range_z, step, all_steps);
    r.estimator = estimator_from(gradient, second, k, neighbourhood, smooth, outlier);
    return wait_for(d.engine->histogram_job(r));
  }, py::arg("dataset"), py::arg("x") = std::string(quantity_name(kHistogramDefaults.x)),
        py::arg("y") = std::string(quantity_name(*kHistogramDefaults.y)), py::arg("z") = py::none(),
        py::arg("bins") = kHistogramDefaults.bins_x, py::arg("range_x") = py::none(), py::arg("range_y") = py::none(),
        py::arg("range_z") = py::none(), py::arg("gradient") = py::none(),
        py::arg("second") = std::string(deriv::second_derivative_name(kEstimatorDefaults.second)),
        py::arg("k") = kEstimatorDefaults.k,
        py::arg("neighbourhood") = std::string(deriv::neighbourhood_name(kEstimatorDefaults.neighbourhood)),
        py::arg("smooth") = kEstimatorDefaults.smooth_levels, py::arg("outlier") = py::none(), py::arg("step") = 0,
        py::arg("all_steps") = false,
        (std::string("The histogram `volsig hist` computes. y=None gives a 1D histogram; bins is one count or one "
                     "per axis; a range is None (automatic), (min, max), or a string as --range-x takes it "
                     "('p0.5:p99.5' for percentiles); gradient=None picks per data kind; outlier=None is off. "
                     "Runs in the background; Ctrl+C cancels it.") +
         keywords({"x", "y", "z", "bins", "range_x", "range_y", "range_z", "gradient", "second", "k", "neighbourhood",
                   "smooth", "outlier", "step", "all_steps"}))
            .c_str());

  m.def("derive", [](const PyDataset& d, const std::optional<std::string>& gradient, const std::string& second,
                     std::size_t k, const std::string& neighbourhood, int smooth, std::size_t step) {
    stats::DeriveRequest r;
    r.estimator = estimator_from(gradient, second, k, neighbourhood, smooth, std::nullopt);
    r.time_step = step;
    stats::DeriveResult out = wait_for(d.engine->derive_job(r));
    const auto shape = sample_shape(d.data());
    py::dict result;
    result["values"] = sample_array(out.values, shape);
    result["gx"] = sample_array(out.derivatives.gx, shape);
    result["gy"] = sample_array(out.derivatives.gy, shape);
    result["gz"] = sample_array(out.derivatives.gz, shape);
    result["gradmag"] = sample_array(out.derivatives.gradmag, shape);
    result["d2"] = sample_array(out.derivatives.d2, shape);
    result["degenerate"] = out.derivatives.degenerate;
    result["widened"] = out.derivatives.widened;
    result["gradient"] = out.gradient;
    return result;
  }, py::arg("dataset"), py::arg("gradient") = py::none(),
        py::arg("second") = std::string(deriv::second_derivative_name(kEstimatorDefaults.second)),
        py::arg("k") = kEstimatorDefaults.k,
        py::arg("neighbourhood") = std::string(deriv::neighbourhood_name(kEstimatorDefaults.neighbourhood)),
        py::arg("smooth") = kEstimatorDefaults.smooth_levels, py::arg("step") = 0,
        ("The derivatives `volsig derive` writes, as a dict of float32 arrays in the dataset's shape: values "
         "(after smoothing), gx, gy, gz, gradmag, d2 (None with second='none'); and degenerate, widened, gradient. "
         "Runs in the background; Ctrl+C cancels it." +
         keywords({"gradient", "second", "k", "neighbourhood", "smooth", "step"}))
            .c_str());

  m.def("smooth", [](const PyDataset& d, int levels, std::size_t step, std::size_t k) {
    stats::EstimatorOptions e;
    e.smooth_levels = levels;
    e.k = k;
    return adopt(wait_for(d.engine->smoothed_job(step, e)), sample_shape(d.data()));
  }, py::arg("dataset"), py::arg("levels"), py::arg("step") = 0, py::arg("k") = kEstimatorDefaults.k,
        ("The values after `levels` of Gaussian smoothing, float32 in the dataset's shape. Runs in the "
         "background; Ctrl+C cancels it." + keywords({"levels", "step", "k"}))
            .c_str());
}

}  // namespace volsig::python
