// Shared helpers for checked numpy arrays at the Python boundary (docs/design.md section 2).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace cgakin::py_util {

namespace py = pybind11;
// ALIGNED too: a C-contiguous float64 array need not be 8-byte aligned (np.frombuffer at an
// odd offset, an array unpickled out of a Dask/pickle-5 buffer); reading it through double*
// is undefined (UBSan, make sanitize), so numpy copies such an array into an aligned one.
using darray = py::array_t<double, py::array::c_style | py::array::forcecast | py::detail::npy_api::NPY_ARRAY_ALIGNED_>;

inline std::string shape_str(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    if (i) s += ",";
    s += std::to_string(a.shape(i));
  }
  if (a.ndim() == 1) s += ",";
  return s + ")";
}

/// Convert to a C-contiguous double array; ValueError for non-numeric input and for
/// dtypes that would convert silently but wrongly (complex: the imaginary part dropped;
/// strings: parsed; objects, dates): only real numbers (float, int, uint, bool) pass.
inline darray to_darray(const py::handle& obj, const char* what) {
  const py::array raw = py::array::ensure(obj);
  if (!raw) throw std::invalid_argument(std::string(what) + ": expected a numeric array");
  const char kind = raw.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u' && kind != 'b')
    throw std::invalid_argument(std::string(what) + ": expected a real numeric array, got dtype " +
                                py::str(raw.dtype()).cast<std::string>());
  darray a = darray::ensure(raw);
  if (!a) throw std::invalid_argument(std::string(what) + ": expected a numeric array");
  return a;
}

/// Raise ValueError naming `what` if any entry is NaN or infinite.
inline void check_finite(const darray& a, const char* what) {
  const double* p = a.data();
  for (py::ssize_t i = 0, n = a.size(); i < n; ++i)
    if (!std::isfinite(p[i]))
      throw std::invalid_argument(std::string(what) + " contains NaN or infinity (entry " + std::to_string(i) + ")");
}

/// A finite array of shape (n,), else ValueError naming it.
inline darray vec(const py::handle& obj, py::ssize_t n, const char* what) {
  darray a = to_darray(obj, what);
  if (a.ndim() != 1 || a.shape(0) != n)
    throw std::invalid_argument(std::string(what) + ": expected shape (" + std::to_string(n) + ",), got " + shape_str(a));
  check_finite(a, what);
  return a;
}

/// The array of `obj` as float64, raising ValueError naming `what` for NaN or infinity.
inline darray checked(const py::handle& obj, const char* what) {
  darray a = to_darray(obj, what);
  check_finite(a, what);
  return a;
}

/// Accept shape (k,) as a single item or (N,k) as a batch; returns N (or -1 for a single item).
inline py::ssize_t item_or_batch(const darray& a, py::ssize_t k, const char* what) {
  if (a.ndim() == 1 && a.shape(0) == k) return -1;
  if (a.ndim() == 2 && a.shape(1) == k) return a.shape(0);
  throw std::invalid_argument(std::string(what) + ": expected shape (" + std::to_string(k) + ",) or (N," +
                              std::to_string(k) + "), got " + shape_str(a));
}

}  // namespace cgakin::py_util
