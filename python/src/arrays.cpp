// SPDX-License-Identifier: MIT
#include "arrays.hpp"

#include <string>

#include "volsig/error.hpp"

namespace volsig::python {

std::vector<py::ssize_t> c_strides(const std::vector<py::ssize_t>& shape, py::ssize_t item) {
  std::vector<py::ssize_t> strides(shape.size());
  py::ssize_t step = item;
  for (std::size_t i = shape.size(); i-- > 0;) {
    strides[i] = step;
    step *= shape[i];
  }
  return strides;
}

Layout x_fastest(const std::vector<int>& bins, py::ssize_t item) {
  Layout l;
  py::ssize_t stride = item;
  for (const int b : bins) {
    l.shape.push_back(b);
    l.strides.push_back(stride);
    stride *= b;
  }
  return l;
}

py::array_t<float, py::array::c_style> as_float32(const py::array& values, const char* field) {
  const char kind = values.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u' && kind != 'b')
    throw Error("", field, std::string("expected a numeric array, got dtype '") +
                               py::str(values.dtype()).cast<std::string>() + "'");
  return py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(values);
}

}  // namespace volsig::python
