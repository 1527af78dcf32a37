#pragma once
// Shared by the pybind11 modules (_dgpc, and the exact reference's _dgpc_exact):
// numpy arrays to the core's mesh arrays and back, with the checks that name
// the argument at fault, and InvalidInput as ValueError.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <cstdint>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "dgpc/errors.h"

namespace dgpc::python {

namespace py = pybind11;

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// Any array-like (lists too) becomes an array; the dtype checks still apply.
inline py::array as_array(const py::object& o) { return py::module_::import("numpy").attr("asarray")(o); }

/// A 1-D int32/int64 array as 32-bit indices. Index arrays must already be
/// integers: forcecast would silently truncate floats.
inline std::vector<int> to_indices(const py::object& in, const char* name) {
  const py::array a = as_array(in);
  if (a.ndim() != 1) throw InvalidInput(std::string(name) + " must be 1-dimensional");
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u')
    throw InvalidInput(std::string(name) + " must be an int32 or int64 array, got dtype " +
                       std::string(py::str(a.dtype())));
  if (kind == 'u' && a.itemsize() == 8) {  // uint64 past 2^63 would wrap in int64
    const auto u = py::array_t<std::uint64_t, py::array::c_style | py::array::forcecast>::ensure(a);
    const std::uint64_t* p = u.data();
    for (py::ssize_t k = 0; k < u.size(); ++k)
      if (p[k] > static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
        throw InvalidInput(std::string(name) + "[" + std::to_string(k) + "] = " + std::to_string(p[k]) +
                           " does not fit in 32 bits");
  }
  const auto wide = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
  std::vector<int> out(static_cast<size_t>(wide.size()));
  const std::int64_t* p = wide.data();
  for (py::ssize_t k = 0; k < wide.size(); ++k) {
    if (p[k] < std::numeric_limits<int>::min() || p[k] > std::numeric_limits<int>::max())
      throw InvalidInput(std::string(name) + "[" + std::to_string(k) + "] = " + std::to_string(p[k]) +
                         " does not fit in 32 bits");
    out[static_cast<size_t>(k)] = static_cast<int>(p[k]);
  }
  return out;
}

/// A Python integer (int, numpy integer, anything with __index__; not a float
/// or a string) as a 32-bit index.
inline int to_index(const py::handle& h, const char* name) {
  if (PyFloat_Check(h.ptr()) || !PyIndex_Check(h.ptr()))
    throw InvalidInput(std::string(name) + " must be an integer, got " + std::string(py::str(py::repr(h))));
  const py::object i = py::reinterpret_steal<py::object>(PyNumber_Index(h.ptr()));
  if (!i) throw py::error_already_set();
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
  if (overflow != 0 || v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    throw InvalidInput(std::string(name) + " = " + std::string(py::str(i)) + " is out of range");
  return static_cast<int>(v);
}

/// A real number (int, float, numpy scalar; not a string) as a double.
inline double to_real(const py::handle& h, const char* name) {
  if (PyUnicode_Check(h.ptr()) || PyBytes_Check(h.ptr()) || !PyNumber_Check(h.ptr()) || PyComplex_Check(h.ptr()))
    throw InvalidInput(std::string(name) + " must be a number, got " + std::string(py::str(py::repr(h))));
  const double x = PyFloat_AsDouble(h.ptr());
  if (x == -1.0 && PyErr_Occurred()) {
    PyErr_Clear();
    throw InvalidInput(std::string(name) + " must be a number, got " + std::string(py::str(py::repr(h))));
  }
  return x;
}

/// A vector of exactly 3 numbers: shape (3,), not (1, 3).
inline glm::dvec3 to_vec3(const py::object& in, const char* name) {
  py::array a;
  try {
    a = as_array(in);
  } catch (const py::error_already_set&) {
    throw InvalidInput(std::string(name) + " must have 3 components (numbers)");
  }
  const char kind = a.dtype().kind();
  if (a.ndim() != 1 || a.shape(0) != 3 || (kind != 'f' && kind != 'i' && kind != 'u'))
    throw InvalidInput(std::string(name) + " must have 3 components (shape (3,)), got shape " +
                       std::string(py::str(py::tuple(py::cast(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()))))) +
                       " of dtype " + std::string(py::str(a.dtype())));
  const auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  return {d.data()[0], d.data()[1], d.data()[2]};
}

/// (n, 3) float32/float64 positions.
inline std::vector<glm::dvec3> to_positions(const py::object& in) {
  const py::array a = as_array(in);
  if (a.dtype().kind() != 'f')
    throw InvalidInput("positions must be float32 or float64, got dtype " + std::string(py::str(a.dtype())));
  const Doubles p = Doubles::ensure(a);
  if (p.ndim() != 2 || p.shape(1) != 3) throw InvalidInput("positions must have shape (n, 3)");
  std::vector<glm::dvec3> xyz(static_cast<size_t>(p.shape(0)));
  const double* d = p.data();
  for (size_t v = 0; v < xyz.size(); ++v) xyz[v] = {d[3 * v], d[3 * v + 1], d[3 * v + 2]};
  return xyz;
}

/// A vector as a new 1-D array of element type Out (In's by default).
template <class In, class Out = In>
py::array_t<Out> array_of(const std::vector<In>& v) {
  py::array_t<Out> out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

/// InvalidInput from the core becomes ValueError carrying its message.
inline void translate_invalid_input() {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidInput& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
}

}  // namespace dgpc::python
