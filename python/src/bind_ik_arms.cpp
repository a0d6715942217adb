// Python bindings of the ik layer's 6R and 7R arms: UrArm, OpwArm (closed form by spheres,
// 8 branches) and SrsArm (at an arm angle).  The user-facing classes are in
// python/cgakin/_ik_6r.py and _ik_7r.py; these are their compiled cores.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <exception>
#include <memory>
#include <thread>
#include <string>
#include <vector>

#include "bind.hpp"
#include "bind_ik_util.hpp"
#include "cgakin/ik/opw_arm.hpp"
#include "cgakin/ik/spherical_wrist.hpp"
#include "cgakin/ik/srs_arm.hpp"
#include "cgakin/ik/ur_arm.hpp"
#include "numpy_util.hpp"

namespace py = pybind11;
using namespace cgakin;
using namespace cgakin::py_util;
using namespace cgakin::bind_ik_util;

namespace {

// How many threads a batch of n items uses: `threads` (0: one per core), at most one per
// 1024 items (below that a thread costs more than it saves), at least 1.
int batch_threads(int threads, py::ssize_t n) {
  if (threads < 0) throw std::invalid_argument("threads: expected 0 (one per core) or a positive count, got " +
                                               std::to_string(threads));
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int want = threads == 0 ? cores : threads;
  return static_cast<int>(std::max<py::ssize_t>(1, std::min<py::ssize_t>(want, n / 1024)));
}

// IK of N poses (N,4,4) of an arm in its 8 fixed slots (slot = the branch bits): solve(i, T, r)
// answers item i.  With several threads each takes a contiguous range of items (disjoint rows
// of the outputs, so the answers are the same as with one); a pose that throws is reported as
// the first such item, as one thread would.
template <class Result, int Dof, class Solve>
py::dict arm_slots_batch(const py::object& To, std::string (*label)(unsigned), Solve solve, int threads = 1) {
  darray T = checked(To, "target poses");
  if (T.ndim() != 3 || T.shape(1) != 4 || T.shape(2) != 4)
    throw std::invalid_argument("target poses: expected shape (N,4,4), got " + shape_str(T));
  const py::ssize_t n = T.shape(0);
  constexpr int K = 8;
  const int nt = batch_threads(threads, n);
  BatchArrays B(n, K, Dof);
  const double* tp = T.data();
  double* sp = B.sol.mutable_data();
  bool *vp = B.valid.mutable_data(), *ip = B.inside.mutable_data();
  int *rp = B.reach.mutable_data(), *wp = B.reason.mutable_data(), *ep = B.extra.mutable_data();
  std::vector<std::exception_ptr> error(nt);
  std::vector<py::ssize_t> at(nt, n);
  auto range = [&](int t) {
    Result r;
    for (py::ssize_t i = n * t / nt; i < n * (t + 1) / nt; ++i) {
      try {
        solve(i, tp + 16 * i, r);
      } catch (...) {
        error[t] = std::current_exception(), at[t] = i;
        return;
      }
      store_item(r, i, K, Dof, [](unsigned bits) { return static_cast<int>(bits); }, sp, vp, ip, rp, wp, ep);
    }
  };
  {
    py::gil_scoped_release release;
    std::vector<std::thread> pool;
    for (int t = 1; t < nt; ++t) pool.emplace_back(range, t);
    range(0);
    for (auto& th : pool) th.join();
  }
  for (int t = 0; t < nt; ++t)
    if (error[t]) std::rethrow_exception(error[t]);  // ranges are in order: the first bad item
  std::vector<std::string> labels;
  for (int k = 0; k < K; ++k) labels.push_back(label(static_cast<unsigned>(k)));
  return B.dict(labels);
}

// The 8 fixed slots of a 6R arm (UrArm, OpwArm).
template <class Arm, class Result>
py::dict arm6_batch(const Arm& arm, const py::object& To, std::string (*label)(unsigned), int threads) {
  return arm_slots_batch<Result, 6>(To, label, [&arm](py::ssize_t, const double* T, Result& r) { arm.ik(T, r); },
                                    threads);
}

// The answer tuple of one pose of a 6R arm.
template <class Arm, class Result>
py::tuple arm6_ik(const Arm& arm, const py::object& To, std::string (*label)(unsigned)) {
  darray T = checked(To, "target pose");
  require_shape(T, {4, 4}, "target pose", "(4,4)");
  Result r;
  arm.ik(T.data(), r);
  return result_tuple<Result, 6>(r, label);
}

void wrap_ur(py::module_& m) {
  py::class_<UrArm>(m, "UrArmCore", "Compiled core of cgakin.ik.UrArm (use that class).")
      .def(py::init([](double d1, double a2, double a3, double d4, double d5, double d6, const py::object& lower,
                       const py::object& upper) {
             return UrArm(UrParameters{d1, a2, a3, d4, d5, d6}, limits<6>(lower, "limits lower", UrArm::default_lower()),
                          limits<6>(upper, "limits upper", UrArm::default_upper()));
           }),
           py::arg("d1"), py::arg("a2"), py::arg("a3"), py::arg("d4"), py::arg("d5"), py::arg("d6"),
           py::arg("lower") = py::none(), py::arg("upper") = py::none())
      .def_property_readonly("parameters", [](const UrArm& a) {
            const UrParameters& p = a.parameters();
            return py::make_tuple(p.d1, p.a2, p.a3, p.d4, p.d5, p.d6);
          }, "(d1, a2, a3, d4, d5, d6), the standard DH lengths.")
      .def_property_readonly("lower", &UrArm::lower, "Lower joint limits (rad).")
      .def_property_readonly("upper", &UrArm::upper, "Upper joint limits (rad).")
      .def("fk", &fk_any<UrArm, 6>, py::arg("q"), "Flange pose(s): q (6,) -> (4,4), or (N,6) -> (N,4,4).")
      .def("chain", [](const UrArm& arm) { return std::make_shared<Chain>(arm.chain()); },
           "The arm as a kinematics Chain (the DH table; same fk).")
      .def("ik", [](const UrArm& arm, const py::object& T) { return arm6_ik<UrArm, UrResult>(arm, T, ur_label); },
           py::arg("pose"), "(reach, reason, solutions (k,6), labels, within_limits) of a (4,4) pose.")
      .def("ik_batch", [](const UrArm& arm, const py::object& T, int threads) {
             return arm6_batch<UrArm, UrResult>(arm, T, ur_label, threads);
           }, py::arg("poses"), py::arg("threads") = 1,
           "IK of N poses (N,4,4) in the 8 fixed slots (slot = branch bits), GIL released: a dict of arrays.");
}

void wrap_opw(py::module_& m) {
  py::class_<OpwArm>(m, "OpwArmCore", "Compiled core of cgakin.ik.OpwArm (use that class).")
      .def(py::init([](double a1, double a2, double b, double c1, double c2, double c3, double c4, const py::object& lower,
                       const py::object& upper) {
             return OpwArm(OpwParameters{a1, a2, b, c1, c2, c3, c4},
                           limits<6>(lower, "limits lower", OpwArm::default_lower()),
                           limits<6>(upper, "limits upper", OpwArm::default_upper()));
           }),
           py::arg("a1"), py::arg("a2"), py::arg("b"), py::arg("c1"), py::arg("c2"), py::arg("c3"), py::arg("c4"),
           py::arg("lower") = py::none(), py::arg("upper") = py::none())
      .def_property_readonly("parameters", [](const OpwArm& a) {
            const OpwParameters& p = a.parameters();
            return py::make_tuple(p.a1, p.a2, p.b, p.c1, p.c2, p.c3, p.c4);
          }, "(a1, a2, b, c1, c2, c3, c4), the OPW parameters.")
      .def_property_readonly("lower", &OpwArm::lower, "Lower joint limits (rad).")
      .def_property_readonly("upper", &OpwArm::upper, "Upper joint limits (rad).")
      .def("fk", &fk_any<OpwArm, 6>, py::arg("q"), "Flange pose(s): q (6,) -> (4,4), or (N,6) -> (N,4,4).")
      .def("chain", [](const OpwArm& arm) { return std::make_shared<Chain>(arm.chain()); },
           "The arm as a kinematics Chain (its axis lines at home; same fk).")
      .def("ik", [](const OpwArm& arm, const py::object& T) { return arm6_ik<OpwArm, OpwResult>(arm, T, opw_label); },
           py::arg("pose"), "(reach, reason, solutions (k,6), labels, within_limits) of a (4,4) pose.")
      .def("ik_batch",
           [](const OpwArm& arm, const py::object& T, int threads) {
             return arm6_batch<OpwArm, OpwResult>(arm, T, opw_label, threads);
           }, py::arg("poses"), py::arg("threads") = 1, "IK of N poses (N,4,4) in the 8 fixed slots (slot = branch bits), GIL released.");
}

// psi of item i: one arm angle for every pose, or one per pose (N,).
struct ArmAngles {
  darray a;
  bool each = false;
  double at(py::ssize_t i) const { return each ? a.data()[i] : a.data()[0]; }
};

ArmAngles arm_angles(const py::object& psi, py::ssize_t n) {
  ArmAngles A{checked(psi, "psi")};
  A.each = A.a.ndim() == 1;
  if (!(A.a.ndim() == 0 || (A.each && A.a.shape(0) == n)))
    throw std::invalid_argument("psi: expected a number or shape (" + std::to_string(n) + ",), got " + shape_str(A.a));
  return A;
}

py::object srs_arm_angle(const SrsArm& arm, const py::object& qo) {
  darray q = checked(qo, "q");
  const py::ssize_t n = item_or_batch(q, 7, "q");
  if (n < 0) return py::float_(arm.arm_angle(q.data()));
  py::array_t<double> out(n);
  for (py::ssize_t i = 0; i < n; ++i) out.mutable_at(i) = arm.arm_angle(q.data() + 7 * i);
  return out;
}

py::array_t<double> v3(const Eigen::Vector3d& v) {
  py::array_t<double> a(3);
  for (int i = 0; i < 3; ++i) a.mutable_at(i) = v[i];
  return a;
}

py::dict srs_circle(const SrsArm& arm, const py::object& To) {
  darray T = checked(To, "pose");
  require_shape(T, {4, 4}, "pose", "(4,4)");
  const ElbowCircle c = arm.elbow_circle(T.data());
  py::dict d;
  d["centre"] = v3(c.centre), d["normal"] = v3(c.normal);
  d["reference"] = v3(c.reference), d["radius"] = c.radius, d["real"] = c.real;
  d["reference_from_x"] = c.reference_from_x;
  return d;
}

py::dict srs_intervals(const SrsArm& arm, const py::object& To) {
  darray T = checked(To, "pose");
  require_shape(T, {4, 4}, "pose", "(4,4)");
  py::dict d;
  for (const ArmAngleIntervals& iv : arm.arm_angle_intervals(T.data())) {
    py::array_t<double> a({static_cast<py::ssize_t>(iv.intervals.size()), py::ssize_t(2)});
    for (std::size_t k = 0; k < iv.intervals.size(); ++k) a.mutable_at(k, 0) = iv.intervals[k][0], a.mutable_at(k, 1) = iv.intervals[k][1];
    d[py::str(srs_label(iv.branch))] = a;
  }
  return d;
}

void wrap_srs(py::module_& m) {
  py::class_<SrsArm>(m, "SrsArmCore", "Compiled core of cgakin.ik.SrsArm (use that class).")
      .def(py::init([](double d_bs, double d_se, double d_ew, double d_wf, const py::object& lower,
                       const py::object& upper) {
             return SrsArm(SrsParameters{d_bs, d_se, d_ew, d_wf}, limits<7>(lower, "limits lower", SrsArm::iiwa_lower()),
                           limits<7>(upper, "limits upper", SrsArm::iiwa_upper()));
           }),
           py::arg("d_bs"), py::arg("d_se"), py::arg("d_ew"), py::arg("d_wf"), py::arg("lower") = py::none(),
           py::arg("upper") = py::none())
      .def_property_readonly("parameters", [](const SrsArm& a) {
            const SrsParameters& p = a.parameters();
            return py::make_tuple(p.d_bs, p.d_se, p.d_ew, p.d_wf);
          }, "(d_bs, d_se, d_ew, d_wf), the four lengths.")
      .def_property_readonly("lower", &SrsArm::lower, "Lower joint limits (rad).")
      .def_property_readonly("upper", &SrsArm::upper, "Upper joint limits (rad).")
      .def("fk", &fk_any<SrsArm, 7>, py::arg("q"), "Flange pose(s): q (7,) -> (4,4), or (N,7) -> (N,4,4).")
      .def("arm_angle", &srs_arm_angle, py::arg("q"), "Arm angle(s) (rad): q (7,) -> float, or (N,7) -> (N,).")
      .def("elbow_circle", &srs_circle, py::arg("pose"), "The elbow circle of a (4,4) pose, a dict.")
      .def("elbow_circle_entity", [](const SrsArm& arm, const py::object& To) {
             darray T = checked(To, "pose");
             require_shape(T, {4, 4}, "pose", "(4,4)");
             return arm.elbow_circle_entity(T.data());
           }, py::arg("pose"), "The elbow circle as the IPNS meet of the shoulder and wrist spheres (eq 25).")
      .def("arm_angle_intervals", &srs_intervals, py::arg("pose"), "{label: (k,2) intervals of psi} of a (4,4) pose.")
      .def("chain", [](const SrsArm& arm) { return std::make_shared<Chain>(arm.chain()); },
           "The arm as a kinematics Chain (its axis lines at home; same fk).")
      .def("ik", [](const SrsArm& arm, const py::object& To, double psi) {
             darray T = checked(To, "target pose");
             require_shape(T, {4, 4}, "target pose", "(4,4)");
             SrsResult r;
             arm.ik(T.data(), psi, r);
             return result_tuple<SrsResult, 7>(r, srs_label);
           }, py::arg("pose"), py::arg("psi"), "(reach, reason, solutions (k,7), labels, within_limits) at arm angle psi.")
      .def("ik_batch", [](const SrsArm& arm, const py::object& To, const py::object& psi, int threads) {
             darray T = checked(To, "target poses");
             const ArmAngles A = arm_angles(psi, T.ndim() == 3 ? T.shape(0) : 0);
             for (py::ssize_t i = 0; i < (A.each ? A.a.shape(0) : 1); ++i)
               if (!std::isfinite(A.at(i))) throw std::invalid_argument("psi: must be finite, got " + std::to_string(A.at(i)));
             return arm_slots_batch<SrsResult, 7>(To, srs_label, [&](py::ssize_t i, const double* Ti, SrsResult& r) {
               arm.ik(Ti, A.at(i), r);
             }, threads);
           }, py::arg("poses"), py::arg("psi"), py::arg("threads") = 1,
           "IK of N poses (N,4,4) at psi (a number or (N,)) in the 8 fixed slots (slot = branch bits), GIL released.");
}

void wrap_spherical_wrist(py::module_& m) {
  using ChainPtr = std::shared_ptr<Chain>;
  py::class_<SphericalWristArm>(m, "SphericalWristArmCore", "Compiled core of cgakin.ik.SphericalWristArm (use that class).")
      .def(py::init([](const ChainPtr& c, double tol) {
             if (!c) throw std::invalid_argument("chain: expected a cgakin Chain, got None");
             if (!(tol > 0 && tol < 0.1)) throw std::invalid_argument("tol: expected a number in (0, 0.1), got " + std::to_string(tol));
             return SphericalWristArm(*c, tol);
           }), py::arg("chain"), py::arg("tol") = 1e-9)
      .def_static("why_not", [](const ChainPtr& c, double tol) {
             if (!c) throw std::invalid_argument("chain: expected a cgakin Chain, got None");
             return SphericalWristArm::why_not(*c, tol);
           },
                  py::arg("chain"), py::arg("tol") = 1e-9, "Why the chain is not of this kind ('' if it is).")
      .def_property_readonly("shoulder", [](const SphericalWristArm& a) {
            return a.shoulder() == SphericalWristArm::Shoulder::point ? "point" : "planar_elbow";
          }, "'point' (axes 1 and 2 meet) or 'planar_elbow' (axes 2 and 3 parallel).")
      .def_property_readonly("wrist_centre", [](const SphericalWristArm& a) { return v3(a.wrist_centre()); },
                             "The wrist centre at home (3,).")
      .def_property_readonly("size", &SphericalWristArm::size, "The length scale of the tolerances.")
      .def("chain", [](const SphericalWristArm& a) { return std::make_shared<Chain>(a.chain()); }, "The chain.")
      .def("fk", &fk_any<SphericalWristArm, 6>, py::arg("q"), "Tip pose(s): q (6,) -> (4,4), or (N,6) -> (N,4,4).")
      .def("ik", [](const SphericalWristArm& arm, const py::object& T) {
             return arm6_ik<SphericalWristArm, SwResult>(arm, T, sw_label);
           }, py::arg("pose"), "(reach, reason, solutions (k,6), labels, within_limits) of a (4,4) pose.")
      .def("ik_batch", [](const SphericalWristArm& arm, const py::object& T, int threads) {
             return arm6_batch<SphericalWristArm, SwResult>(arm, T, sw_label, threads);
           }, py::arg("poses"), py::arg("threads") = 1, "IK of N poses (N,4,4) in the 8 fixed slots (slot = branch bits), GIL released.");
}

}  // namespace

void wrap_ik_arms(py::module_& m) {
  wrap_ur(m);
  wrap_opw(m);
  wrap_srs(m);
  wrap_spherical_wrist(m);
}
