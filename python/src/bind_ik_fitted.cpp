// Python bindings of the fitted models (cgakin/ik/fitted_arm.hpp): _core.FittedArm5Core and
// _core.FittedPanTiltCore, wrapped by cgakin.ik.FittedArm5 / FittedPanTilt.  Called from
// wrap_ik (bind_ik.cpp).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <stdexcept>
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

PolishOptions options(int max_iterations, double tol_rel, double tol_rad, double damping, double plane_tol,
                      bool extra_seeds) {
  PolishOptions o;
  o.max_iterations = max_iterations, o.tol_rel = tol_rel, o.tol_rad = tol_rad, o.damping = damping, o.plane_tol = plane_tol;
  o.extra_seeds = extra_seeds;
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

// The output arrays of a batch of N targets with K entries each, filled without allocation
// (GIL released): q (N,K,5) NaN where an entry is empty, status (N,K) -1 there (else the
// BranchStatus value), within_limits, position / orientation residuals, branch (N,K) label
// bits, count (N,) entries per target.
struct FittedBatch {
  py::ssize_t n;
  int K;
  py::array_t<double> q, pr, orr;
  py::array_t<int> status, count;
  py::array_t<bool> inside;
  py::array_t<unsigned> bits;
  double *qp, *pp, *op;
  int *sp, *cp;
  bool* ip;
  unsigned* bp;
  FittedBatch(py::ssize_t n_, int K_)
      : n(n_), K(K_), q({n_, py::ssize_t(K_), py::ssize_t(5)}), pr({n_, py::ssize_t(K_)}), orr({n_, py::ssize_t(K_)}),
        status({n_, py::ssize_t(K_)}), count(n_), inside({n_, py::ssize_t(K_)}), bits({n_, py::ssize_t(K_)}),
        qp(q.mutable_data()), pp(pr.mutable_data()), op(orr.mutable_data()), sp(status.mutable_data()),
        cp(count.mutable_data()), ip(inside.mutable_data()), bp(bits.mutable_data()) {}
  void clear(py::ssize_t i) noexcept {
    cp[i] = 0;
    for (int k = 0; k < K; ++k) {
      const py::ssize_t e = K * i + k;
      sp[e] = -1, ip[e] = false, pp[e] = op[e] = NAN, bp[e] = 0;
      for (int j = 0; j < 5; ++j) qp[e * 5 + j] = NAN;
    }
  }
  // Entry m of r into entry k of target i.
  void put(py::ssize_t i, int k, const FittedArm5Result& r, int m) noexcept {
    const py::ssize_t e = K * i + k;
    sp[e] = static_cast<int>(r.status[m]), ip[e] = r.within_limits[m], bp[e] = r.branch[m];
    pp[e] = r.position_residual[m], op[e] = r.orientation_residual[m];
    for (int j = 0; j < 5; ++j) qp[e * 5 + j] = r.q[m][j];
    ++cp[i];
  }
  // The 8 pose slots (arm5_branch::pose_slot), keeping the first solution of a slot.
  void put_slots(py::ssize_t i, const FittedArm5Result& r) noexcept {
    for (int m = 0; m < r.count; ++m) {
      const int k = arm5_branch::pose_slot(r.branch[m]);
      if (sp[K * i + k] == static_cast<int>(BranchStatus::converged)) continue;
      if (sp[K * i + k] >= 0) --cp[i];
      put(i, k, r, m);
    }
  }
  py::dict dict() const {
    py::dict d;
    d["q"] = q, d["status"] = status, d["within_limits"] = inside, d["position_residual"] = pr;
    d["orientation_residual"] = orr, d["branch"] = bits, d["count"] = count;
    return d;
  }
};

// The labels of the 8 pose slots.
std::vector<std::string> slot_labels() {
  std::vector<std::string> labels;
  for (int k = 0; k < arm5_branch::pose_slots; ++k) labels.push_back(arm5_label(arm5_branch::pose_slot_bits(k)));
  return labels;
}

// Runs one call per target with the GIL released; a bad target's std::invalid_argument is
// re-raised naming its index (the unwinding re-acquires the GIL).
template <class Call>
void run_batch(py::ssize_t n, Call&& call) {
  py::gil_scoped_release release;
  py::ssize_t i = 0;
  try {
    for (; i < n; ++i) call(i);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("target " + std::to_string(i) + ": " + e.what());
  }
}

// IK of N poses (N,4,4), GIL released: the 8 pose slots (arm5_branch::pose_slot).
py::dict arm_batch(const FittedArm5& fit, const py::object& To, const PolishOptions& o) {
  darray T = checked(To, "target poses");
  if (T.ndim() != 3 || T.shape(1) != 4 || T.shape(2) != 4)
    throw std::invalid_argument("target poses: expected shape (N,4,4), got " + shape_str(T));
  FittedBatch B(T.shape(0), arm5_branch::pose_slots);
  const double* tp = T.data();
  FittedArm5Result r;
  run_batch(B.n, [&](py::ssize_t i) {
    fit.ik_pose(tp + 16 * i, r, o);
    B.clear(i);
    B.put_slots(i, r);
  });
  py::dict d = B.dict();
  d["labels"] = slot_labels();
  return d;
}

// The (N,3) positions of a batch.
darray positions_of(const py::object& po) {
  darray P = checked(po, "target positions");
  if (P.ndim() != 2 || P.shape(1) != 3)
    throw std::invalid_argument("target positions: expected shape (N,3), got " + shape_str(P));
  return P;
}

// IK of N positions (N,3) alone, GIL released: the 8 slots of the default wrist point's
// branches (shoulder, elbow, wrist sign: arm5_branch::pose_slot).
py::dict position_batch(const FittedArm5& fit, const py::object& po, const PolishOptions& o) {
  const darray P = positions_of(po);
  FittedBatch B(P.shape(0), arm5_branch::pose_slots);
  const double* pp = P.data();
  FittedArm5Result r;
  run_batch(B.n, [&](py::ssize_t i) {
    fit.ik_position(Eigen::Vector3d(pp[3 * i], pp[3 * i + 1], pp[3 * i + 2]), r, o);
    B.clear(i);
    B.put_slots(i, r);
  });
  py::dict d = B.dict();
  d["labels"] = slot_labels();
  return d;
}

// IK of N positions (N,3) with gripper planes (N,3) normals or (N,4) [n, d], GIL released:
// every entry of the single call in its order (up to FittedArm5Result::max_solutions).
py::dict plane_batch(const FittedArm5& fit, const py::object& po, const py::object& no, const PolishOptions& o) {
  const darray P = positions_of(po);
  darray N = checked(no, "planes");
  if (N.ndim() != 2 || N.shape(0) != P.shape(0) || (N.shape(1) != 3 && N.shape(1) != 4))
    throw std::invalid_argument("planes: expected shape (N,3) normals or (N,4) [n, d] with N = " +
                                std::to_string(P.shape(0)) + " (the positions'), got " + shape_str(N));
  FittedBatch B(P.shape(0), FittedArm5Result::max_solutions);
  const double *pp = P.data(), *np_ = N.data();
  const py::ssize_t w = N.shape(1);
  FittedArm5Result r;
  run_batch(B.n, [&](py::ssize_t i) {
    fit.ik_position_plane(Eigen::Vector3d(pp[3 * i], pp[3 * i + 1], pp[3 * i + 2]),
                          Eigen::Vector3d(np_[w * i], np_[w * i + 1], np_[w * i + 2]), r, o);
    B.clear(i);
    for (int m = 0; m < r.count; ++m) B.put(i, m, r, m);
  });
  return B.dict();
}

#define CGAKIN_POLISH_ARGS                                                                                    \
  py::arg("max_iterations") = 10, py::arg("tol_rel") = 1e-12, py::arg("tol_rad") = 1e-12, py::arg("damping") = 1e-9, \
      py::arg("plane_tol") = 1e-7, py::arg("extra_seeds") = true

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
      .def("ik_pose", [](const FittedArm5& f, const py::object& To, int it, double tr, double ta, double d, double pt, bool ex) {
        darray T = checked(To, "target pose");
        if (T.ndim() != 2 || T.shape(0) != 4 || T.shape(1) != 4)
          throw std::invalid_argument("target pose: expected shape (4,4), got " + shape_str(T));
        FittedArm5Result r;
        f.ik_pose(T.data(), r, options(it, tr, ta, d, pt, ex));
        return result_tuple(r, arm5_label);
      }, py::arg("pose"), CGAKIN_POLISH_ARGS,
         "Polished branches of a pose (4,4): (reach, reason, q, labels, within_limits, status, position residual,\n"
         "orientation residual, iterations).")
      .def("ik_direction", [](const FittedArm5& f, const py::object& po, const py::object& lo, int it, double tr, double ta,
                              double d, double pt, bool ex) {
        FittedArm5Result r;
        f.ik_direction(vec3(po, "target position"), vec3(lo, "direction"), r, options(it, tr, ta, d, pt, ex));
        return result_tuple(r, arm5_label);
      }, py::arg("position"), py::arg("direction"), CGAKIN_POLISH_ARGS,
         "Polished branches of an oriented tool line (position (3,), direction (3,)); the tuple of ik_pose.")
      .def("ik_direction_plane", [](const FittedArm5& f, const py::object& po, const py::object& lo, const py::object& no,
                                    int it, double tr, double ta, double d, double pt, bool ex) {
        FittedArm5Result r;
        f.ik_direction_plane(vec3(po, "target position"), vec3(lo, "direction"), plane_normal(no), r,
                             options(it, tr, ta, d, pt, ex));
        return result_tuple(r, arm5_label);
      }, py::arg("position"), py::arg("direction"), py::arg("plane"), CGAKIN_POLISH_ARGS,
         "Polished branches of a tool line with a gripper plane (normal (3,) or [n, d] (4,)); the tuple of ik_pose.")
      .def("ik_plane", [](const FittedArm5& f, const py::object& po, const py::object& no, int it, double tr, double ta,
                          double d, double pt, bool ex) {
        FittedArm5Result r;
        f.ik_position_plane(vec3(po, "target position"), plane_normal(no), r, options(it, tr, ta, d, pt, ex));
        return result_tuple(r, arm5_label);
      }, py::arg("position"), py::arg("plane"), CGAKIN_POLISH_ARGS,
         "Polished branches of a position with a gripper plane (normal (3,) or [n, d] (4,)), eqs 96-101; the tuple of ik_pose.")
      .def("ik_position", [](const FittedArm5& f, const py::object& po, int it, double tr, double ta, double d, double pt, bool ex) {
        FittedArm5Result r;
        f.ik_position(vec3(po, "target position"), r, options(it, tr, ta, d, pt, ex));
        return result_tuple(r, arm5_label);
      }, py::arg("position"), CGAKIN_POLISH_ARGS,
         "Polished branches of a position alone (least squares, minimum-norm steps); the tuple of ik_pose.")
      .def("ik_batch", [](const FittedArm5& f, const py::object& To, int it, double tr, double ta, double d, double pt, bool ex) {
        return arm_batch(f, To, options(it, tr, ta, d, pt, ex));
      }, py::arg("poses"), CGAKIN_POLISH_ARGS,
         "Polished IK of N poses (N,4,4) in the 8 pose slots, GIL released: a dict of arrays.")
      .def("ik_position_batch", [](const FittedArm5& f, const py::object& Po, int it, double tr, double ta, double d,
                                   double pt, bool ex) { return position_batch(f, Po, options(it, tr, ta, d, pt, ex)); },
           py::arg("positions"), CGAKIN_POLISH_ARGS,
           "Polished IK of N positions (N,3) alone in the 8 slots of ik_batch, GIL released: a dict of arrays.")
      .def("ik_plane_batch", [](const FittedArm5& f, const py::object& Po, const py::object& No, int it, double tr,
                                double ta, double d, double pt, bool ex) { return plane_batch(f, Po, No, options(it, tr, ta, d, pt, ex)); },
           py::arg("positions"), py::arg("planes"), CGAKIN_POLISH_ARGS,
           "Polished IK of N positions (N,3) with gripper planes (N,3) or (N,4), GIL released: every entry of ik_plane\n"
           "in order (at most 32 per target), a dict of arrays.");
  common<FittedArm5>(a);

  py::class_<FittedPanTilt> h(m, "FittedPanTiltCore", "Compiled core of cgakin.ik.FittedPanTilt (use that class).");
  h.def(py::init([](const ChainPtr& chain, double ma, double mo) { return FittedPanTilt(*chain, fit_tol(ma, mo)); }),
        py::arg("chain"), py::arg("max_angle") = 0.05, py::arg("max_offset_rel") = 0.05)
      .def("fk", &fk_any<FittedPanTilt, 2>, py::arg("q"), "The exact chain's camera pose(s): (2,) -> (4,4), (N,2) -> (N,4,4).")
      .def("ik", [](const FittedPanTilt& f, const py::object& po, int it, double tr, double ta, double d, double pt, bool ex) {
        FittedPanTiltResult r;
        f.ik(vec3(po, "target"), r, options(it, tr, ta, d, pt, ex));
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
  m.def("arm5_base_pose", [](const ChainPtr& chain) {
    py::array_t<double> B({4, 4});
    arm5_base_pose(*chain, B.mutable_data());
    return B;
  }, py::arg("chain"),
        "The nominal Arm5 frame (4,4) derived from the chain's first two axes (base_pose='auto'): y along joint 1's "
        "axis, z = -joint 2's axis made orthogonal to y, the origin at the foot of their common perpendicular on "
        "joint 1's axis (fitted h ~ 0, d0 = r0).");
  m.def("pan_tilt_base_pose", [](const ChainPtr& chain) {
    py::array_t<double> B({4, 4});
    pan_tilt_base_pose(*chain, B.mutable_data());
    return B;
  }, py::arg("chain"),
        "The nominal PanTilt frame (4,4) derived from the chain's two axes (base_pose='auto'): y along the pan axis, "
        "x = the tilt axis made orthogonal to y, the origin at the tilt centre (fitted h ~ 0).");
}
