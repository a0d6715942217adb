// Python bindings of the ik layer: the 5-DOF arm and the pan-tilt head (section 6.1, 7.1, 8.1).
// The user-facing classes with result objects live in python/cgakin/ik.py; these are
// the compiled cores (_core.Arm5Core, _core.PanTiltCore).  Every check of the input is
// made here or in the C++ layer, not again in Python.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "bind.hpp"
#include "cgakin/ik/arm5.hpp"
#include "cgakin/ik/pan_tilt.hpp"
#include "bind_ik_util.hpp"
#include "numpy_util.hpp"

namespace py = pybind11;
using namespace cgakin;
using namespace cgakin::py_util;
using namespace cgakin::bind_ik_util;

namespace {

constexpr int kReasonCount = static_cast<int>(ReachReason::sw_roots_coincide) + 1;


std::string pan_tilt_label(unsigned bits) { return (bits & pan_tilt_branch::back) ? "back" : "front"; }


py::dict arm_batch(const Arm5& arm, const py::object& To, bool match_plane, double tol) {
  darray T = checked(To, "target poses");
  if (T.ndim() != 3 || T.shape(1) != 4 || T.shape(2) != 4)
    throw std::invalid_argument("target poses: expected shape (N,4,4), got " + shape_str(T));
  const py::ssize_t n = T.shape(0);
  constexpr int K = arm5_branch::pose_slots;
  BatchArrays B(n, K, 5);
  const double* tp = T.data();
  double* sp = B.sol.mutable_data();
  bool *vp = B.valid.mutable_data(), *ip = B.inside.mutable_data();
  int *rp = B.reach.mutable_data(), *wp = B.reason.mutable_data(), *ep = B.extra.mutable_data();
  {
    py::gil_scoped_release release;
    Arm5Result r;
    for (py::ssize_t i = 0; i < n; ++i) {
      arm.ik_pose(tp + 16 * i, r, match_plane, tol);
      store_item(r, i, K, 5, arm5_branch::pose_slot, sp, vp, ip, rp, wp, ep);
    }
  }
  std::vector<std::string> labels;
  for (int k = 0; k < K; ++k) labels.push_back(arm5_label(arm5_branch::pose_slot_bits(k)));
  return B.dict(labels);
}


py::dict head_batch(const PanTilt& head, const py::object& po) {
  darray P = checked(po, "targets");
  if (P.ndim() != 2 || P.shape(1) != 3) throw std::invalid_argument("targets: expected shape (N,3), got " + shape_str(P));
  const py::ssize_t n = P.shape(0);
  constexpr int K = pan_tilt_branch::slots;
  BatchArrays B(n, K, 2);
  const double* pp = P.data();
  double* sp = B.sol.mutable_data();
  bool *vp = B.valid.mutable_data(), *ip = B.inside.mutable_data();
  int *rp = B.reach.mutable_data(), *wp = B.reason.mutable_data(), *ep = B.extra.mutable_data();
  {
    py::gil_scoped_release release;
    PanTiltResult r;
    for (py::ssize_t i = 0; i < n; ++i) {
      head.ik(Eigen::Vector3d(pp[3 * i], pp[3 * i + 1], pp[3 * i + 2]), r);
      store_item(r, i, K, 2, [](unsigned bits) { return (bits & pan_tilt_branch::back) ? 1 : 0; }, sp, vp, ip, rp, wp, ep);
    }
  }
  return B.dict({"front", "back"});
}

// The capability-map kernel of cgakin.workspace: for each position (M,3) the number of tool
// frames (D,3,3) (z column = the tool direction l_t) whose tool line ik_pose(match_plane =
// false) reaches with some branch within the limits -- the same answers as ik_batch of the
// M*D poses, without building them or their (M*D,8,5) solutions.  With prune, positions
// whose section 8.1 verdict is unreachable skip the IK (no direction reaches them).
// Returns (reached (M,) int32, verdict (M,) int8, IK verdict counts (6,) int64: the five
// reach codes and, last, the problems pruned).
py::tuple arm_capability(const Arm5& arm, const py::object& po, const py::object& fo, bool prune) {
  darray P = checked(po, "positions");
  darray F = checked(fo, "frames");
  if (P.ndim() != 2 || P.shape(1) != 3) throw std::invalid_argument("positions: expected shape (M,3), got " + shape_str(P));
  if (F.ndim() != 3 || F.shape(1) != 3 || F.shape(2) != 3 || F.shape(0) < 1)
    throw std::invalid_argument("frames: expected shape (D,3,3) with D >= 1, got " + shape_str(F));
  const py::ssize_t m = P.shape(0), D = F.shape(0);
  py::array_t<int> reached(m);
  py::array_t<signed char> verdict(m);
  py::array_t<long long> codes(6);
  const double *pp = P.data(), *fp = F.data();
  int* rp = reached.mutable_data();
  signed char* vp = verdict.mutable_data();
  long long* cp = codes.mutable_data();
  {
    py::gil_scoped_release release;
    std::fill(cp, cp + 6, 0LL);
    Arm5Result r;
    double T[16] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1};
    for (py::ssize_t i = 0; i < m; ++i) {
      const Eigen::Vector3d p(pp[3 * i], pp[3 * i + 1], pp[3 * i + 2]);
      const Reach v = arm.reachability(p);
      vp[i] = static_cast<signed char>(v);
      rp[i] = 0;
      if (prune && v == Reach::unreachable) {
        cp[5] += D;
        continue;
      }
      for (py::ssize_t k = 0; k < D; ++k) {
        const double* R = fp + 9 * k;
        for (int a = 0; a < 3; ++a) {
          T[4 * a] = R[3 * a], T[4 * a + 1] = R[3 * a + 1], T[4 * a + 2] = R[3 * a + 2], T[4 * a + 3] = p[a];
        }
        arm.ik_pose(T, r, false, 1e-7);
        bool ok = false;
        for (int b = 0; b < r.count && !ok; ++b) ok = r.within_limits[b];
        rp[i] += ok;
        ++cp[static_cast<int>(r.reach)];
      }
    }
  }
  return py::make_tuple(reached, verdict, codes);
}


template <std::size_t N>
std::vector<Multivector> line_mvs(const std::array<LineBivector, N>& lines) {
  std::vector<Multivector> v;
  for (const auto& L : lines) v.push_back(L.to_bivector().to_multivector());
  return v;
}

}  // namespace

static void wrap_arm5(py::module_& m);
static void wrap_pan_tilt(py::module_& m);
void wrap_ik_arms(py::module_& m);  // bind_ik_arms.cpp: UrArm, OpwArm, SrsArm
void wrap_ik_fitted(py::module_& m);  // bind_ik_fitted.cpp

void wrap_ik(py::module_& m) {
  m.def("reach_verdicts", [] {
    std::vector<std::string> v;
    for (int k = 0; k <= static_cast<int>(Reach::singular); ++k) v.emplace_back(reach_name(static_cast<Reach>(k)));
    return v;
  }, "The verdict names, indexed by the reach codes of the batch forms.");
  m.def("reach_reasons", [] {
    std::vector<std::string> v;
    for (int k = 0; k < kReasonCount; ++k) v.emplace_back(reach_reason_text(static_cast<ReachReason>(k)));
    return v;
  }, "The reason texts, indexed by the reason codes of the batch forms.");
  wrap_arm5(m);
  wrap_pan_tilt(m);
  wrap_ik_arms(m);
  wrap_ik_fitted(m);
}

void wrap_arm5(py::module_& m) {
  py::class_<Arm5>(m, "Arm5Core", "Compiled core of cgakin.ik.Arm5 (use that class).")
      .def(py::init([](double d0, double h, double d1, double d2, double d3, const py::object& lower, const py::object& upper) {
             return Arm5(d0, h, d1, d2, d3, limits<5>(lower, "limits lower", Arm5::default_lower()),
                         limits<5>(upper, "limits upper", Arm5::default_upper()));
           }),
           py::arg("d0"), py::arg("h"), py::arg("d1"), py::arg("d2"), py::arg("d3"), py::arg("lower") = py::none(),
           py::arg("upper") = py::none())
      .def_property_readonly("d0", &Arm5::d0, "Distance origin -> shoulder p0 (eq 78), length units.")
      .def_property_readonly("h", &Arm5::h, "Height of the plane pi_0: y = h of the shoulder p0 (eq 79).")
      .def_property_readonly("r0", &Arm5::r0, "Horizontal radius sqrt(d0^2 - h^2) of the shoulder circle z_0 (eq 80).")
      .def_property_readonly("d1", &Arm5::d1, "Upper arm length p0 -> p1.")
      .def_property_readonly("d2", &Arm5::d2, "Forearm length p1 -> p2.")
      .def_property_readonly("d3", &Arm5::d3, "Wrist-to-tool length p2 -> p_t.")
      .def_property_readonly("lower", [](const Arm5& a) { return a.lower(); }, "Lower joint limits, 5 floats (rad).")
      .def_property_readonly("upper", [](const Arm5& a) { return a.upper(); }, "Upper joint limits, 5 floats (rad).")
      .def("fk", &fk_any<Arm5, 5>, py::arg("q"), "Gripper pose(s): q (5,) -> (4,4), or (N,5) -> (N,4,4).")
      .def("chain", [](const Arm5& arm) { return std::make_shared<Chain>(arm.chain()); },
           "The arm as a kinematics Chain (same fk, line Jacobian of eqs 71-73).")
      .def("joint_lines", [](const Arm5& arm) { return line_mvs(arm.joint_lines()); },
           "The five joint axis lines at the home pose (IPNS line bivectors, eq 57).")
      .def("joint_points", [](const Arm5& arm, const py::object& qo) {
        darray q = checked(qo, "q");
        require_shape(q, {5}, "q", "(5,)");
        const Arm5Points P = arm.joint_points(q.data());
        py::array_t<double> out({4, 3});
        double* o = out.mutable_data();
        for (int i = 0; i < 3; ++i) o[i] = P.p0[i], o[3 + i] = P.p1[i], o[6 + i] = P.p2[i], o[9 + i] = P.pt[i];
        return out;
      }, py::arg("q"), "Rows p0, p1, p2, p_t at q.")
      .def("ik_pose", [](const Arm5& arm, const py::object& To, bool match_plane, double tol) {
        darray T = checked(To, "target pose");
        require_shape(T, {4, 4}, "target pose", "(4,4)");
        Arm5Result r;
        arm.ik_pose(T.data(), r, match_plane, tol);
        return result_tuple<Arm5Result, 5>(r, arm5_label);
      }, py::arg("pose"), py::arg("match_plane") = true, py::arg("plane_tol") = 1e-7,
         "Every branch for a (4,4) gripper pose (see Arm5.ik): (verdict, reason, q (k,5) rad, labels, "
         "within_limits (k,)). ValueError for another shape or non-finite values.")
      .def("ik_direction", [](const Arm5& arm, const py::object& po, const py::object& lo, bool both) {
        Arm5Result r;
        arm.ik_direction(vec3(po, "target position"), vec3(lo, "direction"), r, both);
        return result_tuple<Arm5Result, 5>(r, arm5_label);
      }, py::arg("position"), py::arg("direction"), py::arg("both_points") = true,
         "Every branch for the tool line through position (3,) along direction (3,) (eqs 74-95); both_points: "
         "both points of P_n2 (near/far), else only near. Returns (verdict, reason, q (k,5), labels, within_limits).")
      .def("ik_direction_plane", [](const Arm5& arm, const py::object& po, const py::object& lo, const py::object& no,
                                    double tol) {
        darray n = checked(no, "plane");
        if (n.ndim() != 1 || (n.shape(0) != 3 && n.shape(0) != 4))
          throw std::invalid_argument("plane: expected a normal (3,) or [n, d] (4,), got shape " + shape_str(n));
        Arm5Result r;
        arm.ik_direction_plane(vec3(po, "target position"), vec3(lo, "direction"), Eigen::Vector3d(n.at(0), n.at(1), n.at(2)),
                               r, tol);
        return result_tuple<Arm5Result, 5>(r, arm5_label);
      }, py::arg("position"), py::arg("direction"), py::arg("plane"), py::arg("plane_tol") = 1e-7,
         "A tool line with a gripper plane (normal (3,), or [n, d] (4,) of which only n is used).")
      .def("ik_plane", [](const Arm5& arm, const py::object& po, const py::object& no, double tol) {
        darray n = checked(no, "plane");
        if (n.ndim() != 1 || (n.shape(0) != 3 && n.shape(0) != 4))
          throw std::invalid_argument("plane: expected a normal (3,) or [n, d] (4,), got shape " + shape_str(n));
        Arm5Result r;
        arm.ik_position_plane(vec3(po, "target position"), Eigen::Vector3d(n.at(0), n.at(1), n.at(2)), r, tol);
        return result_tuple<Arm5Result, 5>(r, arm5_label);
      }, py::arg("position"), py::arg("plane"), py::arg("plane_tol") = 1e-7,
         "Position and gripper plane (normal (3,), or [n, d] (4,) of which only n is used), eqs 96-101.")
      .def("ik_position", [](const Arm5& arm, const py::object& po) {
        Arm5Result r;
        arm.ik_position(vec3(po, "target position"), r);
        return result_tuple<Arm5Result, 5>(r, arm5_label);
      }, py::arg("position"),
         "Touching a point (section 8.1): every branch for the default wrist point, the highest reachable p2 "
         "(see Arm5.ik). Returns (verdict, reason, q (k,5), labels, within_limits).")
      .def("reachability", [](const Arm5& arm, const py::object& po) {
        ReachReason why;
        const Reach v = arm.reachability(vec3(po, "target position"), &why);
        return py::make_tuple(reach_name(v), reach_reason_text(why));
      }, py::arg("position"), "(verdict, reason) of section 8.1 for position (3,) alone, joint limits ignored.")
      .def("entities", [](const Arm5& arm, const py::object& po, const py::object& lo, unsigned bits) {
        const Arm5Entities E = arm.entities(vec3(po, "target position"), vec3(lo, "direction"), bits);
        py::dict d;
        d["S_t"] = E.S_t; d["l_t"] = E.l_t; d["P_n2"] = E.P_n2; d["S_0"] = E.S_0; d["pi_0"] = E.pi_0;
        d["z_0"] = E.z_0; d["pi_1"] = E.pi_1; d["P_p0"] = E.P_p0; d["S_1"] = E.S_1; d["S_2"] = E.S_2;
        d["P_n1"] = E.P_n1; d["pi_3*"] = E.pi_3s; d["l_1*"] = E.l_1s; d["l_2*"] = E.l_2s; d["l_3*"] = E.l_3s;
        return d;
      }, py::arg("position"), py::arg("direction"), py::arg("branch"),
         "The paper's entities (eqs 74-90) of one branch (label bits) of the tool line target, as a dict of "
         "Multivectors (names as in the paper, starred = OPNS). ValueError if the branch does not exist.")
      .def("reachability_batch", [](const Arm5& arm, const py::object& po) {
        darray P = checked(po, "positions");
        if (P.ndim() != 2 || P.shape(1) != 3) throw std::invalid_argument("positions: expected shape (N,3), got " + shape_str(P));
        const py::ssize_t n = P.shape(0);
        py::array_t<int> reach(n), reason(n);
        const double* pp = P.data();
        int *rp = reach.mutable_data(), *wp = reason.mutable_data();
        {
          py::gil_scoped_release release;
          for (py::ssize_t i = 0; i < n; ++i) {
            ReachReason why;
            rp[i] = static_cast<int>(arm.reachability(Eigen::Vector3d(pp[3 * i], pp[3 * i + 1], pp[3 * i + 2]), &why));
            wp[i] = static_cast<int>(why);
          }
        }
        return py::make_tuple(reach, reason);
      }, py::arg("positions"), "Section 8.1 verdicts of N positions (N,3), GIL released: (reach codes, reason codes).")
      .def("capability", &arm_capability, py::arg("positions"), py::arg("frames"), py::arg("prune") = true,
           "Capability-map kernel, GIL released: (reached (M,), verdict (M,), IK verdict counts (6,)) of the tool\n"
           "frames (D,3,3) at the positions (M,3) (see cgakin.workspace).")
      .def(py::pickle([](const Arm5& a) { return py::make_tuple(a.d0(), a.h(), a.d1(), a.d2(), a.d3(), a.lower(), a.upper()); },
                      [](const py::tuple& t) {
                        if (t.size() != 7) throw std::invalid_argument("Arm5Core pickle state: expected 7 entries");
                        return Arm5(t[0].cast<double>(), t[1].cast<double>(), t[2].cast<double>(), t[3].cast<double>(),
                                    t[4].cast<double>(), t[5].cast<std::array<double, 5>>(), t[6].cast<std::array<double, 5>>());
                      }))
      .def("ik_batch", &arm_batch, py::arg("poses"), py::arg("match_plane") = true, py::arg("plane_tol") = 1e-7,
           "IK of N poses (N,4,4) in the 8 fixed slots of a pose target, GIL released: a dict of arrays.");
}

void wrap_pan_tilt(py::module_& m) {
  py::class_<PanTilt>(m, "PanTiltCore", "Compiled core of cgakin.ik.PanTilt (use that class).")
      .def(py::init([](double h, double d2, const py::object& lower, const py::object& upper) {
             return PanTilt(h, d2, limits<2>(lower, "limits lower", PanTilt::default_lower()),
                            limits<2>(upper, "limits upper", PanTilt::default_upper()));
           }),
           py::arg("h"), py::arg("d2"), py::arg("lower") = py::none(), py::arg("upper") = py::none())
      .def_property_readonly("h", &PanTilt::h, "Height of the tilt centre p1 = (0, h, 0) on the pan axis l_y.")
      .def_property_readonly("d2", &PanTilt::d2, "Offset from the tilt centre p1 to the cameras' centre p2.")
      .def_property_readonly("lower", [](const PanTilt& a) { return a.lower(); }, "Lower limits (pan, tilt) in rad.")
      .def_property_readonly("upper", [](const PanTilt& a) { return a.upper(); }, "Upper limits (pan, tilt) in rad.")
      .def("fk", &fk_any<PanTilt, 2>, py::arg("q"), "Camera pose(s): q (2,) -> (4,4), or (N,2) -> (N,4,4).")
      .def("chain", [](const PanTilt& head) { return std::make_shared<Chain>(head.chain()); },
           "The head as a kinematics Chain (same fk, line Jacobian of eqs 71-73).")
      .def("joint_lines", [](const PanTilt& head) { return line_mvs(head.joint_lines()); },
           "The pan and tilt axis lines at the home pose (IPNS line bivectors).")
      .def("ik", [](const PanTilt& head, const py::object& po) {
        PanTiltResult r;
        head.ik(vec3(po, "target"), r);
        return result_tuple<PanTiltResult, 2>(r, pan_tilt_label);
      }, py::arg("target"),
         "Both (pan, tilt) branches fixating target (3,) (eqs 114-118): (verdict, reason, q (k,2) rad, labels "
         "front/back, within_limits (k,)).")
      .def("entities", [](const PanTilt& head, const py::object& po, unsigned bits) {
        const PanTiltEntities E = head.entities(vec3(po, "target"), bits);
        py::dict d;
        d["S_1"] = E.S_1; d["S_2"] = E.S_2; d["pi_1"] = E.pi_1; d["P_p2"] = E.P_p2; d["l_2*"] = E.l_2s; d["pi_2*"] = E.pi_2s;
        return d;
      }, py::arg("target"), py::arg("branch"),
         "The entities of eqs 114-117 for branch 0 (front) or 1 (back), a dict of Multivectors (starred = OPNS). "
         "ValueError where they are undefined.")
      .def(py::pickle([](const PanTilt& a) { return py::make_tuple(a.h(), a.d2(), a.lower(), a.upper()); },
                      [](const py::tuple& t) {
                        if (t.size() != 4) throw std::invalid_argument("PanTiltCore pickle state: expected 4 entries");
                        return PanTilt(t[0].cast<double>(), t[1].cast<double>(), t[2].cast<std::array<double, 2>>(),
                                       t[3].cast<std::array<double, 2>>());
                      }))
      .def("ik_batch", &head_batch, py::arg("targets"),
           "IK of N targets (N,3) in the 2 fixed slots front, back, GIL released: a dict of arrays.");
}

