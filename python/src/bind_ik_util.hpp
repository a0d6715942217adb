// Helpers shared by the ik layer's binding sources (bind_ik.cpp, bind_ik_arms.cpp): shape
// checks, joint limits, the answer tuple of one IK call, the batch arrays in fixed branch
// slots, and forward kinematics of one or N joint vectors.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cgakin/ik/reachability.hpp"
#include "numpy_util.hpp"

namespace cgakin::bind_ik_util {

namespace py = pybind11;
using namespace cgakin::py_util;

inline void require_shape(const darray& a, std::initializer_list<py::ssize_t> shape, const char* what, const char* expected) {
  bool ok = a.ndim() == static_cast<py::ssize_t>(shape.size());
  int i = 0;
  for (auto s : shape) ok = ok && a.shape(i++) == s;
  if (!ok) throw std::invalid_argument(std::string(what) + ": expected shape " + expected + ", got " + shape_str(a));
}

inline Eigen::Vector3d vec3(const py::handle& obj, const char* what) {
  darray a = checked(obj, what);
  require_shape(a, {3}, what, "(3,)");
  return Eigen::Vector3d(a.at(0), a.at(1), a.at(2));
}

template <std::size_t N>
std::array<double, N> limits(const py::object& obj, const char* what, const std::array<double, N>& fallback) {
  if (obj.is_none()) return fallback;
  darray a = checked(obj, what);
  const std::string shape = "(" + std::to_string(N) + ",)";
  require_shape(a, {static_cast<py::ssize_t>(N)}, what, shape.c_str());
  std::array<double, N> v;
  for (std::size_t i = 0; i < N; ++i) v[i] = a.at(i);
  return v;
}

template <class Result, int Dof>
py::tuple result_tuple(const Result& r, std::string (*label)(unsigned)) {
  py::array_t<double> q({static_cast<py::ssize_t>(r.count), static_cast<py::ssize_t>(Dof)});
  py::array_t<bool> ok(r.count);
  py::list labels;
  for (int k = 0; k < r.count; ++k) {
    for (int j = 0; j < Dof; ++j) q.mutable_at(k, j) = r.q[k][j];
    ok.mutable_at(k) = r.within_limits[k];
    labels.append(label(r.branch[k]));
  }
  return py::make_tuple(reach_name(r.reach), reach_reason_text(r.reason), q, labels, ok);
}

inline py::array_t<double> pose_array(const double T[16]) {
  py::array_t<double> a({4, 4});
  std::copy(T, T + 16, a.mutable_data());
  return a;
}

/// Batch answers in fixed branch slots: slot k holds the branch with slot label k of every
/// item (NaN and valid = False where that branch does not exist).
struct BatchArrays {
  py::array_t<double> sol;
  py::array_t<bool> valid, inside;
  py::array_t<int> reach, reason, extra;
  BatchArrays(py::ssize_t n, int slots, int dof)
      : sol({n, py::ssize_t(slots), py::ssize_t(dof)}), valid({n, py::ssize_t(slots)}), inside({n, py::ssize_t(slots)}),
        reach(n), reason(n), extra(n) {}
  py::dict dict(const std::vector<std::string>& labels) const {
    py::dict d;
    d["solutions"] = sol, d["valid"] = valid, d["within_limits"] = inside;
    d["reach_code"] = reach, d["reason_code"] = reason, d["extra"] = extra, d["labels"] = labels;
    return d;
  }
};

// Fills item i of the batch from one answer; slot_of maps branch bits to a slot.  A second
// answer for an occupied slot (only where several arm planes solve one pose) is counted in
// extra[i], not stored.
template <class Result, class SlotOf>
void store_item(const Result& r, py::ssize_t i, int slots, int dof, SlotOf slot_of, double* sp, bool* vp, bool* ip,
                int* rp, int* wp, int* ep) noexcept {
  for (int k = 0; k < slots; ++k) {
    vp[slots * i + k] = ip[slots * i + k] = false;
    for (int j = 0; j < dof; ++j) sp[(slots * i + k) * dof + j] = NAN;
  }
  int extra = 0;
  for (int m = 0; m < r.count; ++m) {
    const int k = slot_of(r.branch[m]);
    if (k < 0 || k >= slots || vp[slots * i + k]) {
      ++extra;
      continue;
    }
    vp[slots * i + k] = true;
    ip[slots * i + k] = r.within_limits[m];
    for (int j = 0; j < dof; ++j) sp[(slots * i + k) * dof + j] = r.q[m][j];
  }
  rp[i] = static_cast<int>(r.reach);
  wp[i] = static_cast<int>(r.reason);
  ep[i] = extra;
}

template <class Model, int Dof>
py::object fk_any(const Model& model, const py::object& qo) {
  darray q = checked(qo, "q");
  const py::ssize_t n = item_or_batch(q, Dof, "q");
  if (n < 0) {
    double T[16];
    model.fk(q.data(), T);
    return pose_array(T);
  }
  py::array_t<double> out({n, py::ssize_t(4), py::ssize_t(4)});
  const double* qp = q.data();
  double* op = out.mutable_data();
  {
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) model.fk(qp + Dof * i, op + 16 * i);
  }
  return out;
}

}  // namespace cgakin::bind_ik_util
