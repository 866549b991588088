// numpy arguments of the bindings: checked shapes, no copies.
//
// Each helper takes what Python passed (any array-like), converts it to a
// C-contiguous float64 array only if it is not one already, and checks its
// shape and finiteness with a message that names the argument, so that bad
// input raises ValueError or TypeError before it reaches the core.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <string>

#include "zpm/math/types.hpp"

namespace zpm::bindings {

namespace py = pybind11;

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using ConstRowMap = Eigen::Map<const RowMatrix>;
using ConstVectorMap = Eigen::Map<const Eigen::VectorXd>;

inline std::string shape_text(const py::array& a) {
  std::string text = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) text += (d ? ", " : "") + std::to_string(a.shape(d));
  return text + (a.ndim() == 1 ? ",)" : ")");
}

// value as a float64 C-contiguous array; TypeError naming the argument if it is not real numbers.
inline DoubleArray as_double_array(const py::handle& value, const char* name) {
  if (DoubleArray::check_(value)) return py::reinterpret_borrow<DoubleArray>(value);  // float64, C order: as is
  if (py::isinstance<py::array>(value) && py::reinterpret_borrow<py::array>(value).dtype().kind() == 'c')
    throw py::type_error(std::string(name) + " must be real, got complex values");
  DoubleArray array = DoubleArray::ensure(value);
  if (!array) {
    PyErr_Clear();
    throw py::type_error(std::string(name) + " must be an array of real numbers, got " +
                         std::string(py::str(py::type::handle_of(value).attr("__name__"))));
  }
  return array;
}

inline void require_finite(const double* data, py::ssize_t size, const char* name) {
  if (!ConstVectorMap(data, size).allFinite()) throw py::value_error(std::string(name) + " must be finite (no NaN or inf)");
}

// A (n,) vector argument.
inline ConstVectorMap vector_arg(const DoubleArray& a, const char* name, Eigen::Index n) {
  if (a.ndim() != 1 || a.shape(0) != n)
    throw py::value_error(std::string(name) + " must have shape (" + std::to_string(n) + ",), got " + shape_text(a));
  require_finite(a.data(), a.size(), name);
  return ConstVectorMap(a.data(), n);
}

// A (k, cols) matrix argument, k >= min_rows (cols < 0: any).
inline ConstRowMap matrix_arg(const DoubleArray& a, const char* name, Eigen::Index cols, Eigen::Index min_rows = 0) {
  if (a.ndim() != 2 || (cols >= 0 && a.shape(1) != cols) || a.shape(0) < min_rows)
    throw py::value_error(std::string(name) + " must have shape (k, " + (cols >= 0 ? std::to_string(cols) : "m") +
                          ")" + (min_rows > 0 ? " with k >= " + std::to_string(min_rows) : "") + ", got " +
                          shape_text(a));
  require_finite(a.data(), a.size(), name);
  return ConstRowMap(a.data(), a.shape(0), a.shape(1));
}

// An array of exactly the given shape (any number of axes); its data, row-major.
inline const double* shaped_arg(const DoubleArray& a, const char* name, std::initializer_list<py::ssize_t> shape) {
  bool ok = a.ndim() == static_cast<py::ssize_t>(shape.size());
  std::string expected = "(";
  py::ssize_t d = 0;
  for (py::ssize_t extent : shape) {
    ok = ok && a.shape(d) == extent;
    expected += (d++ ? ", " : "") + std::to_string(extent);
  }
  if (!ok) throw py::value_error(std::string(name) + " must have shape " + expected + "), got " + shape_text(a));
  require_finite(a.data(), a.size(), name);
  return a.data();
}

// A new C-contiguous array of the given shape, and an Eigen view of it as rows x cols.
inline DoubleArray new_array(std::initializer_list<py::ssize_t> shape) { return DoubleArray(std::vector<py::ssize_t>(shape)); }

inline Eigen::Map<RowMatrix> as_rows(DoubleArray& a, Eigen::Index rows, Eigen::Index cols) {
  return Eigen::Map<RowMatrix>(a.mutable_data(), rows, cols);
}

// A map of shapes: map(shape, out) writes rows x n for one shape (n,), given
// as argument `name`; a batch (k, n) gives (k, rows, n) in one loop without
// the GIL (a callback model takes it back).
template <class Map>
DoubleArray map_shapes(const DoubleArray& q, const char* name, Eigen::Index rows, Eigen::Index n, Map&& map) {
  if (q.ndim() != 2) {
    const ConstVectorMap shape = vector_arg(q, name, n);
    DoubleArray out = new_array({rows, n});
    Eigen::Map<RowMatrix> block = as_rows(out, rows, n);
    map(shape, block);
    return out;
  }
  const ConstRowMap shapes = matrix_arg(q, name, n);
  const Eigen::Index k = shapes.rows();
  DoubleArray out = new_array({k, rows, n});
  Eigen::Map<RowMatrix> blocks = as_rows(out, rows * k, n);
  py::gil_scoped_release release;
  for (Eigen::Index i = 0; i < k; ++i) {
    auto block = blocks.middleRows(rows * i, rows);
    map(ConstVectorMap(shapes.data() + i * n, n), block);
  }
  return out;
}

}  // namespace zpm::bindings
