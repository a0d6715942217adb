// Python bindings of the control layer (sections 7 and 9): the compiled cores of
// cgakin.control (the user-facing classes and result objects live in
// python/cgakin/control.py).  Everything here lives in cgakin._core.control.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bind.hpp"
#include "image_view.hpp"
#include "cgakin/control/fixation_loop.hpp"
#include "cgakin/control/ibvs.hpp"
#include "cgakin/control/pan_tilt_controller.hpp"
#include "cgakin/control/stereo_head.hpp"
#include "cgakin/control/visual_jacobian.hpp"
#include "cgakin/control/wedge.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "numpy_util.hpp"

namespace py = pybind11;
using namespace cgakin;
using namespace cgakin::py_util;

namespace {


/// q of the head: (2,) = (pan, tilt) or (3,) = (pan, tilt, depth) (the depth is not used).
darray head_q(const py::handle& obj) {
  darray a = to_darray(obj, "q");
  if (a.ndim() != 1 || (a.shape(0) != 2 && a.shape(0) != 3))
    throw std::invalid_argument("q: expected shape (2,) (pan, tilt) or (3,) (pan, tilt, depth), got " + shape_str(a));
  check_finite(a, "q");
  return a;
}

Eigen::Vector3d vec3(const py::handle& obj, const char* what) {
  darray a = vec(obj, 3, what);
  return {a.at(0), a.at(1), a.at(2)};
}

py::array_t<double> rowmajor(const double* p, py::ssize_t r, py::ssize_t c) {
  py::array_t<double> a({r, c});
  std::copy(p, p + r * c, a.mutable_data());
  return a;
}

py::array_t<double> v3(const Eigen::Vector3d& v) {
  py::array_t<double> a(3);
  std::copy(v.data(), v.data() + 3, a.mutable_data());
  return a;
}

/// (rates, error, status, fixation, depth, singularity, damping, saturated, limited, dof, off_axis)
py::tuple control_tuple(const ControlResult& r) {
  py::array_t<double> rates(r.dof);
  for (int i = 0; i < r.dof; ++i) rates.mutable_at(i) = r.rates[i];
  return py::make_tuple(rates, v3(r.error), to_string(r.status), v3(r.fixation), r.depth, r.singularity, r.damping,
                        r.saturated, r.limited, r.dof, r.off_axis);
}

std::vector<LineBivector> lines_of(const std::vector<Multivector>& lines) {
  std::vector<LineBivector> out;
  for (const auto& L : lines) out.push_back(LineBivector::from_bivector(Bivector::from_multivector(L)));
  return out;
}

/// 2 x n (Camera) or 4 x n (StereoRig, rows left then right) from the kernel.
template <class F>
py::array_t<double> per_camera(const py::object& camera, std::size_t n, F&& f) {
  if (py::isinstance<StereoRig>(camera)) {
    const StereoRig& rig = camera.cast<const StereoRig&>();
    std::vector<double> J(4 * n);
    f(rig.left(), J.data());
    f(rig.right(), J.data() + 2 * n);
    return rowmajor(J.data(), 4, static_cast<py::ssize_t>(n));
  }
  if (!py::isinstance<Camera>(camera)) throw std::invalid_argument("camera: expected a Camera or a StereoRig");
  std::vector<double> J(2 * n);
  f(camera.cast<const Camera&>(), J.data());
  return rowmajor(J.data(), 2, static_cast<py::ssize_t>(n));
}

void wrap_head(py::module_& m) {
  py::class_<StereoHead>(m, "StereoHeadCore", "Compiled core of cgakin.control.StereoHead (use that class).")
      .def(py::init<PanTilt, double, const Camera&>(), py::arg("pan_tilt"), py::arg("baseline"), py::arg("camera"))
      .def_property_readonly("baseline", &StereoHead::baseline, "Distance between the two optical centres (length).")
      .def_property_readonly("camera", &StereoHead::camera, "The intrinsic Camera of both eyes (identity pose).")
      .def_property_readonly("size", &StereoHead::size, "|h| + d2 of the PanTilt: the scale of the controllers' defaults.")
      .def_property_readonly("home_center", [](const StereoHead& h) { return v3(h.home_center()); },
                             "(3,) the cameras' centre p2 at q = 0, world.")
      .def_property_readonly("chain", [](const StereoHead& h) { return std::make_shared<Chain>(h.chain()); },
                             "The (pan, tilt) Chain; its tip is the head camera frame (x right, y down, z optical axis).")
      .def_property_readonly("fixation_chain", [](const StereoHead& h) { return std::make_shared<Chain>(h.fixation_chain()); },
                             "The (pan, tilt, depth) Chain of section 9.1 (eq 125-128); its tip's origin is x'_p.")
      .def("rig", [](const StereoHead& h, const py::object& q) { return h.rig(head_q(q).data()); }, py::arg("q"),
           "The StereoRig of the two cameras at q (2,) = (pan, tilt) or (3,) (depth unused). ValueError for bad q.")
      .def("head_frame", [](const StereoHead& h, const py::object& q) {
            Eigen::Matrix3d R;
            Eigen::Vector3d o;
            h.head_frame(head_q(q).data(), R, o);
            return py::make_tuple(R, v3(o));
          }, py::arg("q"),
          "(R_wc (3,3), origin (3,)) of the head camera frame at q (2,) or (3,): columns x right, y down, z the "
          "optical axis in world axes; origin the cameras' centre.")
      .def("fixation_point", [](const StereoHead& h, const py::object& q, double d) {
            return v3(h.fixation_point(vec(q, 2, "q").data(), d));
          }, py::arg("q"), py::arg("depth"),
          "x'_p (3,): the point at depth on the optical axis at q (2,) = (pan, tilt) (eq 128).")
      .def("visual_jacobian", [](const StereoHead& h, const py::object& q, const py::object& x) {
            return Eigen::Matrix<double, 4, 2, Eigen::RowMajor>(h.visual_jacobian(head_q(q).data(), vec3(x, "point")));
          }, py::arg("q"), py::arg("point"),
          "(4,2) eye-in-hand visual Jacobian (eq 113) of the fixed world point (3,): rows u_l, v_l, u_r, v_r (px), "
          "columns pan, tilt (per rad). ValueError for bad input or a point in a focal plane.")
      .def("fixation_jacobian", [](const StereoHead& h, const py::object& q) {
            Eigen::Vector3d xp;
            Eigen::Matrix3d J;
            h.fixation_jacobian(vec(q, 3, "q").data(), xp, J);
            return py::make_tuple(v3(xp), J);
          }, py::arg("q"),
          "(x'_p (3,), J (3,3)) at q (3,) = (pan, tilt, depth): the columns j_i = x'_p . L'_i of eq 129 (134-136).");
}

void wrap_pan_tilt_controller(py::module_& m) {
  py::class_<PanTiltController>(m, "PanTiltControllerCore", "Compiled core of cgakin.control.PanTiltController.")
      .def(py::init([](const StereoHead& head, double gain, const py::object& max_rate, double damping,
                       double threshold, double min_depth, double max_depth, double turn_angle) {
             PanTiltControllerOptions o;
             o.gain = gain;
             darray r = to_darray(max_rate, "max_rate");
             for (int i = 0; i < 3; ++i) o.max_rate[i] = r.at(i);
             o.damping = damping;
             o.singular_threshold = threshold;
             o.min_depth = min_depth;
             o.max_depth = max_depth;
             o.turn_angle = turn_angle;
             return PanTiltController(head, o);
           }),
           py::arg("head"), py::arg("gain"), py::arg("max_rate"), py::arg("damping"), py::arg("singular_threshold"),
           py::arg("min_depth"), py::arg("max_depth"), py::arg("turn_angle") = PanTiltControllerOptions{}.turn_angle)
      .def_property_readonly("head", &PanTiltController::head, "The StereoHeadCore the controller steers.")
      .def_property_readonly("options", [](const PanTiltController& c) {
        const auto& o = c.options();
        return py::dict(py::arg("gain") = o.gain, py::arg("max_rate") = o.max_rate, py::arg("damping") = o.damping,
                        py::arg("singular_threshold") = o.singular_threshold, py::arg("min_depth") = o.min_depth,
                        py::arg("max_depth") = o.max_depth, py::arg("turn_angle") = o.turn_angle);
      }, "dict of gain, max_rate (3), damping, singular_threshold, min_depth, max_depth, turn_angle with the defaults "
         "resolved.")
      .def("step", [](const PanTiltController& c, const py::object& qo, const py::object& target, double dt,
                      const py::object& velocity) {
            darray q = to_darray(qo, "q");
            if (q.ndim() != 1 || (q.shape(0) != 3 && q.shape(0) != 2))
              throw std::invalid_argument("q: expected shape (3,) (pan, tilt, depth) or (2,) (pan, tilt), got " +
                                          shape_str(q));
            check_finite(q, "q");
            Eigen::Vector3d t, v;
            const bool has = !target.is_none(), has_v = !velocity.is_none();
            if (has) t = vec3(target, "target");
            if (has_v) v = vec3(velocity, "target_velocity");
            const Eigen::Vector3d* pv = has_v ? &v : nullptr;
            const ControlResult r = q.shape(0) == 3 ? c.step(q.data(), has ? &t : nullptr, dt, pv)
                                                    : c.step2(q.data(), has ? &t : nullptr, dt, pv);
            return control_tuple(r);
          }, py::arg("q"), py::arg("target"), py::arg("dt"), py::arg("target_velocity") = py::none(),
          "One step at q (3,) (3-DOF law) or (2,) (2-DOF law) towards target (3,) or None, with the target's "
          "velocity (3,) fed forward (V = xdot_t - k e) or None: the tuple (rates, error, status, fixation, depth, "
          "singularity, damping, saturated, limited, dof, off_axis). ValueError for bad q, target, dt, "
          "target_velocity.");
}

void wrap_ibvs_and_loop(py::module_& m) {
  py::class_<IbvsController>(m, "IbvsControllerCore", "Compiled core of cgakin.control.IbvsController.")
      .def(py::init([](const StereoHead& head, double gain, const py::object& max_rate, double damping, double threshold) {
             IbvsOptions o;
             o.gain = gain;
             darray r = to_darray(max_rate, "max_rate");
             for (int i = 0; i < 2; ++i) o.max_rate[i] = r.at(i);
             o.damping = damping;
             o.singular_threshold = threshold;
             return IbvsController(head, o);
           }),
           py::arg("head"), py::arg("gain"), py::arg("max_rate"), py::arg("damping"), py::arg("singular_threshold"))
      .def_property_readonly("head", &IbvsController::head, "The StereoHeadCore the controller steers.")
      .def_property_readonly("options", [](const IbvsController& c) {
        const auto& o = c.options();
        return py::dict(py::arg("gain") = o.gain, py::arg("max_rate") = o.max_rate, py::arg("damping") = o.damping,
                        py::arg("singular_threshold") = o.singular_threshold);
      }, "dict of gain, max_rate (2), damping (px/rad), singular_threshold (px/rad) with the defaults resolved.")
      .def("feature_jacobian", [](const IbvsController& c, const py::object& q, int camera, const py::object& uv,
                                  double Z) {
            if (camera != 0 && camera != 1) throw std::invalid_argument("camera: expected 0 (left) or 1 (right)");
            // as step(): a NaN depth gave a NaN Jacobian, a negative one a point behind the camera
            if (!(std::isfinite(Z) && Z > 0))
              throw std::invalid_argument("depth: expected a finite depth > 0, got " + std::to_string(Z));
            double LJ[4];
            c.feature_jacobian(vec(q, 2, "q").data(), camera, vec(uv, 2, "uv").data(), Z, LJ);
            return rowmajor(LJ, 2, 2);
          }, py::arg("q"), py::arg("camera"), py::arg("uv"), py::arg("depth"),
          "L J (2,2) of one camera (0 left, 1 right) at q (2,), pixel uv (2,) and depth Z: rows u, v (px), columns "
          "pan, tilt (per rad).")
      .def("step", [](const IbvsController& c, const py::object& q, const py::object& uvl, const py::object& uvr,
                      const py::object& uvdl, const py::object& uvdr, const py::object& depth, double dt) {
            darray qa = vec(q, 2, "q");
            darray d = vec(depth, 2, "depth");
            darray l, r, dl, dr;
            if (!uvl.is_none()) l = vec(uvl, 2, "uv_left");
            if (!uvr.is_none()) r = vec(uvr, 2, "uv_right");
            if (!uvdl.is_none()) dl = vec(uvdl, 2, "uv_desired_left");
            if (!uvdr.is_none()) dr = vec(uvdr, 2, "uv_desired_right");
            const IbvsResult res = c.step(qa.data(), uvl.is_none() ? nullptr : l.data(),
                                          uvr.is_none() ? nullptr : r.data(), uvdl.is_none() ? nullptr : dl.data(),
                                          uvdr.is_none() ? nullptr : dr.data(), d.data(), dt);
            py::array_t<double> rates(2), err(4);
            rates.mutable_at(0) = res.rates[0], rates.mutable_at(1) = res.rates[1];
            for (int i = 0; i < 4; ++i) err.mutable_at(i) = res.error[i];
            return py::make_tuple(rates, err, to_string(res.status), res.cameras, res.singularity, res.damping,
                                  res.saturated, res.limited);
          }, py::arg("q"), py::arg("uv_left"), py::arg("uv_right"), py::arg("uv_desired_left"),
          py::arg("uv_desired_right"), py::arg("depth"), py::arg("dt"),
          "One IBVS step at q (2,); pixels (2,) or None: (rates (2,), error (4,) px, status, cameras, singularity, "
          "damping, saturated, limited). ValueError for non-finite input, depth <= 0 or dt <= 0.")
      .def("desired_features", [](const IbvsController& c, double depth) {
            if (!std::isfinite(depth) || !(depth > 0)) throw std::invalid_argument("depth: expected a finite depth > 0");
            py::array_t<double> l(2), r(2);
            c.desired_features(depth, l.mutable_data(), r.mutable_data());
            return py::make_tuple(l, r);
          }, py::arg("depth"),
          "(uv_left (2,), uv_right (2,)): the distortion-free pixels of the fixation point at depth, "
          "(cx +- fx b / (2 depth), cy). ValueError unless depth is finite and > 0.");

  py::class_<FixationLoop>(m, "FixationLoopCore", "Compiled core of cgakin.control.FixationLoop.")
      .def(py::init([](const PanTiltController& c, int n, double threshold, double min_mass, bool reset_on_motion,
                       const std::string& background, double level, const Acquisition& acquisition) {
             if (background != "mean" && background != "level")
               throw std::invalid_argument("background: expected 'mean' or 'level', got '" + background + "'");
             FixationLoopOptions o{n, threshold, min_mass, reset_on_motion};
             o.background = background == "level" ? CentroidBackground::level : CentroidBackground::running_mean;
             o.level = level;
             o.acquisition = acquisition.options();
             return FixationLoop(c, o);
           }),
           py::arg("controller"), py::arg("n"), py::arg("threshold"), py::arg("min_mass"), py::arg("reset_on_motion"),
           py::arg("background"), py::arg("level"), py::arg("acquisition"))
      .def("reset", &FixationLoop::reset, "Forget both trackers' background (the next frames rebuild it).")
      .def("iterate", [](FixationLoop& loop, const py::array& left, const py::array& right, const py::object& q,
                         double dt) {
            const cv::Mat l = image_view(left, "left"), r = image_view(right, "right");
            darray qa = vec(q, 3, "q");
            FixationStep s;
            {
              py::gil_scoped_release release;
              s = loop.iterate(l, r, qa.data(), dt);
            }
            py::dict track(py::arg("found") = s.found, py::arg("target") = v3(s.target), py::arg("gap") = s.gap,
                           py::arg("uv_left") = py::make_tuple(s.left.u, s.left.v),
                           py::arg("uv_right") = py::make_tuple(s.right.u, s.right.v),
                           py::arg("found_left") = s.left.found, py::arg("found_right") = s.right.found,
                           py::arg("triangulation") = static_cast<int>(s.triangulation), py::arg("reset") = s.reset,
                           py::arg("phase") = to_string(s.phase));
            return py::make_tuple(control_tuple(s.control), track);
          }, py::arg("left"), py::arg("right"), py::arg("q"), py::arg("dt"),
          "Track both uint8 frames, triangulate at q (3,) = (pan, tilt, depth), take one controller step over dt: "
          "(step tuple as PanTiltControllerCore.step, track dict). GIL released. ValueError for bad frames, q, dt.");
}

void wrap_visual_jacobian(py::module_& m) {
  m.def("camera_lines", [](const Camera& c) { auto L = camera_lines(c); return py::make_tuple(L[0], L[1]); },
        py::arg("camera"), "(L_x, L_y) = (pi1 ^ pi3, pi2 ^ pi3) (eqs 109-110).");
  m.def("image_velocity", [](const Camera& c, const Multivector& X, const Multivector& Xd) {
        // X must be a conformal point (a vector): a mixed-grade X was answered silently
        if (X.grades() != 0b10u)
          throw std::invalid_argument("image_velocity: X: expected a conformal point (a vector), got grades mask " +
                                      std::to_string(X.grades()));
        const Eigen::Vector2d s = image_velocity(c, X, Xd);
        py::array_t<double> a(2);
        a.mutable_at(0) = s[0], a.mutable_at(1) = s[1];
        return a;
      }, py::arg("camera"), py::arg("X"), py::arg("Xdot"),
      "Image velocity (2,) in pixels per unit time of the conformal point X moving with the conformal velocity "
      "Xdot past the fixed, distortion-free camera (eqs 106-111, sign of 107). ValueError in the focal plane.");
  m.def("visual_jacobian_chain", [](const py::object& camera, const Chain& chain, const py::object& q,
                                    const py::object& point, const std::string& which) {
        const VisualCase vc = visual_case_from_string(which);
        darray qa = vec(q, static_cast<py::ssize_t>(chain.dof()), "q");
        const Eigen::Vector3d x = vec3(point, "point");
        ChainData data(chain);
        return per_camera(camera, chain.dof(), [&](const Camera& c, double* J) {
          visual_jacobian(c, chain, data, qa.data(), chain.dof(), x, vc, J);
        });
      }, py::arg("camera"), py::arg("chain"), py::arg("q"), py::arg("point"), py::arg("case"),
      "Kernel of cgakin.control.visual_jacobian with a chain at q (dof,): (2,dof) for a Camera, (4,dof) for a "
      "StereoRig; case 'eye_in_hand' or 'eye_to_hand'. ValueError for bad input or the focal plane.");
  m.def("visual_jacobian_lines", [](const py::object& camera, const std::vector<Multivector>& lines,
                                    const py::object& point, const std::string& which, bool reference) {
        const VisualCase vc = visual_case_from_string(which);
        const Eigen::Vector3d x = vec3(point, "point");
        const std::vector<LineBivector> L = lines_of(lines);
        return per_camera(camera, L.size(), [&](const Camera& c, double* J) {
          if (reference)
            visual_jacobian_reference(c, lines, x, vc, J);
          else
            visual_jacobian(c, L.data(), L.size(), x, vc, J);
        });
      }, py::arg("camera"), py::arg("lines"), py::arg("point"), py::arg("case"), py::arg("reference") = false,
      "Kernel of cgakin.control.visual_jacobian with the moved joint lines L'_j (Multivectors): (2,n) or (4,n); "
      "reference=True evaluates eq 113 with the Multivector products instead of the fast kernel.");
  m.def("point_interaction_matrix", [](double x, double y, double Z) {
        if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(Z) || Z == 0)
          throw std::invalid_argument("point_interaction_matrix: expected finite x, y and a finite non-zero Z");
        double L[12];
        point_interaction_matrix(x, y, Z, L);
        return rowmajor(L, 2, 6);
      }, py::arg("x"), py::arg("y"), py::arg("Z"),
      "ViSP's vpFeaturePoint interaction matrix (2,6) at normalized coordinates (x, y) and depth Z: columns "
      "(v_x, v_y, v_z, w_x, w_y, w_z) of the camera twist in the camera frame. ValueError for non-finite input or Z = 0.");
}

Eigen::Vector3d column(const darray& a, int j) { return {a.at(0, j), a.at(1, j), a.at(2, j)}; }

void wrap_solves(py::module_& m) {
  m.def("wedge_solve3", [](const py::object& J, const py::object& V) {
        darray a = checked(J, "J");
        if (a.ndim() != 2 || a.shape(0) != 3 || a.shape(1) != 3)
          throw std::invalid_argument("J: expected shape (3,3), got " + shape_str(a));
        const Eigen::Vector3d j1 = column(a, 0), j2 = column(a, 1), j3 = column(a, 2);
        const double det = wedge(j1, j2, j3);
        if (det == 0.0) throw std::invalid_argument("wedge_solve3: j1 ^ j2 ^ j3 = 0 (singular J)");
        return v3(cramer_solve(j1, j2, j3, vec3(V, "V"), det));
      }, py::arg("J"), py::arg("V"), "U = J^-1 V by Cramer's rule in wedges (eq 137).");
  m.def("wedge_pinv2", [](const py::object& J) {
        darray a = checked(J, "J");
        if (a.ndim() != 2 || a.shape(0) != 3 || a.shape(1) != 2)
          throw std::invalid_argument("J: expected shape (3,2), got " + shape_str(a));
        const Eigen::Vector3d j1 = column(a, 0), j2 = column(a, 1);
        if (wedge(j1, j2).norm2() == 0.0) throw std::invalid_argument("wedge_pinv2: j1 ^ j2 = 0");
        Eigen::Vector3d r1, r2;
        pinv2_rows(j1, j2, r1, r2);
        Eigen::Matrix<double, 2, 3, Eigen::RowMajor> P;
        P.row(0) = r1.transpose();
        P.row(1) = r2.transpose();
        return P;
      }, py::arg("J"), "J^+ (2,3) of J = (j1 j2) in wedges (eqs 145-147, (147) corrected).");
  m.def("wedge_pinv2_apply", [](const py::object& J, const py::object& V) {
        darray a = checked(J, "J");
        if (a.ndim() != 2 || a.shape(0) != 3 || a.shape(1) != 2)
          throw std::invalid_argument("J: expected shape (3,2), got " + shape_str(a));
        const Eigen::Vector3d j1 = column(a, 0), j2 = column(a, 1);
        if (wedge(j1, j2).norm2() == 0.0) throw std::invalid_argument("wedge_pinv2_apply: j1 ^ j2 = 0");
        const Eigen::Vector2d u = pinv2_apply(j1, j2, vec3(V, "V"));
        py::array_t<double> out(2);
        out.mutable_at(0) = u[0], out.mutable_at(1) = u[1];
        return out;
      }, py::arg("J"), py::arg("V"), "U = (j1 ^ j2)^-1 . (V ^ j2, j1 ^ V) (eq 148).");
  m.def("damped_solve", [](const py::object& J, const py::object& V, double lambda_max, double h0) {
        if (!std::isfinite(lambda_max) || lambda_max < 0 || !std::isfinite(h0) || h0 < 0)
          throw std::invalid_argument("damped_solve: damping and singular_threshold must be finite and >= 0, got " +
                                      std::to_string(lambda_max) + " and " + std::to_string(h0));
        darray a = checked(J, "J");
        const Eigen::Vector3d Vv = vec3(V, "V");
        if (a.ndim() != 2 || a.shape(0) != 3 || (a.shape(1) != 3 && a.shape(1) != 2))
          throw std::invalid_argument("J: expected shape (3,3) or (3,2), got " + shape_str(a));
        const Eigen::Vector3d j1 = column(a, 0), j2 = column(a, 1);
        double h, lambda;
        if (a.shape(1) == 3) {
          const Eigen::Vector3d j3 = column(a, 2);
          const Eigen::Vector3d U = damped_solve3(j1, j2, j3, Vv, lambda_max, h0, h, lambda);
          return py::tuple(py::make_tuple(v3(U), h, lambda));
        }
        const Eigen::Vector2d U = damped_solve2(j1, j2, Vv, lambda_max, h0, h, lambda);
        py::array_t<double> out(2);
        out.mutable_at(0) = U[0], out.mutable_at(1) = U[1];
        return py::tuple(py::make_tuple(out, h, lambda));
      }, py::arg("J"), py::arg("V"), py::arg("damping"), py::arg("singular_threshold"),
      "(U, h, lambda) of the controller's damped solve.");
}

}  // namespace

void wrap_control(py::module_& parent) {
  py::module_ m = parent.def_submodule("control", "Visual control: the visual Jacobian, the pan-tilt controller, IBVS.");
  wrap_head(m);
  wrap_pan_tilt_controller(m);
  wrap_acquisition(m);
  wrap_ibvs_and_loop(m);
  wrap_visual_jacobian(m);
  wrap_solves(m);
  wrap_visual_servo(m);
}
