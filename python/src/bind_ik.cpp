// Python bindings of the ik layer: the 5-DOF arm and the pan-tilt head (section 6.1, 7.1, 8.1).
// The user-facing classes with result objects live in python/cgakin/ik.py; these are
// the compiled cores (_core.Arm5Core, _core.PanTiltCore).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include <vector>

#include "bind.hpp"
#include "cgakin/ik/arm5.hpp"
#include "cgakin/ik/pan_tilt.hpp"
#include "numpy_util.hpp"

namespace py = pybind11;
using namespace cgakin;
using namespace cgakin::py_util;

namespace {

darray checked(const py::handle& obj, const char* what) {
  darray a = to_darray(obj, what);
  check_finite(a, what);
  return a;
}

void require_shape(const darray& a, std::initializer_list<py::ssize_t> shape, const char* what, const char* expected) {
  bool ok = a.ndim() == static_cast<py::ssize_t>(shape.size());
  int i = 0;
  for (auto s : shape) ok = ok && a.shape(i++) == s;
  if (!ok) throw std::invalid_argument(std::string(what) + ": expected shape " + expected + ", got " + shape_str(a));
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

std::string pan_tilt_label(unsigned bits) { return (bits & pan_tilt_branch::back) ? "back" : "front"; }

py::array_t<double> pose_array(const double T[16]) {
  py::array_t<double> a({4, 4});
  std::copy(T, T + 16, a.mutable_data());
  return a;
}

}  // namespace

void wrap_ik(py::module_& m) {
  py::class_<Arm5>(m, "Arm5Core", "Compiled core of cgakin.ik.Arm5 (use that class).")
      .def(py::init([](double d0, double h, double d1, double d2, double d3, const py::object& lower, const py::object& upper) {
             darray lo = checked(lower, "limits lower"), hi = checked(upper, "limits upper");
             require_shape(lo, {5}, "limits lower", "(5,)");
             require_shape(hi, {5}, "limits upper", "(5,)");
             std::array<double, 5> l, u;
             for (int i = 0; i < 5; ++i) l[i] = lo.at(i), u[i] = hi.at(i);
             return Arm5(d0, h, d1, d2, d3, l, u);
           }),
           py::arg("d0"), py::arg("h"), py::arg("d1"), py::arg("d2"), py::arg("d3"), py::arg("lower"), py::arg("upper"))
      .def_property_readonly("d0", &Arm5::d0)
      .def_property_readonly("h", &Arm5::h)
      .def_property_readonly("r0", &Arm5::r0)
      .def_property_readonly("d1", &Arm5::d1)
      .def_property_readonly("d2", &Arm5::d2)
      .def_property_readonly("d3", &Arm5::d3)
      .def_property_readonly("lower", [](const Arm5& a) { return a.lower(); })
      .def_property_readonly("upper", [](const Arm5& a) { return a.upper(); })
      .def("fk", [](const Arm5& arm, const py::object& qo) -> py::object {
        darray q = checked(qo, "q");
        const py::ssize_t n = item_or_batch(q, 5, "q");
        if (n < 0) {
          double T[16];
          arm.fk(q.data(), T);
          return pose_array(T);
        }
        py::array_t<double> out({n, py::ssize_t(4), py::ssize_t(4)});
        const double* qp = q.data();
        double* op = out.mutable_data();
        {
          py::gil_scoped_release release;
          for (py::ssize_t i = 0; i < n; ++i) arm.fk(qp + 5 * i, op + 16 * i);
        }
        return out;
      }, py::arg("q"), "Gripper pose(s): q (5,) -> (4,4), or (N,5) -> (N,4,4).")
      .def("joint_lines", [](const Arm5& arm) {
        std::vector<Multivector> v;
        for (const auto& L : arm.joint_lines()) v.push_back(L.to_bivector().to_multivector());
        return v; }, "The five joint axis lines at the home pose (IPNS line bivectors, eq 57).")
      .def("joint_points", [](const Arm5& arm, const py::object& qo) {
        darray q = checked(qo, "q");
        require_shape(q, {5}, "q", "(5,)");
        py::array_t<double> out({4, 3});
        double* o = out.mutable_data();
        arm.joint_points(q.data(), o, o + 3, o + 6, o + 9);
        return out;
      }, py::arg("q"), "Rows p0, p1, p2, p_t at q.")
      .def("ik_pose", [](const Arm5& arm, const py::object& To, bool match_plane, double tol) {
        darray T = checked(To, "target pose");
        require_shape(T, {4, 4}, "target pose", "(4,4)");
        Arm5Result r;
        arm.ik_pose(T.data(), r, match_plane, tol);
        return result_tuple<Arm5Result, 5>(r, arm5_label);
      }, py::arg("pose"), py::arg("match_plane") = true, py::arg("plane_tol") = 1e-7)
      .def("ik_direction", [](const Arm5& arm, const py::object& po, const py::object& lo, bool both) {
        darray p = checked(po, "target position"), l = checked(lo, "direction");
        require_shape(p, {3}, "target position", "(3,)");
        require_shape(l, {3}, "direction", "(3,)");
        Arm5Result r;
        arm.ik_direction(p.data(), l.data(), r, both);
        return result_tuple<Arm5Result, 5>(r, arm5_label);
      }, py::arg("position"), py::arg("direction"), py::arg("both_points") = true)
      .def("ik_plane", [](const Arm5& arm, const py::object& po, const py::object& no, double tol) {
        darray p = checked(po, "target position"), n = checked(no, "plane normal");
        require_shape(p, {3}, "target position", "(3,)");
        require_shape(n, {3}, "plane normal", "(3,)");
        Arm5Result r;
        arm.ik_position_plane(p.data(), n.data(), r, tol);
        return result_tuple<Arm5Result, 5>(r, arm5_label);
      }, py::arg("position"), py::arg("normal"), py::arg("plane_tol") = 1e-7)
      .def("ik_position", [](const Arm5& arm, const py::object& po) {
        darray p = checked(po, "target position");
        require_shape(p, {3}, "target position", "(3,)");
        Arm5Result r;
        arm.ik_position(p.data(), r);
        return result_tuple<Arm5Result, 5>(r, arm5_label);
      }, py::arg("position"))
      .def("reachability", [](const Arm5& arm, const py::object& po) {
        darray p = checked(po, "target position");
        require_shape(p, {3}, "target position", "(3,)");
        ReachReason why;
        const Reach v = arm.reachability(p.data(), &why);
        return py::make_tuple(reach_name(v), reach_reason_text(why));
      }, py::arg("position"))
      .def("entities", [](const Arm5& arm, const py::object& po, const py::object& lo, unsigned bits) {
        darray p = checked(po, "target position"), l = checked(lo, "direction");
        require_shape(p, {3}, "target position", "(3,)");
        require_shape(l, {3}, "direction", "(3,)");
        const Arm5Entities E = arm.entities(p.data(), l.data(), bits);
        py::dict d;
        d["S_t"] = E.S_t; d["l_t"] = E.l_t; d["P_n2"] = E.P_n2; d["S_0"] = E.S_0; d["pi_0"] = E.pi_0;
        d["z_0"] = E.z_0; d["pi_1"] = E.pi_1; d["P_p0"] = E.P_p0; d["S_1"] = E.S_1; d["S_2"] = E.S_2;
        d["P_n1"] = E.P_n1; d["pi_3*"] = E.pi_3s; d["l_1*"] = E.l_1s; d["l_2*"] = E.l_2s; d["l_3*"] = E.l_3s;
        return d;
      }, py::arg("position"), py::arg("direction"), py::arg("branch"))
      .def("ik_batch", [](const Arm5& arm, const py::object& To, bool match_plane, double tol) {
        darray T = checked(To, "target poses");
        if (T.ndim() != 3 || T.shape(1) != 4 || T.shape(2) != 4)
          throw std::invalid_argument("target poses: expected shape (N,4,4), got " + shape_str(T));
        const py::ssize_t n = T.shape(0);
        constexpr int K = 8;  // near wrist point only: shoulder x elbow x wrist sign
        py::array_t<double> sol({n, py::ssize_t(K), py::ssize_t(5)});
        py::array_t<bool> valid({n, py::ssize_t(K)});
        py::array_t<bool> inside({n, py::ssize_t(K)});
        py::array_t<int> reach(n);
        const double* tp = T.data();
        double* sp = sol.mutable_data();
        bool* vp = valid.mutable_data();
        bool* ip = inside.mutable_data();
        int* rp = reach.mutable_data();
        {
          py::gil_scoped_release release;
          Arm5Result r;
          for (py::ssize_t i = 0; i < n; ++i) {
            arm.ik_pose(tp + 16 * i, r, match_plane, tol);
            rp[i] = static_cast<int>(r.reach);
            for (int k = 0; k < K; ++k) {
              const bool v = k < r.count;
              vp[K * i + k] = v;
              ip[K * i + k] = v && r.within_limits[k];
              for (int j = 0; j < 5; ++j) sp[(K * i + k) * 5 + j] = v ? r.q[k][j] : NAN;
            }
          }
        }
        return py::make_tuple(sol, valid, inside, reach);
      }, py::arg("poses"), py::arg("match_plane") = true, py::arg("plane_tol") = 1e-7);

  py::class_<PanTilt>(m, "PanTiltCore", "Compiled core of cgakin.ik.PanTilt (use that class).")
      .def(py::init([](double h, double d2, const py::object& lower, const py::object& upper) {
             darray lo = checked(lower, "limits lower"), hi = checked(upper, "limits upper");
             require_shape(lo, {2}, "limits lower", "(2,)");
             require_shape(hi, {2}, "limits upper", "(2,)");
             return PanTilt(h, d2, {lo.at(0), lo.at(1)}, {hi.at(0), hi.at(1)});
           }),
           py::arg("h"), py::arg("d2"), py::arg("lower"), py::arg("upper"))
      .def_property_readonly("h", &PanTilt::h)
      .def_property_readonly("d2", &PanTilt::d2)
      .def_property_readonly("lower", [](const PanTilt& a) { return a.lower(); })
      .def_property_readonly("upper", [](const PanTilt& a) { return a.upper(); })
      .def("fk", [](const PanTilt& head, const py::object& qo) -> py::object {
        darray q = checked(qo, "q");
        const py::ssize_t n = item_or_batch(q, 2, "q");
        if (n < 0) {
          double T[16];
          head.fk(q.data(), T);
          return pose_array(T);
        }
        py::array_t<double> out({n, py::ssize_t(4), py::ssize_t(4)});
        const double* qp = q.data();
        double* op = out.mutable_data();
        {
          py::gil_scoped_release release;
          for (py::ssize_t i = 0; i < n; ++i) head.fk(qp + 2 * i, op + 16 * i);
        }
        return out;
      }, py::arg("q"))
      .def("joint_lines", [](const PanTilt& head) {
        std::vector<Multivector> v;
        for (const auto& L : head.joint_lines()) v.push_back(L.to_bivector().to_multivector());
        return v; }, "The pan and tilt axis lines at the home pose (IPNS line bivectors).")
      .def("ik", [](const PanTilt& head, const py::object& po) {
        darray p = checked(po, "target");
        require_shape(p, {3}, "target", "(3,)");
        PanTiltResult r;
        head.ik(p.data(), r);
        return result_tuple<PanTiltResult, 2>(r, pan_tilt_label);
      }, py::arg("target"))
      .def("entities", [](const PanTilt& head, const py::object& po, unsigned bits) {
        darray p = checked(po, "target");
        require_shape(p, {3}, "target", "(3,)");
        const PanTiltEntities E = head.entities(p.data(), bits);
        py::dict d;
        d["S_1"] = E.S_1; d["S_2"] = E.S_2; d["pi_1"] = E.pi_1; d["P_p2"] = E.P_p2; d["l_2*"] = E.l_2s; d["pi_2*"] = E.pi_2s;
        return d;
      }, py::arg("target"), py::arg("branch"))
      .def("ik_batch", [](const PanTilt& head, const py::object& po) {
        darray P = checked(po, "targets");
        if (P.ndim() != 2 || P.shape(1) != 3)
          throw std::invalid_argument("targets: expected shape (N,3), got " + shape_str(P));
        const py::ssize_t n = P.shape(0);
        py::array_t<double> sol({n, py::ssize_t(2), py::ssize_t(2)});
        py::array_t<bool> valid({n, py::ssize_t(2)});
        py::array_t<bool> inside({n, py::ssize_t(2)});
        const double* pp = P.data();
        double* sp = sol.mutable_data();
        bool* vp = valid.mutable_data();
        bool* ip = inside.mutable_data();
        {
          py::gil_scoped_release release;
          PanTiltResult r;
          for (py::ssize_t i = 0; i < n; ++i) {
            head.ik(pp + 3 * i, r);
            for (int k = 0; k < 2; ++k) {
              const bool v = k < r.count;
              vp[2 * i + k] = v;
              ip[2 * i + k] = v && r.within_limits[k];
              for (int j = 0; j < 2; ++j) sp[(2 * i + k) * 2 + j] = v ? r.q[k][j] : NAN;
            }
          }
        }
        return py::make_tuple(sol, valid, inside);
      }, py::arg("targets"));
}
