// SPDX-License-Identifier: MIT
#pragma once
// NumPy arrays over volsig's own buffers, without copies: a vector moved into an array
// lives as long as the array; a view of a buffer something else owns keeps that owner
// alive (the array's base) and is read-only when the owner's data must not change.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace volsig::python {

namespace py = pybind11;

// Strides in bytes of a C-ordered array of `shape` with elements of `item` bytes.
std::vector<py::ssize_t> c_strides(const std::vector<py::ssize_t>& shape, py::ssize_t item);

// Shape and strides that index an x-fastest buffer of `bins` per axis as [ix, iy, iz]
// (numpy.histogramdd's order), each element `item` bytes.
struct Layout {
  std::vector<py::ssize_t> shape, strides;
};
Layout x_fastest(const std::vector<int>& bins, py::ssize_t item);

// The vector's storage as an array of `shape` (C order), owned by the array from now on.
template <class T>
py::array_t<T> adopt(std::vector<T>&& values, std::vector<py::ssize_t> shape) {
  auto* owned = new std::vector<T>(std::move(values));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, c_strides(shape, sizeof(T)), owned->data(), owner);
}

// An array over `data`, which `owner` keeps alive.
template <class T>
py::array_t<T> view(const T* data, std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides,
                    py::handle owner, bool writeable) {
  py::array_t<T> a(shape, strides, data, owner);
  if (!writeable) a.attr("setflags")(py::arg("write") = false);
  return a;
}

// A Python object that holds a shared_ptr, as the base of views into what it points at.
template <class T>
py::capsule keep_alive(std::shared_ptr<T> p) {
  auto* holder = new std::shared_ptr<T>(std::move(p));
  return py::capsule(holder, [](void* h) { delete static_cast<std::shared_ptr<T>*>(h); });
}

// `values` as float32, C-contiguous: the array itself when it already is, else one copy
// converted (NumPy's own casting rules; integers and float64 are accepted).
py::array_t<float, py::array::c_style> as_float32(const py::array& values, const char* field);

}  // namespace volsig::python
