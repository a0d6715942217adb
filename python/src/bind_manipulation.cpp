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
#include "cgakin/control/tasks.hpp"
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
      .def_property_readonly("gains", [](const GraspController& c) {
        const GraspGains& g = c.gains();
        py::dict d;
        d["rotation_gain"] = g.rotation_gain; d["translation_gain"] = g.translation_gain;
        d["max_rotation_step"] = g.max_rotation_step; d["max_translation_step_rel"] = g.max_translation_step_rel;
        d["tol_distance_rel"] = g.tol_distance_rel; d["tol_angle"] = g.tol_angle; d["max_halvings"] = g.max_halvings;
        d["max_joint_step"] = g.max_joint_step;
        return d; }, "dict of the gains, caps and tolerances (the constructor's keys, defaults filled in).")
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

}  // namespace

void wrap_manipulation(py::module_& parent) {
  py::module_ m = parent.def_submodule("manipulation", "Manipulation by geometry (section 8) and grasping by circles (section 10).");
  wrap_grasp(m);
  wrap_tasks(m);
}
