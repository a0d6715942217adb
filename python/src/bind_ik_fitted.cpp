// Python bindings of the fitted models (cgakin/ik/fitted_arm.hpp): _core.FittedArm5Core and
// _core.FittedPanTiltCore, wrapped by cgakin.ik.FittedArm5 / FittedPanTilt.  Called from
// wrap_ik (bind_ik.cpp).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "cgakin/ik/fitted_arm.hpp"
#include "numpy_util.hpp"

namespace py = pybind11;
using namespace cgakin;
using namespace cgakin::py_util;

namespace {

using ChainPtr = std::shared_ptr<Chain>;

Eigen::Vector3d vec3(const py::handle& obj, const char* what) {
  darray a = checked(obj, what);
  if (a.ndim() != 1 || a.shape(0) != 3) throw std::invalid_argument(std::string(what) + ": expected shape (3,), got " + shape_str(a));
  return Eigen::Vector3d(a.at(0), a.at(1), a.at(2));
}

py::dict report_dict(const FitReport& r) {
  py::dict d;
  d["names"] = r.names;
  d["angle"] = py::array_t<double>(r.angle.size(), r.angle.data());
  d["offset"] = py::array_t<double>(r.offset.size(), r.offset.data());
  d["max_angle"] = r.max_angle, d["max_offset"] = r.max_offset, d["size"] = r.size;
  return d;
}

PolishOptions options(int max_iterations, double tol_rel, double tol_rad, double damping, double plane_tol) {
  PolishOptions o;
  o.max_iterations = max_iterations, o.tol_rel = tol_rel, o.tol_rad = tol_rad, o.damping = damping, o.plane_tol = plane_tol;
  return o;
}

// (reach, reason, q (k,dof), labels, within_limits (k,), status (k,) str, position residual (k,),
//  orientation residual (k,), iterations (k,)) for every nominal branch.
template <int Dof, int Max>
py::tuple result_tuple(const PolishedResult<Dof, Max>& r, std::string (*label)(unsigned)) {
  const py::ssize_t n = r.count;
  py::array_t<double> q({n, py::ssize_t(Dof)}), pr(n), orr(n);
  py::array_t<bool> ok(n);
  py::array_t<int> it(n);
  py::list labels, status;
  for (py::ssize_t k = 0; k < n; ++k) {
    for (int j = 0; j < Dof; ++j) q.mutable_at(k, j) = r.q[k][j];
    ok.mutable_at(k) = r.within_limits[k];
    pr.mutable_at(k) = r.position_residual[k];
    orr.mutable_at(k) = r.orientation_residual[k];
    it.mutable_at(k) = r.iterations[k];
    labels.append(label(r.branch[k]));
    status.append(to_string(r.status[k]));
  }
  return py::make_tuple(reach_name(r.reach), reach_reason_text(r.reason), q, labels, ok, status, pr, orr, it);
}

// A gripper plane given as its normal (3,) or as [n, d] (4,), of which only n is used.
Eigen::Vector3d plane_normal(const py::object& no) {
  darray n = checked(no, "plane");
  if (n.ndim() != 1 || (n.shape(0) != 3 && n.shape(0) != 4))
    throw std::invalid_argument("plane: expected a normal (3,) or [n, d] (4,), got shape " + shape_str(n));
  return Eigen::Vector3d(n.at(0), n.at(1), n.at(2));
}

std::string head_label(unsigned bits) { return (bits & pan_tilt_branch::back) ? "back" : "front"; }

FitTolerance fit_tol(double max_angle, double max_offset_rel) { return FitTolerance{max_angle, max_offset_rel}; }

template <class Model, int Dof>
py::object fk_any(const Model& model, const py::object& qo) {
  darray q = checked(qo, "q");
  const py::ssize_t n = item_or_batch(q, Dof, "q");
  py::array_t<double> out(n < 0 ? std::vector<py::ssize_t>{4, 4} : std::vector<py::ssize_t>{n, 4, 4});
  const double* qp = q.data();
  double* op = out.mutable_data();
  {
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < std::max<py::ssize_t>(n, 1); ++i) model.fk(qp + Dof * i, op + 16 * i);
  }
  return out;
}

// IK of N poses (N,4,4), GIL released: the 8 pose slots (arm5_branch::pose_slot), status code
// -1 where the nominal solver gave no branch of that slot (else the BranchStatus value).
py::dict arm_batch(const FittedArm5& fit, const py::object& To, const PolishOptions& o) {
  darray T = checked(To, "target poses");
  if (T.ndim() != 3 || T.shape(1) != 4 || T.shape(2) != 4)
    throw std::invalid_argument("target poses: expected shape (N,4,4), got " + shape_str(T));
  const py::ssize_t n = T.shape(0);
  constexpr int K = arm5_branch::pose_slots;
  py::array_t<double> sol({n, py::ssize_t(K), py::ssize_t(5)}), pr({n, py::ssize_t(K)}), orr({n, py::ssize_t(K)});
  py::array_t<int> status({n, py::ssize_t(K)});
  py::array_t<bool> inside({n, py::ssize_t(K)});
  const double* tp = T.data();
  double *sp = sol.mutable_data(), *pp = pr.mutable_data(), *op = orr.mutable_data();
  int* st = status.mutable_data();
  bool* ip = inside.mutable_data();
  {
    py::gil_scoped_release release;  // a bad pose throws; unwinding re-acquires the GIL
    FittedArm5Result r;
    for (py::ssize_t i = 0; i < n; ++i) {
      fit.ik_pose(tp + 16 * i, r, o);
      for (int k = 0; k < K; ++k) {
        st[K * i + k] = -1, ip[K * i + k] = false, pp[K * i + k] = op[K * i + k] = NAN;
        for (int j = 0; j < 5; ++j) sp[(K * i + k) * 5 + j] = NAN;
      }
      for (int m = 0; m < r.count; ++m) {
        const int k = arm5_branch::pose_slot(r.branch[m]);
        if (st[K * i + k] == static_cast<int>(BranchStatus::converged)) continue;  // keep the first solution of a slot
        st[K * i + k] = static_cast<int>(r.status[m]);
        ip[K * i + k] = r.within_limits[m];
        pp[K * i + k] = r.position_residual[m], op[K * i + k] = r.orientation_residual[m];
        for (int j = 0; j < 5; ++j) sp[(K * i + k) * 5 + j] = r.q[m][j];
      }
    }
  }
  std::vector<std::string> labels;
  for (int k = 0; k < K; ++k) labels.push_back(arm5_label(arm5_branch::pose_slot_bits(k)));
  py::dict d;
  d["q"] = sol, d["status"] = status, d["within_limits"] = inside, d["position_residual"] = pr;
  d["orientation_residual"] = orr, d["labels"] = labels;
  return d;
}

#define CGAKIN_POLISH_ARGS                                                                                    \
  py::arg("max_iterations") = 10, py::arg("tol_rel") = 1e-12, py::arg("tol_rad") = 1e-12, py::arg("damping") = 1e-9, \
      py::arg("plane_tol") = 1e-7

template <class Fitted, class Cls>
void common(Cls& c) {
  c.def_static("from_urdf", [](const std::string& path, const std::string& tip, const std::string& base, double a, double o) {
         return Fitted::from_urdf_file(path, tip, base, fit_tol(a, o)); },
       py::arg("path"), py::arg("tip") = "", py::arg("base") = "", py::arg("max_angle") = 0.05, py::arg("max_offset_rel") = 0.05,
       "Fit the nominal model to the chain of a URDF file (ValueError if not of the family within the bounds).")
      .def_static("from_urdf_string", [](const std::string& xml, const std::string& tip, const std::string& base, double a,
                                         double o) { return Fitted::from_urdf_string(xml, tip, base, fit_tol(a, o)); },
       py::arg("xml"), py::arg("tip") = "", py::arg("base") = "", py::arg("max_angle") = 0.05, py::arg("max_offset_rel") = 0.05,
       "As from_urdf, from the URDF text.")
      .def_property_readonly("chain", [](const Fitted& f) { return std::make_shared<Chain>(f.chain()); },
                             "The exact chain.")
      .def_property_readonly("nominal", [](const Fitted& f) { return f.nominal(); },
                             "The fitted nominal model (a copy).")
      .def_property_readonly("report", [](const Fitted& f) { return report_dict(f.report()); },
                             "The fit's report: names, angle (rad), offset, max_angle, max_offset, size.")
      .def_property_readonly("max_angle", [](const Fitted& f) { return f.tolerance().max_angle; },
                             "The fit's angle bound (rad).")
      .def_property_readonly("max_offset_rel", [](const Fitted& f) { return f.tolerance().max_offset_rel; },
                             "The fit's offset bound, relative to the model's size.")
      .def(py::pickle([](const Fitted& f) {
             return py::make_tuple(std::make_shared<Chain>(f.chain()), f.tolerance().max_angle, f.tolerance().max_offset_rel); },
                      [](const py::tuple& t) {
                        if (t.size() != 3) throw std::invalid_argument("fitted model pickle state: expected 3 entries");
                        return Fitted(*t[0].cast<ChainPtr>(), fit_tol(t[1].cast<double>(), t[2].cast<double>()));
                      }));
}

}  // namespace

void wrap_ik_fitted(py::module_& m) {
  py::class_<FittedArm5> a(m, "FittedArm5Core", "Compiled core of cgakin.ik.FittedArm5 (use that class).");
  a.def(py::init([](const ChainPtr& chain, double ma, double mo) { return FittedArm5(*chain, fit_tol(ma, mo)); }),
        py::arg("chain"), py::arg("max_angle") = 0.05, py::arg("max_offset_rel") = 0.05)
      .def("fk", &fk_any<FittedArm5, 5>, py::arg("q"), "The exact chain's tip pose(s): (5,) -> (4,4), (N,5) -> (N,4,4).")
      .def("ik_pose", [](const FittedArm5& f, const py::object& To, int it, double tr, double ta, double d, double pt) {
        darray T = checked(To, "target pose");
        if (T.ndim() != 2 || T.shape(0) != 4 || T.shape(1) != 4)
          throw std::invalid_argument("target pose: expected shape (4,4), got " + shape_str(T));
        FittedArm5Result r;
        f.ik_pose(T.data(), r, options(it, tr, ta, d, pt));
        return result_tuple(r, arm5_label);
      }, py::arg("pose"), CGAKIN_POLISH_ARGS,
         "Polished branches of a pose (4,4): (reach, reason, q, labels, within_limits, status, position residual,\n"
         "orientation residual, iterations).")
      .def("ik_direction", [](const FittedArm5& f, const py::object& po, const py::object& lo, int it, double tr, double ta,
                              double d, double pt) {
        FittedArm5Result r;
        f.ik_direction(vec3(po, "target position"), vec3(lo, "direction"), r, options(it, tr, ta, d, pt));
        return result_tuple(r, arm5_label);
      }, py::arg("position"), py::arg("direction"), CGAKIN_POLISH_ARGS,
         "Polished branches of an oriented tool line (position (3,), direction (3,)); the tuple of ik_pose.")
      .def("ik_direction_plane", [](const FittedArm5& f, const py::object& po, const py::object& lo, const py::object& no,
                                    int it, double tr, double ta, double d, double pt) {
        FittedArm5Result r;
        f.ik_direction_plane(vec3(po, "target position"), vec3(lo, "direction"), plane_normal(no), r,
                             options(it, tr, ta, d, pt));
        return result_tuple(r, arm5_label);
      }, py::arg("position"), py::arg("direction"), py::arg("plane"), CGAKIN_POLISH_ARGS,
         "Polished branches of a tool line with a gripper plane (normal (3,) or [n, d] (4,)); the tuple of ik_pose.")
      .def("ik_plane", [](const FittedArm5& f, const py::object& po, const py::object& no, int it, double tr, double ta,
                          double d, double pt) {
        FittedArm5Result r;
        f.ik_position_plane(vec3(po, "target position"), plane_normal(no), r, options(it, tr, ta, d, pt));
        return result_tuple(r, arm5_label);
      }, py::arg("position"), py::arg("plane"), CGAKIN_POLISH_ARGS,
         "Polished branches of a position with a gripper plane (normal (3,) or [n, d] (4,)), eqs 96-101; the tuple of ik_pose.")
      .def("ik_position", [](const FittedArm5& f, const py::object& po, int it, double tr, double ta, double d, double pt) {
        FittedArm5Result r;
        f.ik_position(vec3(po, "target position"), r, options(it, tr, ta, d, pt));
        return result_tuple(r, arm5_label);
      }, py::arg("position"), CGAKIN_POLISH_ARGS,
         "Polished branches of a position alone (least squares, minimum-norm steps); the tuple of ik_pose.")
      .def("ik_batch", [](const FittedArm5& f, const py::object& To, int it, double tr, double ta, double d, double pt) {
        return arm_batch(f, To, options(it, tr, ta, d, pt));
      }, py::arg("poses"), CGAKIN_POLISH_ARGS,
         "Polished IK of N poses (N,4,4) in the 8 pose slots, GIL released: a dict of arrays.");
  common<FittedArm5>(a);

  py::class_<FittedPanTilt> h(m, "FittedPanTiltCore", "Compiled core of cgakin.ik.FittedPanTilt (use that class).");
  h.def(py::init([](const ChainPtr& chain, double ma, double mo) { return FittedPanTilt(*chain, fit_tol(ma, mo)); }),
        py::arg("chain"), py::arg("max_angle") = 0.05, py::arg("max_offset_rel") = 0.05)
      .def("fk", &fk_any<FittedPanTilt, 2>, py::arg("q"), "The exact chain's camera pose(s): (2,) -> (4,4), (N,2) -> (N,4,4).")
      .def("ik", [](const FittedPanTilt& f, const py::object& po, int it, double tr, double ta, double d, double pt) {
        FittedPanTiltResult r;
        f.ik(vec3(po, "target"), r, options(it, tr, ta, d, pt));
        return result_tuple(r, head_label);
      }, py::arg("target"), CGAKIN_POLISH_ARGS,
         "Both branches fixating target (3,), polished on the exact chain; the tuple of FittedArm5Core.ik_pose.");
  common<FittedPanTilt>(h);
  m.def("chain_in_nominal_frame", [](const ChainPtr& chain, const py::object& Bo) {
    darray B = checked(Bo, "base_pose");
    if (B.ndim() != 2 || B.shape(0) != 4 || B.shape(1) != 4)
      throw std::invalid_argument("base_pose: expected shape (4,4), got " + shape_str(B));
    return std::make_shared<Chain>(chain_in_nominal_frame(*chain, B.data()));
  }, py::arg("chain"), py::arg("base_pose"),
        "The chain re-expressed in the nominal frame: base_pose (4,4) rigid, the nominal frame's pose in the chain's base "
        "frame (x_chain = base_pose x_nominal).");
}
