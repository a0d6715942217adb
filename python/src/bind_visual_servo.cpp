// Python bindings of VisualServo (cgakin/control/visual_servo.hpp): cgakin._core.control.VisualServo,
// VisualServoOptions and ServoResult, re-exported by cgakin.control.  Poses are 4 x 4 homogeneous
// matrices (x' = R x + t), features numpy arrays with their shapes checked; the steps release the GIL.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>
#include <vector>

#include "bind.hpp"
#include "cgakin/control/visual_servo.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "numpy_util.hpp"
#include "pose_util.hpp"

namespace py = pybind11;
using namespace cgakin;
using namespace cgakin::py_util;

namespace {

/// q as a (dof,) array (None or empty for a free camera).
darray joints(const VisualServo& s, const py::object& q) {
  const auto n = static_cast<py::ssize_t>(s.mount() == ServoMount::free_camera ? 0 : s.dof());
  if (q.is_none()) {
    if (n != 0) throw std::invalid_argument("q: expected shape (" + std::to_string(n) + ",), got None");
    return darray(0);
  }
  return vec(q, n, "q");
}

darray points_arg(const py::handle& obj, py::ssize_t n, const char* what) {
  darray a = to_darray(obj, what);
  if (a.ndim() != 2 || a.shape(1) != 2 || (n >= 0 && a.shape(0) != n))
    throw std::invalid_argument(std::string(what) + ": expected shape (" + (n >= 0 ? std::to_string(n) : "n") +
                                ", 2), got " + shape_str(a));
  return a;
}

darray optional_vec(const py::object& obj, py::ssize_t n, const char* what) {
  return obj.is_none() ? darray(0) : vec(obj, n, what);
}

/// Copies of the data's results (the data is reused by the next step).
struct ServoResult {
  Eigen::VectorXd rates, error;
  Eigen::Matrix<double, 6, 1> twist;
  Eigen::MatrixXd interaction, jacobian;
  std::string status;
  bool saturated = false, limited = false, singular = false;
  int points = 0, rank = 0;
  double condition = 0, damping = 0, error_norm = 0;
};

ServoResult result_of(const VisualServoData& d) {
  ServoResult r;
  r.rates = d.rates, r.error = d.error, r.twist = d.twist, r.interaction = d.interaction, r.jacobian = d.jacobian;
  r.status = to_string(d.status);
  r.saturated = d.saturated, r.limited = d.limited, r.singular = d.singular;
  r.points = d.points, r.rank = d.rank, r.condition = d.condition, r.damping = d.damping, r.error_norm = d.error_norm;
  return r;
}

VisualServoOptions options_of(double gain, const std::string& interaction, double pinv_threshold, double damping,
                              double singular_threshold, const py::object& max_rate, bool joint_limits,
                              double limit_avoidance_gain, double limit_avoidance_band, int min_points) {
  VisualServoOptions o;
  o.gain = gain, o.interaction = interaction_choice_from_string(interaction), o.pinv_threshold = pinv_threshold;
  o.damping = damping, o.singular_threshold = singular_threshold, o.joint_limits = joint_limits;
  o.limit_avoidance_gain = limit_avoidance_gain, o.limit_avoidance_band = limit_avoidance_band;
  o.min_points = min_points;
  if (!max_rate.is_none()) {
    darray a = to_darray(max_rate, "max_rate");
    if (a.ndim() != 1) throw std::invalid_argument("max_rate: expected shape (dof,), got " + shape_str(a));
    o.max_rate.assign(a.data(), a.data() + a.size());
  }
  // Check the scalar options now (a free camera's servo checks them all); max_rate's length is checked
  // against the servo's dof when one is built.
  VisualServoOptions scalars = o;
  scalars.max_rate.clear();
  (void)VisualServo::free_camera(scalars);
  return o;
}

py::dict options_dict(const VisualServoOptions& o) {
  py::dict d;
  d["gain"] = o.gain, d["interaction"] = to_string(o.interaction), d["pinv_threshold"] = o.pinv_threshold;
  d["damping"] = o.damping, d["singular_threshold"] = o.singular_threshold;
  d["max_rate"] = o.max_rate.empty() ? py::object(py::none()) : py::cast(o.max_rate);
  d["joint_limits"] = o.joint_limits, d["limit_avoidance_gain"] = o.limit_avoidance_gain;
  d["limit_avoidance_band"] = o.limit_avoidance_band, d["min_points"] = o.min_points;
  return d;
}

VisualServoOptions options_from_dict(const py::dict& d) {
  return options_of(d["gain"].cast<double>(), d["interaction"].cast<std::string>(), d["pinv_threshold"].cast<double>(),
                    d["damping"].cast<double>(), d["singular_threshold"].cast<double>(), d["max_rate"],
                    d["joint_limits"].cast<bool>(), d["limit_avoidance_gain"].cast<double>(),
                    d["limit_avoidance_band"].cast<double>(), d["min_points"].cast<int>());
}

VisualServoOptions opts_arg(const py::object& o) {
  if (o.is_none()) return {};
  if (!py::isinstance<VisualServoOptions>(o))
    throw std::invalid_argument("options: expected a VisualServoOptions, got " + py::repr(o).cast<std::string>());
  return o.cast<VisualServoOptions>();
}

VisualServo servo_of(const std::string& mount, const py::object& chain, const Motor& cam, VisualServoOptions o) {
  if (mount != "free_camera" && !py::isinstance<Chain>(chain))
    throw std::invalid_argument("chain: expected a Chain, got " + py::repr(chain).cast<std::string>());
  switch (servo_mount_from_string(mount)) {
    case ServoMount::free_camera: return VisualServo::free_camera(std::move(o));
    case ServoMount::eye_in_hand: return VisualServo::eye_in_hand(chain.cast<const Chain&>(), cam, std::move(o));
    case ServoMount::eye_to_hand: break;
  }
  return VisualServo::eye_to_hand(chain.cast<const Chain&>(), cam, std::move(o));
}

ServoResult ibvs_step(const VisualServo& s, const py::object& q, const py::object& points, const py::object& depths,
                      const py::object& desired, const py::object& desired_depths, double dt,
                      const py::object& visible, const py::object& error_rate) {
  const darray qa = joints(s, q);
  const darray P = points_arg(points, -1, "points");
  const py::ssize_t n = P.shape(0);
  const darray D = points_arg(desired, n, "desired");
  const darray Z = to_darray(depths, "depths"), Zd = to_darray(desired_depths, "desired_depths");
  if (Z.ndim() != 1 || Z.shape(0) != n) throw std::invalid_argument("depths: expected shape (" + std::to_string(n) + ",), got " + shape_str(Z));
  if (Zd.ndim() != 1 || Zd.shape(0) != n)
    throw std::invalid_argument("desired_depths: expected shape (" + std::to_string(n) + ",), got " + shape_str(Zd));
  std::vector<unsigned char> vis;
  if (!visible.is_none()) {
    py::array_t<bool, py::array::c_style | py::array::forcecast> v(visible);
    if (v.ndim() != 1 || v.shape(0) != n)
      throw std::invalid_argument("visible: expected shape (" + std::to_string(n) + ",), got " + shape_str(v));
    vis.assign(v.data(), v.data() + n);
  }
  const darray er = optional_vec(error_rate, 2 * n, "error_rate");
  VisualServoData data = s.make_data(static_cast<std::size_t>(n));
  {
    py::gil_scoped_release release;
    s.ibvs(qa.data(), static_cast<std::size_t>(qa.size()), P.data(), Z.data(), D.data(), Zd.data(),
           static_cast<std::size_t>(n), vis.empty() ? nullptr : vis.data(), er.size() ? er.data() : nullptr, dt, data);
  }
  return result_of(data);
}

ServoResult pbvs_step(const VisualServo& s, const py::object& q, const py::object& target, const py::object& desired,
                      double dt, const py::object& error_rate) {
  const darray qa = joints(s, q);
  const Motor T = rigid_pose_motor(target, "target_in_camera"), Td = rigid_pose_motor(desired, "desired_target_in_camera");
  const darray er = optional_vec(error_rate, 6, "error_rate");
  VisualServoData data = s.make_data(0);
  s.pbvs(qa.data(), static_cast<std::size_t>(qa.size()), T, Td, er.size() ? er.data() : nullptr, dt, data);
  return result_of(data);
}

const char* kServoDoc = R"(Visual servoing of a free camera or a chain (ViSP's vpServo; see docs/servo.md).

Build it with :meth:`free_camera`, :meth:`eye_in_hand` or :meth:`eye_to_hand`.  :meth:`ibvs` steers
n image points (normalized coordinates) to desired ones, :meth:`pbvs` the target's pose to a desired
pose (the error motor's screw).  The rates are joint rates (dof,) or, for a free camera, the camera
twist (v, w) in the camera frame (move the camera by exp(rates dt), as vpSimulatorCamera).  Lost
features, singular tasks, bounded and limited rates are reported in ServoResult.status.)";

}  // namespace

void wrap_visual_servo(py::module_& m) {
  py::class_<VisualServoOptions>(m, "VisualServoOptions", "Gains and limits of VisualServo (see its C++ header).")
      .def(py::init(&options_of), py::kw_only(), py::arg("gain") = 0.5, py::arg("interaction") = "current",
           py::arg("pinv_threshold") = 1e-6, py::arg("damping") = 0.0, py::arg("singular_threshold") = 1e-3,
           py::arg("max_rate") = py::none(), py::arg("joint_limits") = true, py::arg("limit_avoidance_gain") = 0.0,
           py::arg("limit_avoidance_band") = 0.1, py::arg("min_points") = 3,
           "gain (1/s); interaction 'current' / 'desired' / 'mean'; pinv_threshold (ViSP's 1e-6); damping "
           "(lambda_max, 0: none) acting below singular_threshold (sigma_min / sigma_max); max_rate (dof,) or "
           "None; joint_limits; limit_avoidance_gain (1/s) and band (fraction of the range); min_points.")
      .def("to_dict", &options_dict, "The options as a dict (the keyword arguments of the constructor).")
      .def("__repr__", [](const VisualServoOptions& o) { return "VisualServoOptions(" + py::repr(options_dict(o)).cast<std::string>() + ")"; })
      .def(py::pickle([](const VisualServoOptions& o) { return options_dict(o); },
                      [](const py::dict& d) { return options_from_dict(d); }));

  py::class_<ServoResult>(m, "ServoResult", "One VisualServo step: rates, error, twist, status and flags.")
      .def_readonly("rates", &ServoResult::rates, "Joint rates (dof,), or the camera twist (6,) of a free camera.")
      .def_readonly("error", &ServoResult::error, "e = s - s* (2n,), NaN for points not visible; PBVS: the screw (6,).")
      .def_readonly("twist", &ServoResult::twist, "(v, w) of the camera (eye-to-hand: the body at the camera; PBVS eye-to-hand: the object) in its frame.")
      .def_readonly("interaction", &ServoResult::interaction, "L used (2n, 6), zero rows for points not visible.")
      .def_readonly("jacobian", &ServoResult::jacobian, "Task Jacobian J = sign L W (2n, dof), or W (6, dof) for PBVS.")
      .def_readonly("status", &ServoResult::status, "'tracking', 'saturated', 'limited', 'singular' or 'lost_features'.")
      .def_readonly("saturated", &ServoResult::saturated, "A rate bound scaled the rates.")
      .def_readonly("limited", &ServoResult::limited, "A joint limit clipped a rate.")
      .def_readonly("singular", &ServoResult::singular, "sigma_min / sigma_max of J below singular_threshold.")
      .def_readonly("points", &ServoResult::points, "Visible points used.")
      .def_readonly("rank", &ServoResult::rank, "Rank of J after the threshold.")
      .def_readonly("condition", &ServoResult::condition, "sigma_min / sigma_max of J (NaN when features were lost).")
      .def_readonly("damping", &ServoResult::damping, "lambda used (0: the plain pseudo-inverse).")
      .def_readonly("error_norm", &ServoResult::error_norm, "|e| over the visible rows (PBVS: |xi|).")
      .def("__repr__", [](const ServoResult& r) {
        return "ServoResult(status='" + r.status + "', error_norm=" + std::to_string(r.error_norm) + ")";
      });

  py::class_<VisualServo>(m, "VisualServo", kServoDoc)
      .def_static("free_camera", [](const py::object& o) { return VisualServo::free_camera(opts_arg(o)); },
                  py::arg("options") = py::none(), "A free-flying camera: the rates are its twist (v, w).")
      .def_static("eye_in_hand", [](const py::object& chain, const py::object& cam, const py::object& o) {
        return servo_of("eye_in_hand", chain, rigid_pose_motor(cam, "camera_in_tip"), opts_arg(o));
      }, py::arg("chain"), py::arg("camera_in_tip"), py::arg("options") = py::none(),
         "A camera on the chain's tip; camera_in_tip (4, 4): x_cam = R x_tip + t.")
      .def_static("eye_to_hand", [](const py::object& chain, const py::object& cam, const py::object& o) {
        return servo_of("eye_to_hand", chain, rigid_pose_motor(cam, "camera_in_world"), opts_arg(o));
      }, py::arg("chain"), py::arg("camera_in_world"), py::arg("options") = py::none(),
         "A fixed camera watching points of the tip; camera_in_world (4, 4): x_cam = R x_world + t.")
      .def_property_readonly("mount", [](const VisualServo& s) { return to_string(s.mount()); },
                             "'free_camera', 'eye_in_hand' or 'eye_to_hand'.")
      .def_property_readonly("dof", &VisualServo::dof, "Number of rates (the chain's dof, 6 for a free camera).")
      .def_property_readonly("options", &VisualServo::options, "The VisualServoOptions.")
      .def_property_readonly("chain", [](const VisualServo& s) -> py::object {
        if (s.mount() == ServoMount::free_camera) return py::none();
        return py::cast(s.chain());
      }, "The Chain (None for a free camera).")
      .def("camera_pose", [](const VisualServo& s, const py::object& q) {
        const darray qa = joints(s, q);
        return motor_pose_array(s.camera_pose(qa.data(), static_cast<std::size_t>(qa.size())));
      }, py::arg("q") = py::none(), "The camera's world -> camera pose (4, 4) at q (identity for a free camera).")
      .def("ibvs", &ibvs_step, py::arg("q"), py::arg("points"), py::arg("depths"), py::arg("desired"),
           py::arg("desired_depths"), py::kw_only(), py::arg("dt"), py::arg("visible") = py::none(),
           py::arg("error_rate") = py::none(),
           "One IBVS step: points, desired (n, 2) normalized image coordinates, depths, desired_depths (n,) > 0, "
           "dt > 0, visible (n,) bools, error_rate (2n,) the target's de/dt (feed-forward).  Returns ServoResult.")
      .def("pbvs", &pbvs_step, py::arg("q"), py::arg("target_in_camera"), py::arg("desired_target_in_camera"),
           py::kw_only(), py::arg("dt"), py::arg("error_rate") = py::none(),
           "One PBVS step from the target's current and desired (4, 4) object -> camera poses; error_rate (6,) "
           "d xi/dt of the target's motion.  Returns ServoResult.")
      .def(py::pickle([](const VisualServo& s) {
        return py::make_tuple(to_string(s.mount()), s.mount() == ServoMount::free_camera ? py::object(py::none()) : py::cast(s.chain()),
                              motor_pose_array(s.camera_motor()), options_dict(s.options()));
      }, [](const py::tuple& t) {
        return servo_of(t[0].cast<std::string>(), t[1], rigid_pose_motor(t[2], "camera"), options_from_dict(t[3].cast<py::dict>()));
      }));

  m.def("point_feature_rates", [](const py::object& points, const py::object& depths, const py::object& velocities) {
    const darray P = points_arg(points, -1, "points");
    const py::ssize_t n = P.shape(0);
    const darray Z = to_darray(depths, "depths"), U = to_darray(velocities, "velocities");
    if (Z.ndim() != 1 || Z.shape(0) != n) throw std::invalid_argument("depths: expected shape (" + std::to_string(n) + ",), got " + shape_str(Z));
    if (U.ndim() != 2 || U.shape(0) != n || U.shape(1) != 3)
      throw std::invalid_argument("velocities: expected shape (" + std::to_string(n) + ", 3), got " + shape_str(U));
    py::array_t<double> out(2 * n);
    point_feature_rates(P.data(), Z.data(), U.data(), static_cast<std::size_t>(n), out.mutable_data());
    return out;
  }, py::arg("points"), py::arg("depths"), py::arg("velocities"),
        "de/dt (2n,) of n image points (n, 2) at depths (n,) whose 3-D points move with velocities (n, 3) in the "
        "camera frame past a still camera: the error_rate (feed-forward) of VisualServo.ibvs for a moving target.");
  m.def("motor_twist", [](const py::object& E) { return motor_twist(rigid_pose_motor(E, "pose")); }, py::arg("pose"),
        "The twist (v, w) (6,) whose exponential for unit time is the rigid pose (4, 4): the screw of its motor.");
  m.def("twist_pose", [](const py::object& xi) {
    const darray a = vec(xi, 6, "twist");
    Eigen::Matrix<double, 6, 1> x;
    for (int i = 0; i < 6; ++i) x[i] = a.at(i);
    return motor_pose_array(twist_motor(x));
  }, py::arg("twist"), "The rigid pose (4, 4) of the twist (v, w) applied for unit time (the inverse of motor_twist).");
}
