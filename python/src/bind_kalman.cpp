// Python bindings of the constant-velocity Kalman filter (cgakin/control/kalman.hpp),
// in cgakin._core.control, re-exported as cgakin.control.ConstantVelocityKalman.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <limits>
#include <string>

#include "bind.hpp"
#include "cgakin/control/kalman.hpp"
#include "numpy_util.hpp"

namespace py = pybind11;
using namespace cgakin;
using namespace cgakin::py_util;

namespace {

/// A whole number >= 1 (a Python or numpy integer, or a float with no fraction), else ValueError.
int dims_of(const py::handle& obj) {
  if (py::isinstance<py::bool_>(obj) || py::isinstance<py::str>(obj))
    throw std::invalid_argument("dims: expected a whole number >= 1, got " + py::repr(obj).cast<std::string>());
  double d;
  try {
    d = py::float_(py::reinterpret_borrow<py::object>(obj)).cast<double>();
  } catch (const py::error_already_set&) {
    throw std::invalid_argument("dims: expected a whole number >= 1, got " + py::repr(obj).cast<std::string>());
  }
  if (!std::isfinite(d) || d != std::floor(d) || d < 1 || d > 1e6)
    throw std::invalid_argument("dims: expected a whole number >= 1, got " + py::repr(obj).cast<std::string>());
  return static_cast<int>(d);
}

/// A scalar (the same for every dimension) or an array (dims,) of q or r.
Eigen::VectorXd per_dim(const py::handle& obj, int m, const char* what) {
  darray a = to_darray(obj, what);
  if (a.ndim() == 0 || (a.ndim() == 1 && a.shape(0) == 1)) return Eigen::VectorXd::Constant(m, a.data()[0]);
  if (a.ndim() != 1 || a.shape(0) != m)
    throw std::invalid_argument(std::string(what) + ": expected a scalar or shape (" + std::to_string(m) +
                                ",), got " + shape_str(a));
  return Eigen::Map<const Eigen::VectorXd>(a.data(), m);
}

/// A measurement z: shape (dims,), finite.
Eigen::VectorXd measurement(const ConstantVelocityKalman& f, const py::handle& obj, const char* what = "z") {
  darray a = vec(obj, f.dims(), what);
  return Eigen::Map<const Eigen::VectorXd>(a.data(), f.dims());
}

py::array_t<double> arr(const Eigen::VectorXd& v) {
  py::array_t<double> a(v.size());
  std::copy(v.data(), v.data() + v.size(), a.mutable_data());
  return a;
}

py::array_t<double> covariances(const ConstantVelocityKalman& f) {
  py::array_t<double> a({static_cast<py::ssize_t>(f.dims()), py::ssize_t{2}, py::ssize_t{2}});
  auto m = a.mutable_unchecked<3>();
  for (int i = 0; i < f.dims(); ++i) {
    const Eigen::Matrix2d P = f.covariance(i);
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c) m(i, r, c) = P(r, c);
  }
  return a;
}

py::tuple pickle_state(const ConstantVelocityKalman& f) {
  const ConstantVelocityKalmanState s = f.state();
  return py::make_tuple(arr(f.process_noise()), arr(f.measurement_std()), f.initial_velocity_std(), s.stage, s.delta,
                        s.nis, arr(s.x), arr(s.v), arr(s.p11), arr(s.p12), arr(s.p22), arr(s.p1), arr(s.innovation));
}

Eigen::VectorXd unpickled(const py::handle& obj, int m) {
  darray a = to_darray(obj, "state");
  if (a.ndim() != 1 || a.shape(0) != m) throw std::invalid_argument("ConstantVelocityKalman: corrupt pickled state");
  return Eigen::Map<const Eigen::VectorXd>(a.data(), m);  // NaN and inf are legitimate entries of the state
}

ConstantVelocityKalman unpickle_state(const py::tuple& t) {
  if (t.size() != 13) throw std::invalid_argument("ConstantVelocityKalman: corrupt pickled state");
  const darray q = to_darray(t[0], "q"), r = to_darray(t[1], "r");
  const int m = static_cast<int>(q.size());
  ConstantVelocityKalman f(Eigen::Map<const Eigen::VectorXd>(q.data(), m),
                           Eigen::Map<const Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size())),
                           t[2].cast<double>());
  ConstantVelocityKalmanState s;
  s.stage = t[3].cast<int>(), s.delta = t[4].cast<double>(), s.nis = t[5].cast<double>();
  s.x = unpickled(t[6], m), s.v = unpickled(t[7], m), s.p11 = unpickled(t[8], m), s.p12 = unpickled(t[9], m);
  s.p22 = unpickled(t[10], m), s.p1 = unpickled(t[11], m), s.innovation = unpickled(t[12], m);
  f.set_state(s);
  return f;
}

}  // namespace

void wrap_kalman(py::module_& m) {
  py::class_<ConstantVelocityKalman>(m, "ConstantVelocityKalman", R"doc(
Constant-velocity Kalman filter on ``dims`` independent coordinates (a 3-D target:
3; n image points: 2n), for the feed-forward of a servo.

Model per coordinate: state (x, v), x' = v, v' = w with w white noise of spectral
density ``q`` (length^2/s^3: the continuous white-noise-acceleration model),
discretized exactly over each step T: F = [[1, T], [0, 1]],
Q = q [[T^3/3, T^2/2], [T^2/2, T]]; measurement z = x + n, n of standard deviation
``r`` (length).  ``q`` and ``r`` are scalars or arrays (dims,).  The steady-state
gains depend on the tracking index lambda = sqrt(q T^3) / r only.

Start: the first measurement sets the position.  With ``initial_velocity_std`` =
inf (default) the velocity is unknown until a second measurement at a later time,
then v = (z2 - z1) / D exactly (the two-point start, the limit of an infinite prior
variance); a finite value starts the ordinary filter from v = 0 with that standard
deviation (length/s).

``predict(dt)``, ``update(z)``, ``step(dt, z=None)`` (z None: a missing measurement,
predict only), ``reset()``; ``position``, ``velocity`` (dims,), ``covariance``
(dims, 2, 2); ``nis(z)`` (the normalized innovation squared of a measurement,
chi-square with dims degrees of freedom under the model: a gate) and ``last_nis``.
Bad parameters, shapes or non-finite values raise ValueError.  Picklable with its
state.)doc")
      .def(py::init([](const py::object& dims, const py::object& q, const py::object& r, double s0) {
             const int n = dims_of(dims);
             return ConstantVelocityKalman(per_dim(q, n, "q"), per_dim(r, n, "r"), s0);
           }),
           py::arg("dims"), py::arg("q"), py::arg("r"),
           py::arg("initial_velocity_std") = std::numeric_limits<double>::infinity(),
           "dims (whole number >= 1), q (>= 0, length^2/s^3) and r (> 0, length): scalars or (dims,); "
           "initial_velocity_std (> 0, length/s; inf: the two-point start). ValueError for bad values.")
      .def_property_readonly("dims", &ConstantVelocityKalman::dims, "The number of coordinates filtered.")
      .def_property_readonly("q", [](const ConstantVelocityKalman& f) { return arr(f.process_noise()); },
                             "(dims,) the acceleration's spectral density per coordinate (length^2/s^3).")
      .def_property_readonly("r", [](const ConstantVelocityKalman& f) { return arr(f.measurement_std()); },
                             "(dims,) the measurement's standard deviation per coordinate (length).")
      .def_property_readonly("initial_velocity_std", &ConstantVelocityKalman::initial_velocity_std,
                             "The velocity's prior standard deviation (length/s; inf: the two-point start).")
      .def_property_readonly("stage", &ConstantVelocityKalman::stage,
                             "0: no measurement yet; 1: a position, the velocity unknown; 2: both estimated.")
      .def_property_readonly("has_velocity", &ConstantVelocityKalman::has_velocity,
                             "True once the velocity is estimated (stage 2).")
      .def_property_readonly("position", [](const ConstantVelocityKalman& f) { return arr(f.position()); },
                             "(dims,) the estimated position (NaN before any measurement).")
      .def_property_readonly("velocity", [](const ConstantVelocityKalman& f) { return arr(f.velocity()); },
                             "(dims,) the estimated velocity (length/s; 0 until it is estimated).")
      .def_property_readonly("covariance", &covariances,
                             "(dims, 2, 2) the covariance of (position, velocity) per coordinate (inf where unknown).")
      .def_property_readonly("last_nis", &ConstantVelocityKalman::last_nis,
                             "The normalized innovation squared of the last update (NaN if it started the filter).")
      .def_property_readonly("innovation", [](const ConstantVelocityKalman& f) { return arr(f.innovation()); },
                             "(dims,) z - the predicted position at the last update (NaN if none).")
      .def("predict", &ConstantVelocityKalman::predict, py::arg("dt"),
           "Time update over dt (s, finite, > 0). ValueError for a bad dt.")
      .def("update", [](ConstantVelocityKalman& f, const py::object& z) { f.update(measurement(f, z)); },
           py::arg("z"), "Measurement update with z (dims,), finite. ValueError for a bad z.")
      .def("step", [](ConstantVelocityKalman& f, double dt, const py::object& z) {
            if (z.is_none()) {
              f.step(dt, nullptr);
            } else {
              const Eigen::VectorXd zz = measurement(f, z);
              f.step(dt, &zz);
            }
          }, py::arg("dt"), py::arg("z") = py::none(),
          "predict(dt), then update(z) unless z is None (a missing measurement: predict only).")
      .def("reset", &ConstantVelocityKalman::reset, "Forget every measurement (back to stage 0).")
      .def("nis", [](const ConstantVelocityKalman& f, const py::object& z) { return f.nis(measurement(f, z)); },
           py::arg("z"),
           "The normalized innovation squared sum_i (z_i - x_i)^2 / (P11_i + r_i^2) of z (dims,) against the "
           "prediction (NaN before the velocity is known): compare with a chi-square quantile of dims degrees of "
           "freedom to gate outliers.")
      .def("__repr__", [](const ConstantVelocityKalman& f) {
        return "ConstantVelocityKalman(dims=" + std::to_string(f.dims()) + ", stage=" + std::to_string(f.stage()) +
               ")";
      })
      .def(py::pickle(&pickle_state, &unpickle_state));
}
