// Python bindings of manipulation by geometry (section 8) and grasping by circles
// (section 10): the submodule cgakin._core.manipulation.  Results are dicts of numpy
// arrays and Multivectors; python/cgakin/manipulation.py wraps them in dataclasses.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bind.hpp"
#include "cgakin/control/error_motor.hpp"
#include "cgakin/control/grasp.hpp"
#include "cgakin/control/grasp_controller.hpp"
#include "cgakin/control/grasp_loop.hpp"
#include "cgakin/control/tasks.hpp"
#include "image_view.hpp"
#include "numpy_util.hpp"

namespace py = pybind11;
using namespace cgakin;
using namespace cgakin::py_util;

namespace {


Eigen::Vector3d vec3(const py::handle& obj, const char* what) {
  darray a = checked(obj, what);
  if (a.ndim() != 1 || a.shape(0) != 3)
    throw std::invalid_argument(std::string(what) + ": expected shape (3,), got " + shape_str(a));
  return {a.at(0), a.at(1), a.at(2)};
}

std::array<double, 5> joints(const py::handle& obj, const char* what) {
  darray a = checked(obj, what);
  if (a.ndim() != 1 || a.shape(0) != 5)
    throw std::invalid_argument(std::string(what) + ": expected shape (5,), got " + shape_str(a));
  return {a.at(0), a.at(1), a.at(2), a.at(3), a.at(4)};
}

template <int N>
std::array<Eigen::Vector3d, N> points(const py::handle& obj, const char* what) {
  darray a = checked(obj, what);
  if (a.ndim() != 2 || a.shape(0) != N || a.shape(1) != 3)
    throw std::invalid_argument(std::string(what) + ": expected shape (" + std::to_string(N) + ",3), got " + shape_str(a));
  std::array<Eigen::Vector3d, N> out;
  for (int i = 0; i < N; ++i) out[i] = {a.at(i, 0), a.at(i, 1), a.at(i, 2)};
  return out;
}

Form form_of(const std::string& f) {
  if (f == "ipns") return Form::ipns;
  if (f == "opns") return Form::opns;
  throw std::invalid_argument("form: expected 'ipns' or 'opns', got '" + f + "'");
}

py::array_t<double> arr3(const Eigen::Vector3d& v) {
  py::array_t<double> a(3);
  for (int i = 0; i < 3; ++i) a.mutable_at(i) = v[i];
  return a;
}

py::array_t<double> arr5(const std::array<double, 5>& q) {
  py::array_t<double> a(5);
  for (int i = 0; i < 5; ++i) a.mutable_at(i) = q[i];
  return a;
}

py::array_t<double> mat4(const Eigen::Matrix4d& T) {
  py::array_t<double> a({4, 4});
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a.mutable_at(r, c) = T(r, c);
  return a;
}

py::dict frame_dict(const CircleFrame& f) {
  py::dict d;
  d["center"] = arr3(f.center);
  d["normal"] = arr3(f.normal);
  d["radius"] = f.radius;
  return d;
}

py::dict error_dict(const ErrorMotor& e) {
  py::dict d;
  d["axes"] = axis_relation_name(e.axes);
  d["centers_coincide"] = e.centers_coincide;
  d["center_h"] = arr3(e.center_h);
  d["center_t"] = arr3(e.center_t);
  d["translation_direction"] = arr3(e.translation_direction);
  d["distance"] = e.distance;
  d["axis_h"] = arr3(e.axis_h);
  d["axis_t"] = arr3(e.axis_t);
  d["rotation_direction"] = arr3(e.rotation_direction);
  d["angle"] = e.angle;
  d["rotation"] = e.rotation.to_multivector();
  d["motor"] = e.motor.to_multivector();
  return d;
}

py::dict step_dict(const GraspStep& s) {
  py::dict d;
  d["status"] = grasp_status_name(s.status);
  d["error"] = error_dict(s.error);
  d["delta_theta"] = s.delta_theta;
  d["delta_d"] = s.delta_d;
  d["halvings"] = s.halvings;
  d["z_h_next"] = s.z_h_next;
  d["next"] = frame_dict(s.next);
  d["pose"] = mat4(s.pose);
  d["q"] = arr5(s.q);
  d["branch"] = arm5_label(s.branch);
  d["joint_step"] = s.joint_step;
  d["reconfiguration"] = s.reconfiguration;
  d["distance_after"] = s.distance_after;
  d["angle_after"] = s.angle_after;
  return d;
}

py::dict path_dict(const TaskPath& P) {
  const py::ssize_t n = P.size();
  py::array_t<double> pt({n, py::ssize_t(3)}), p2({n, py::ssize_t(3)}), q({n, py::ssize_t(5)});
  py::array_t<bool> ok(n);
  py::array_t<double> jstep(n);
  py::list reach, labels, stretches;
  for (py::ssize_t k = 0; k < n; ++k) {
    for (int i = 0; i < 3; ++i) pt.mutable_at(k, i) = P.p_t[k][i], p2.mutable_at(k, i) = P.p_2[k][i];
    for (int i = 0; i < 5; ++i) q.mutable_at(k, i) = P.q[k][i];
    ok.mutable_at(k) = P.reachable[k] != 0;
    jstep.mutable_at(k) = P.joint_step[k];
    reach.append(reach_name(P.reach[k]));
    labels.append(P.reachable[k] ? py::object(py::str(arm5_label(P.branch[k]))) : py::object(py::none()));
  }
  for (const auto& [a, b] : P.unreachable_stretches) stretches.append(py::make_tuple(a, b));
  py::dict d;
  d["p_t"] = pt;
  d["p_2"] = p2;
  d["q"] = q;
  d["reachable"] = ok;
  d["joint_step"] = jstep;
  d["reach"] = reach;
  d["branch"] = labels;
  d["unreachable_stretches"] = stretches;
  return d;
}

py::dict branches_dict(const Arm5Result& r) {
  py::array_t<double> q({static_cast<py::ssize_t>(r.count), py::ssize_t(5)});
  py::array_t<bool> ok(r.count);
  py::list labels;
  for (int k = 0; k < r.count; ++k) {
    for (int j = 0; j < 5; ++j) q.mutable_at(k, j) = r.q[k][j];
    ok.mutable_at(k) = r.within_limits[k];
    labels.append(arm5_label(r.branch[k]));
  }
  py::dict d;
  d["solutions"] = q;
  d["within_limits"] = ok;
  d["labels"] = labels;
  return d;
}

GraspGains gains_from(const py::dict& kw) {
  GraspGains g;
  for (auto item : kw) {
    const std::string k = py::cast<std::string>(item.first);
    const py::handle v = item.second;
    if (k == "rotation_gain") g.rotation_gain = py::cast<double>(v);
    else if (k == "translation_gain") g.translation_gain = py::cast<double>(v);
    else if (k == "max_rotation_step") g.max_rotation_step = py::cast<double>(v);
    else if (k == "max_translation_step_rel") g.max_translation_step_rel = py::cast<double>(v);
    else if (k == "tol_distance_rel") g.tol_distance_rel = py::cast<double>(v);
    else if (k == "tol_angle") g.tol_angle = py::cast<double>(v);
    else if (k == "max_halvings") g.max_halvings = py::cast<int>(v);
    else if (k == "max_joint_step") g.max_joint_step = py::cast<double>(v);
    else throw std::invalid_argument("GraspController: unknown gain '" + k + "'");
  }
  return g;
}

py::dict gains_dict(const GraspGains& g) {
  py::dict d;
  d["rotation_gain"] = g.rotation_gain; d["translation_gain"] = g.translation_gain;
  d["max_rotation_step"] = g.max_rotation_step; d["max_translation_step_rel"] = g.max_translation_step_rel;
  d["tol_distance_rel"] = g.tol_distance_rel; d["tol_angle"] = g.tol_angle; d["max_halvings"] = g.max_halvings;
  d["max_joint_step"] = g.max_joint_step;
  return d;
}

// Section 10: circles, the error motor and the controller.
void wrap_grasp(py::module_& m) {
  m.def("circle_frame", [](const Multivector& z, const std::string& form) { return frame_dict(circle_frame(z, form_of(form))); },
        py::arg("z"), py::arg("form") = "ipns", "Centre, unit axis and radius of a real circle (closed form).");
  m.def("oriented_circle", [](const py::object& c, const py::object& n, double r) {
          return oriented_circle(vec3(c, "center"), vec3(n, "normal"), r); },
        py::arg("center"), py::arg("normal"), py::arg("radius"), "IPNS circle s ^ pi of unit weight whose axis is +normal.");
  m.def("grasping_circle", [](const py::object& X) {
          const auto x = points<4>(X, "points");
          const GraspingCircle g = grasping_circle(x[0], x[1], x[2], x[3]);
          py::dict d;
          d["z_b_opns"] = g.z_b_opns; d["pi_b"] = g.pi_b; d["translator"] = g.translator.to_multivector();
          d["z_b"] = g.z_b; d["z_t"] = g.z_t; d["base"] = frame_dict(g.base); d["target"] = frame_dict(g.target);
          d["height"] = g.height;
          return d; },
        py::arg("points"), "Eqs 155-158 ((157) corrected) from the rows x1, x2, x3 (base) and x4 (top) of a (4,3) array.");
  m.def("gripper_circle", [](const py::object& p, const py::object& a, const py::object& b, double rho) {
          const GripperCircle g = gripper_circle(vec3(p, "p_h"), vec3(a, "a"), vec3(b, "b"), rho);
          py::dict d;
          d["S_h"] = g.S_h; d["pi_h_opns"] = g.pi_h_opns; d["pi_h"] = g.pi_h; d["z_h"] = g.z_h; d["frame"] = frame_dict(g.frame);
          return d; },
        py::arg("p_h"), py::arg("a"), py::arg("b"), py::arg("rho"), "Eqs 159-161 ((160) read as the OPNS plane).");
  m.def("error_motor", [](const Multivector& zh, const Multivector& zt, const std::string& form) {
          return error_dict(error_motor(zh, zt, form_of(form))); },
        py::arg("z_h"), py::arg("z_t"), py::arg("form") = "ipns", "Eqs 162-169 in closed form.");
  m.def("error_motor_construction", [](const Multivector& zh, const Multivector& zt) {
          const ErrorMotorConstruction k = error_motor_construction(zh, zt);
          py::dict d;
          d["s_h"] = k.s_h; d["s_t"] = k.s_t; d["l_T_opns"] = k.l_T_opns; d["d"] = k.d; d["l_h_opns"] = k.l_h_opns;
          d["l_t_opns"] = k.l_t_opns; d["pi_th_opns"] = k.pi_th_opns; d["l_r_opns"] = k.l_r_opns; d["cos_theta"] = k.cos_theta;
          return d; },
        py::arg("z_h"), py::arg("z_t"), "The paper's blades of eqs 162-169 (IPNS circles in).");

  py::class_<GraspController>(m, "GraspControllerCore", "Compiled core of cgakin.manipulation.GraspController.")
      .def(py::init([](const Arm5& arm, const py::dict& gains) { return GraspController(arm, gains_from(gains)); }),
           py::arg("arm"), py::arg("gains") = py::dict())
      .def_property_readonly("tol_distance", &GraspController::tol_distance,
                             "Absolute distance tolerance of convergence: tol_distance_rel (d1 + d2 + d3), length.")
      .def_property_readonly("tol_angle", [](const GraspController& c) { return c.gains().tol_angle; },
                             "Angle tolerance of convergence (rad).")
      .def_property_readonly("max_translation_step", &GraspController::max_translation_step,
                             "Cap on the translation per step: max_translation_step_rel (d1 + d2 + d3), length.")
      .def_property_readonly("gains", [](const GraspController& c) { return gains_dict(c.gains()); },
                             "dict of the gains, caps and tolerances (the constructor's keys, defaults filled in).")
      .def("step", [](const GraspController& c, const Multivector& zh, const Multivector& zt, const py::object& q) {
             return step_dict(c.step(zh, zt, joints(q, "q_current"))); },
           py::arg("z_h"), py::arg("z_t"), py::arg("q_current"),
           "One step of eqs 170-172 and the IK from the IPNS gripper circle z_h towards the target circle z_t at "
           "q_current (5,): a dict (status, error, delta_theta, delta_d, halvings, z_h_next, next, pose, q, branch, "
           "joint_step, reconfiguration, distance_after, angle_after).")
      .def("gripper_circle_at", [](const GraspController& c, const py::object& q, double rho) {
             const GripperCircle g = c.gripper_circle_at(joints(q, "q"), rho);
             return py::make_tuple(g.z_h, frame_dict(g.frame)); },
           py::arg("q"), py::arg("rho"),
           "(z_h, frame dict): the IPNS gripper circle of radius rho about the tool point at q (5,), axis the tool "
           "direction, and its centre / axis / radius.")
      .def("run", [](const GraspController& c, const Multivector& zt, const py::object& q0, double rho, int max_steps) {
             const auto q = joints(q0, "q0");
             GraspRun r;
             {
               py::gil_scoped_release release;
               r = c.run(zt, q, rho, max_steps);
             }
             py::list steps;
             for (const auto& s : r.steps) steps.append(step_dict(s));
             return py::make_tuple(grasp_status_name(r.status), steps, arr5(r.q)); },
           py::arg("z_t"), py::arg("q0"), py::arg("rho"), py::arg("max_steps") = 60,
           "The closed loop in pure geometry from q0 (5,) to the target circle z_t, GIL released: (status "
           "'converged' / 'unreachable' / 'moving' (step bound hit), list of step dicts, final q (5,)).");
}

// Section 8: the tasks.
void wrap_tasks(py::module_& m) {
  m.def("touch_point", [](const Arm5& arm, const py::object& p, const py::object& q, int steps) {
          const TouchTask t = touch_point(arm, vec3(p, "p_t"), joints(q, "q_current"), steps);
          py::dict d;
          d["reach"] = reach_name(t.reach); d["reason"] = reach_reason_text(t.reason);
          d["branches"] = branches_dict(t.branches); d["chosen"] = t.chosen; d["q_goal"] = arr5(t.q_goal);
          d["S_t"] = t.S_t; d["S_e"] = t.S_e; d["path"] = path_dict(t.path);
          return d; },
        py::arg("arm"), py::arg("p_t"), py::arg("q_current"), py::arg("steps") = 20,
        "Touching a point (section 8.1): dict of reach, reason, branches, chosen (-1: none), q_goal, S_t, S_e and "
        "path (a joint path of steps equal increments from q_current). ValueError for bad input or steps < 1.");
  m.def("weld_path", [](const Arm5& arm, const py::object& A, const py::object& B, double gamma, const py::object& from,
                        const py::object& to, int steps, const py::object& q) {
          WeldOptions o;
          o.gamma = gamma; o.from = vec3(from, "from"); o.to = vec3(to, "to"); o.steps = steps;
          const WeldTask w = weld_path(arm, points<3>(A, "plane_a"), points<3>(B, "plane_b"), o, joints(q, "q_current"));
          py::dict d;
          d["status"] = task_status_name(w.status);
          d["pi_a_opns"] = w.pi_a_opns; d["pi_b_opns"] = w.pi_b_opns; d["pi_a"] = w.pi_a; d["pi_b"] = w.pi_b;
          d["l"] = w.l; d["l1"] = w.l1; d["l2"] = w.l2;
          d["T1"] = w.T1.to_multivector(); d["T2"] = w.T2.to_multivector(); d["T_L"] = w.T_L.to_multivector();
          d["point"] = arr3(w.point); d["direction"] = arr3(w.direction); d["path"] = path_dict(w.path);
          return d; },
        py::arg("arm"), py::arg("plane_a"), py::arg("plane_b"), py::arg("gamma"), py::arg("from_"), py::arg("to"),
        py::arg("steps"), py::arg("q_current"),
        "Following the line of two planes (section 8.2), each given by three points (3,3): dict of status, the "
        "planes, l, l1, l2, T1, T2, T_L, point, direction and path. ValueError for bad input.");
  m.def("sphere_path", [](const Arm5& arm, const py::object& X, double gamma, const py::object& angles, const py::object& q) {
          darray a = checked(angles, "angles");
          if (a.ndim() != 2 || a.shape(1) != 2)
            throw std::invalid_argument("angles: expected shape (N,2) of (azimuth, polar), got " + shape_str(a));
          std::vector<std::array<double, 2>> ang(a.shape(0));
          for (py::ssize_t k = 0; k < a.shape(0); ++k) ang[k] = {a.at(k, 0), a.at(k, 1)};
          const SphereTask t = sphere_path(arm, points<4>(X, "points"), gamma, ang, joints(q, "q_current"));
          py::dict d;
          d["status"] = task_status_name(t.status);
          d["S_opns"] = t.S_opns; d["S"] = t.S; d["center"] = arr3(t.center); d["radius"] = t.radius;
          d["D_gamma"] = t.D_gamma; d["D_d"] = t.D_d; d["S_1"] = t.S_1; d["S_2"] = t.S_2; d["path"] = path_dict(t.path);
          return d; },
        py::arg("arm"), py::arg("points"), py::arg("gamma"), py::arg("angles"), py::arg("q_current"),
        "Following a sphere through four points (4,3) at distance gamma (section 8.3) at (azimuth, polar) angles "
        "(N,2) rad: dict of status, S_opns, S, center, radius, D_gamma, D_d, S_1, S_2 and path.");
}

// ---- the grasp loop on images (cgakin/control/grasp_loop.hpp): the core of cgakin.sim.GraspLoop
Eigen::Matrix4d pose4(const py::handle& obj, const char* what) {
  darray a = checked(obj, what);
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
    throw std::invalid_argument(std::string(what) + ": expected shape (4,4), got " + shape_str(a));
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = a.at(r, c);
  // a rigid transform: a scaled, sheared or reflected matrix moved every measured point silently
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const double err = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double row = (T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff();
  if (!(err <= 1e-6 && row <= 1e-6 && R.determinant() > 0))
    throw std::invalid_argument(std::string(what) + ": expected a rigid pose (R^T R = I, det R = +1, last row "
                                "(0, 0, 0, 1), tolerance 1e-6; as GraspLoopModel), got max |R^T R - I| = " + std::to_string(err) +
                                ", det R = " + std::to_string(R.determinant()) + ", last row off by " +
                                std::to_string(row));
  return T;
}

template <std::size_t K>
py::array_t<double> rows3(const std::array<Eigen::Vector3d, K>& p) {
  py::array_t<double> a({py::ssize_t(K), py::ssize_t(3)});
  for (std::size_t i = 0; i < K; ++i)
    for (int j = 0; j < 3; ++j) a.mutable_at(i, j) = p[i][j];
  return a;
}

template <std::size_t K>
py::array_t<double> rows2(const std::array<Eigen::Vector2d, K>& p) {
  py::array_t<double> a({py::ssize_t(K), py::ssize_t(2)});
  for (std::size_t i = 0; i < K; ++i) a.mutable_at(i, 0) = p[i][0], a.mutable_at(i, 1) = p[i][1];
  return a;
}

cv::Mat grey_view(const py::array& img, const char* what) {
  const cv::Mat m = image_view(img, what);
  if (m.type() != CV_8UC1) throw std::invalid_argument(std::string(what) + ": expected a grey image of shape (H,W)");
  return m;
}

py::dict measurement_dict(const GraspMeasurement& m) {
  py::list missing;  // in the order of the reference loop: per view, corners then markers
  for (int v = 0; v < grasp_view_count; ++v)
    for (int f = 0; f < grasp_feature_count; ++f)
      if (m.missing.has(GraspFeature(f), GraspView(v)))
        missing.append(py::make_tuple(grasp_feature_name(GraspFeature(f)), grasp_view_name(GraspView(v))));
  py::dict d;
  d["status"] = m.missing.any() ? "lost" : "ok";
  d["missing"] = missing;
  d["x"] = rows3(m.x);
  d["markers"] = rows3(m.markers);
  d["gripper"] = mat4(m.gripper);
  d["uv_corners"] = py::make_tuple(rows2(m.uv_corners[0]), rows2(m.uv_corners[1]));
  d["uv_markers"] = py::make_tuple(rows2(m.uv_markers[0]), rows2(m.uv_markers[1]));
  d["corners"] = grasp_corner_verdict_name(m.corners);
  d["reason"] = grasp_corner_reason(m);
  d["ray_gap_px"] = m.ray_gap_px;
  d["max_ray_gap_px"] = m.max_ray_gap_px;
  d["model_residual"] = m.model_residual;
  d["model_tolerance"] = m.model_tolerance;
  return d;
}

py::dict loop_step_dict(const GraspLoopStep& s) {
  py::dict d;
  d["status"] = grasp_loop_status_name(s.status);
  d["measurement"] = measurement_dict(s.measurement);
  d["object_held"] = s.object_held;
  d["step"] = s.circles ? py::object(step_dict(s.control)) : py::object(py::none());
  d["z_t"] = s.circles ? py::cast(s.z_t) : py::object(py::none());
  d["z_h"] = s.circles ? py::cast(s.z_h) : py::object(py::none());
  d["distance"] = s.distance;
  d["angle"] = s.angle;
  d["q"] = arr5(s.q);
  d["q_command"] = arr5(s.q_command);
  d["rates"] = arr5(s.rates);
  return d;
}

GraspImageOptions image_options(double gate_px, double window_px, double marker_level, int max_corners, double roi_px,
                                double min_corner_strength, double max_ray_gap_px, double model_px) {
  GraspImageOptions o;
  o.gate_px = gate_px, o.window_px = window_px, o.marker_level = marker_level, o.roi_px = roi_px;
  o.corners.max_corners = max_corners;
  o.min_corner_strength = min_corner_strength, o.max_ray_gap_px = max_ray_gap_px, o.model_px = model_px;
  return o;
}

// The defaults of the corners' checks (GraspImageOptions), for the keyword arguments.
const GraspImageOptions image_defaults{};

py::dict options_dict(const GraspLoopOptions& o) {
  py::dict d;
  d["rho"] = o.rho; d["dt"] = o.dt; d["clear_px"] = o.clear_px; d["hold_object"] = o.hold_object;
  d["rigid_tolerance"] = o.rigid_tolerance; d["gate_px"] = o.image.gate_px; d["window_px"] = o.image.window_px;
  d["marker_level"] = o.image.marker_level; d["max_corners"] = o.image.corners.max_corners; d["roi_px"] = o.image.roi_px;
  d["min_corner_strength"] = o.image.min_corner_strength; d["max_ray_gap_px"] = o.image.max_ray_gap_px;
  d["model_px"] = o.image.model_px;
  return d;
}

GraspLoopOptions options_from(const py::dict& d) {
  GraspLoopOptions o;
  o.rho = d["rho"].cast<double>(); o.dt = d["dt"].cast<double>(); o.clear_px = d["clear_px"].cast<double>();
  o.hold_object = d["hold_object"].cast<bool>(); o.rigid_tolerance = d["rigid_tolerance"].cast<double>();
  o.image = image_options(d["gate_px"].cast<double>(), d["window_px"].cast<double>(), d["marker_level"].cast<double>(),
                          d["max_corners"].cast<int>(), d["roi_px"].cast<double>(),
                          d.contains("min_corner_strength") ? d["min_corner_strength"].cast<double>() : image_defaults.min_corner_strength,
                          d.contains("max_ray_gap_px") ? d["max_ray_gap_px"].cast<double>() : image_defaults.max_ray_gap_px,
                          d.contains("model_px") ? d["model_px"].cast<double>() : image_defaults.model_px);
  return o;
}

py::tuple loop_state(const GraspLoop& L) {
  const GraspLoopModel& M = L.model();
  const GraspLoopData& D = L.data();
  py::object idx = py::none();
  if (D.corners_chosen) idx = py::make_tuple(D.corner_index[0], D.corner_index[1], D.corner_index[2], D.corner_index[3]);
  return py::make_tuple(M.controller().arm(), gains_dict(M.controller().gains()), mat4(M.head_from_arm()), M.box_half(),
                        mat4(M.box_prior()), rows3(M.markers_in_tool()), options_dict(M.options()), idx,
                        rows3(D.x_sum), D.x_count);
}

GraspLoop loop_from_state(const py::tuple& t) {
  if (t.size() != 10) throw std::invalid_argument("GraspLoopCore pickle state: expected 10 entries");
  GraspLoop L(GraspLoopModel(GraspController(t[0].cast<Arm5>(), gains_from(t[1].cast<py::dict>())), pose4(t[2], "head_from_arm"),
                             t[3].cast<double>(), pose4(t[4], "box_prior"), points<3>(t[5], "markers_in_tool"),
                             options_from(t[6].cast<py::dict>())));
  GraspLoopData& D = L.data();
  if (!t[7].is_none()) {
    const auto idx = t[7].cast<std::array<int, 4>>();
    for (int i : idx)
      if (i < 0 || i > 7) throw std::invalid_argument("GraspLoopCore pickle state: corner index out of 0..7");
    D.corner_index = idx, D.corners_chosen = true;
  }
  D.x_count = t[9].cast<int>();
  if (D.x_count < 0) throw std::invalid_argument("GraspLoopCore pickle state: negative count");
  if (D.x_count) D.x_sum = points<4>(t[8], "x_sum");
  return L;
}

void wrap_grasp_loop(py::module_& m) {
  m.def("grasp_corner_indices", [](const py::object& T, double half, const py::object& eye) {
          const auto idx = grasp_corner_indices(box_corners(pose4(T, "T_box"), half), vec3(eye, "eye"));
          py::array_t<long> a(4);
          for (int i = 0; i < 4; ++i) a.mutable_at(i) = idx[i];
          return a; },
        py::arg("T_box"), py::arg("half"), py::arg("eye"),
        "Indices (4,) into box_corners of x1, x2, x3 (base; x1 nearest eye) and x4 (top above x2).");
  m.def("marker_centroids", [](const py::array& image, const py::object& predicted, double window_px, double level) {
          const cv::Mat img = grey_view(image, "image");
          darray p = to_darray(predicted, "predicted");  // NaN allowed: not found
          if (p.ndim() != 2 || p.shape(1) != 2) throw std::invalid_argument("predicted: expected shape (k,2), got " + shape_str(p));
          const py::ssize_t k = p.shape(0);
          py::array_t<double> uv({k, py::ssize_t(2)});
          py::array_t<bool> found(k);
          for (py::ssize_t i = 0; i < k; ++i) {
            Eigen::Vector2d c = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
            found.mutable_at(i) = marker_centroid(img, {p.at(i, 0), p.at(i, 1)}, window_px, level, c);
            uv.mutable_at(i, 0) = c[0], uv.mutable_at(i, 1) = c[1];
          }
          return py::make_tuple(uv, found); },
        py::arg("image"), py::arg("predicted"), py::arg("window_px"), py::arg("level"),
        "Intensity-weighted centroids of the pixels above level about each predicted pixel: (uv (k,2), found (k,)).");
  m.def("grasp_measure", [](const py::array& left, const py::array& right, const StereoRig& rig, const py::object& arm_from_head,
                            const py::object& corners, const py::object& markers, const py::object& layout, double gate_px,
                            double window_px, double marker_level, int max_corners, double roi_px,
                            double min_corner_strength, double max_ray_gap_px, double model_px) {
          const cv::Mat l = grey_view(left, "left"), r = grey_view(right, "right");
          const Eigen::Matrix4d T = pose4(arm_from_head, "arm_from_head");
          const auto C = points<4>(corners, "corners_prior");
          const auto P = points<3>(markers, "markers_predicted");
          const auto L = points<3>(layout, "markers_in_tool");
          const GraspImageOptions o = image_options(gate_px, window_px, marker_level, max_corners, roi_px,
                                                    min_corner_strength, max_ray_gap_px, model_px);
          GraspScratch scratch;
          GraspMeasurement out;
          {
            py::gil_scoped_release release;
            grasp_measure(rig, l, r, T, C, P, L, o, scratch, out);
          }
          return measurement_dict(out); },
        py::arg("left"), py::arg("right"), py::arg("rig"), py::arg("arm_from_head"), py::arg("corners_prior"),
        py::arg("markers_predicted"), py::arg("markers_in_tool"), py::arg("gate_px") = 6.0, py::arg("window_px") = 5.0,
        py::arg("marker_level") = 200.0, py::arg("max_corners") = 300, py::arg("roi_px") = 20.0,
        py::arg("min_corner_strength") = image_defaults.min_corner_strength,
        py::arg("max_ray_gap_px") = image_defaults.max_ray_gap_px, py::arg("model_px") = image_defaults.model_px,
        "Corners and markers of one stereo pair, triangulated into the arm's frame, the corners checked against "
        "the box model of corners_prior (a dict; 'corners' and 'reason' give the verdict).");

  py::class_<GraspLoop>(m, "GraspLoopCore", "Compiled core of cgakin.sim.GraspLoop (one iteration on images).")
      .def(py::init([](const GraspController& c, const py::object& head_from_arm, double box_half, const py::object& prior,
                       const py::object& layout, double rho, double dt, double gate_px, double clear_px, bool hold_object,
                       double window_px, double marker_level, int max_corners, double roi_px, double min_corner_strength,
                       double max_ray_gap_px, double model_px) {
             GraspLoopOptions o;
             o.rho = rho, o.dt = dt, o.clear_px = clear_px, o.hold_object = hold_object;
             o.image = image_options(gate_px, window_px, marker_level, max_corners, roi_px, min_corner_strength,
                                     max_ray_gap_px, model_px);
             const Eigen::Matrix4d H = pose4(head_from_arm, "world_from_arm"), P = pose4(prior, "box_prior");
             const auto M = points<3>(layout, "markers_in_tool");
             try {
               return GraspLoop(GraspLoopModel(c, H, box_half, P, M, o));
             } catch (const std::invalid_argument& e) {  // name the pose as cgakin.sim.GraspLoop does
               const std::string msg = e.what(), key = "head_from_arm";
               if (msg.compare(0, key.size(), key) == 0) throw std::invalid_argument("world_from_arm" + msg.substr(key.size()));
               throw;
             } }),
           py::arg("controller"), py::arg("head_from_arm"), py::arg("box_half"), py::arg("box_prior"),
           py::arg("markers_in_tool"), py::arg("rho") = 0.03, py::arg("dt") = 0.1, py::arg("gate_px") = 6.0,
           py::arg("clear_px") = 15.0, py::arg("hold_object") = true, py::arg("window_px") = 5.0,
           py::arg("marker_level") = 200.0, py::arg("max_corners") = 300, py::arg("roi_px") = 20.0,
           py::arg("min_corner_strength") = image_defaults.min_corner_strength,
           py::arg("max_ray_gap_px") = image_defaults.max_ray_gap_px, py::arg("model_px") = image_defaults.model_px)
      .def("step", [](GraspLoop& L, const StereoRig& rig, const py::array& left, const py::array& right, const py::object& q) {
             const cv::Mat l = grey_view(left, "left"), r = grey_view(right, "right");
             const auto qa = joints(q, "q");
             GraspLoopStep s;
             {
               py::gil_scoped_release release;
               grasp_loop_step(L.model(), L.data(), rig, l, r, qa, s);
             }
             return loop_step_dict(s); },
           py::arg("rig"), py::arg("left"), py::arg("right"), py::arg("q"),
           "One iteration on the frames taken by rig at the arm's joints q (5,): a dict (GIL released).")
      .def("reset", &GraspLoop::reset, "Forget the chosen corners and the held object.")
      .def_property_readonly("corner_index", [](const GraspLoop& L) -> py::object {
             if (!L.data().corners_chosen) return py::none();
             py::array_t<long> a(4);
             for (int i = 0; i < 4; ++i) a.mutable_at(i) = L.data().corner_index[i];
             return std::move(a); }, "x1..x4 as indices into box_corners (None before the first step).")
      .def_property_readonly("held_count", [](const GraspLoop& L) { return L.data().x_count; },
                             "How many clean object measurements the held object's mean has.")
      .def_property_readonly("held_x", [](const GraspLoop& L) -> py::object {
             const GraspLoopData& D = L.data();
             if (!D.x_count) return py::none();
             std::array<Eigen::Vector3d, 4> x;
             for (int i = 0; i < 4; ++i) x[i] = D.x_sum[i] / D.x_count;
             return rows3(x); }, "The held object: the mean (4,3) of the clean corner measurements x1..x4 (arm frame), "
                                 "None before the first.")
      .def_property_readonly("options", [](const GraspLoop& L) { return options_dict(L.model().options()); },
                             "The loop's options (rho, dt, gates, detector settings) as a dict.")
      .def(py::pickle(&loop_state, &loop_from_state));
}

}  // namespace

void wrap_manipulation(py::module_& parent) {
  py::module_ m = parent.def_submodule("manipulation", "Manipulation by geometry (section 8) and grasping by circles (section 10).");
  wrap_grasp(m);
  wrap_grasp_loop(m);
  wrap_tasks(m);
}
