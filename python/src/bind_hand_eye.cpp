// Python bindings of hand-eye calibration (cgakin._core.vision: hand_eye, robot_world_hand_eye,
// board_poses, HandEyeResult; re-exported by cgakin.vision).
#include <cmath>
#include <string>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <opencv2/calib3d.hpp>

#include "bind.hpp"
#include "cgakin/vision/camera.hpp"
#include "cgakin/vision/hand_eye.hpp"
#include "numpy_util.hpp"

namespace py = pybind11;
using namespace cgakin;
using namespace cgakin::py_util;

namespace {

// (N,4,4) poses, finite; the rigidity is checked by the C++ solver (naming robot[i], camera[i]).
std::vector<Eigen::Matrix4d> poses(const py::handle& obj, const char* what) {
  darray a = to_darray(obj, what);
  if (a.ndim() != 3 || a.shape(1) != 4 || a.shape(2) != 4)
    throw std::invalid_argument(std::string(what) + ": expected shape (N,4,4), got " + shape_str(a));
  check_finite(a, what);
  std::vector<Eigen::Matrix4d> T(static_cast<std::size_t>(a.shape(0)));
  const double* p = a.data();
  for (auto& M : T)
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) M(r, c) = *p++;
  return T;
}

py::array_t<double> pose_array(const Eigen::Matrix4d& T) {
  py::array_t<double> a({4, 4});
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a.mutable_at(r, c) = T(r, c);
  return a;
}

HandEyeSetup setup_of(const std::string& s) {
  if (s == "eye_in_hand") return HandEyeSetup::eye_in_hand;
  if (s == "eye_to_hand") return HandEyeSetup::eye_to_hand;
  throw std::invalid_argument("setup: expected 'eye_in_hand' or 'eye_to_hand', got '" + s + "'");
}

// Corners as a sequence of (M,2) arrays (or one (N,M,2) array).
std::vector<std::vector<cv::Point2d>> corner_sets(const py::handle& obj) {
  if (py::isinstance<py::str>(obj) || (!py::isinstance<py::sequence>(obj) && !py::isinstance<py::array>(obj)))
    throw std::invalid_argument("corners: expected a sequence of (M,2) pixel arrays");
  std::vector<std::vector<cv::Point2d>> out;
  for (const py::handle item : obj) {
    const std::string what = "corners[" + std::to_string(out.size()) + "]";
    darray a = to_darray(item, what.c_str());
    if (a.ndim() != 2 || a.shape(1) != 2)
      throw std::invalid_argument(what + ": expected shape (M,2), got " + shape_str(a));
    check_finite(a, what.c_str());
    std::vector<cv::Point2d> v;
    for (py::ssize_t k = 0; k < a.shape(0); ++k) v.emplace_back(a.at(k, 0), a.at(k, 1));
    out.push_back(std::move(v));
  }
  return out;
}

std::vector<cv::Point3d> board_of(const py::handle& obj) {
  darray a = to_darray(obj, "board_points");
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw std::invalid_argument("board_points: expected shape (M,3), got " + shape_str(a));
  check_finite(a, "board_points");
  std::vector<cv::Point3d> v;
  for (py::ssize_t k = 0; k < a.shape(0); ++k) v.emplace_back(a.at(k, 0), a.at(k, 1), a.at(k, 2));
  return v;
}

const Camera& camera_of(const py::object& obj) {
  if (!py::isinstance<Camera>(obj))
    throw std::invalid_argument("camera: expected a cgakin.vision.Camera (its K and distortion), got " +
                                py::str(py::type::of(obj)).cast<std::string>());
  return obj.cast<const Camera&>();
}

py::array_t<double> board_poses_py(const py::object& corners, const py::object& board, const py::object& camera) {
  const Camera& cam = camera_of(camera);
  const auto T = board_poses(corner_sets(corners), board_of(board), cam.K(), cam.distortion());
  py::array_t<double> out({static_cast<py::ssize_t>(T.size()), py::ssize_t{4}, py::ssize_t{4}});
  for (std::size_t i = 0; i < T.size(); ++i)
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) out.mutable_at(i, r, c) = T[i](r, c);
  return out;
}

HandEyeOptions options(bool refine, double min_angle, double min_axis_angle, int max_iterations) {
  HandEyeOptions o;
  o.refine = refine, o.min_angle = min_angle, o.min_axis_angle = min_axis_angle, o.max_iterations = max_iterations;
  if (!std::isfinite(min_angle) || !std::isfinite(min_axis_angle))
    throw std::invalid_argument("min_angle, min_axis_angle: expected finite angles in rad");
  return o;
}

HandEyeResult hand_eye_py(const py::object& robot, const py::object& camera_poses, const std::string& setup_name,
                          bool refine, double min_angle, double min_axis_angle, int max_iterations,
                          const py::object& corners, const py::object& board, const py::object& camera) {
  const HandEyeSetup setup = setup_of(setup_name);
  const HandEyeOptions o = options(refine, min_angle, min_axis_angle, max_iterations);
  const auto P = poses(robot, "robot_poses");
  const bool by_corners = !corners.is_none() || !board.is_none() || !camera.is_none();
  if (by_corners && (corners.is_none() || board.is_none() || camera.is_none()))
    throw std::invalid_argument("hand_eye: corners, board_points and camera go together (got only some of them)");
  if (!by_corners && camera_poses.is_none())
    throw std::invalid_argument("hand_eye: expected camera_poses (N,4,4), or corners, board_points and camera");
  std::vector<std::vector<cv::Point2d>> uv;
  std::vector<cv::Point3d> pts;
  std::vector<Eigen::Matrix4d> C;
  if (by_corners) uv = corner_sets(corners), pts = board_of(board);
  if (by_corners && uv.size() != P.size())
    throw std::invalid_argument("hand_eye: expected one corner set per robot pose, got " + std::to_string(uv.size()) +
                                " and " + std::to_string(P.size()));
  const Camera* cam = by_corners ? &camera_of(camera) : nullptr;
  C = camera_poses.is_none() ? board_poses(uv, pts, cam->K(), cam->distortion()) : poses(camera_poses, "camera_poses");
  py::gil_scoped_release release;
  HandEyeResult r = hand_eye(P, C, setup, o);
  if (by_corners && r.ok() && refine)
    r = refine_hand_eye_reprojection(r, P, uv, pts, cam->K(), cam->distortion(), setup, max_iterations);
  return r;
}

// OpenCV's solvers on the same poses, for comparisons (tests, experiments): not public.
py::array_t<double> opencv_hand_eye_py(const py::object& robot, const py::object& camera, const std::string& method,
                                       const std::string& setup) {
  static const std::pair<const char*, cv::HandEyeCalibrationMethod> names[] = {
      {"tsai", cv::CALIB_HAND_EYE_TSAI}, {"park", cv::CALIB_HAND_EYE_PARK}, {"horaud", cv::CALIB_HAND_EYE_HORAUD},
      {"andreff", cv::CALIB_HAND_EYE_ANDREFF}, {"daniilidis", cv::CALIB_HAND_EYE_DANIILIDIS}};
  auto P = poses(robot, "robot_poses");
  const auto C = poses(camera, "camera_poses");
  if (setup_of(setup) == HandEyeSetup::eye_to_hand)
    for (auto& T : P) {  // base2gripper, the rigid inverse
      const Eigen::Matrix3d Rt = T.topLeftCorner<3, 3>().transpose();
      T.topRightCorner<3, 1>() = -Rt * T.topRightCorner<3, 1>();
      T.topLeftCorner<3, 3>() = Rt;
    }
  std::vector<cv::Mat> Rg, tg, Rc, tc;
  for (int side = 0; side < 2; ++side)
    for (const auto& T : side ? C : P) {
      cv::Mat R(3, 3, CV_64F), t(3, 1, CV_64F);
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) R.at<double>(a, b) = T(a, b);
        t.at<double>(a) = T(a, 3);
      }
      (side ? Rc : Rg).push_back(R), (side ? tc : tg).push_back(t);
    }
  for (const auto& [name, m] : names)
    if (method == name) {
      cv::Mat R, t;
      cv::calibrateHandEye(Rg, tg, Rc, tc, R, t, m);
      Eigen::Matrix4d X = Eigen::Matrix4d::Identity();
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) X(a, b) = R.at<double>(a, b);
        X(a, 3) = t.at<double>(a);
      }
      return pose_array(X);
    }
  throw std::invalid_argument("method: expected tsai, park, horaud, andreff or daniilidis, got '" + method + "'");
}

}  // namespace

void wrap_hand_eye(py::module_& m) {
  py::class_<HandEyeResult>(m, "HandEyeResult", "The result of hand_eye: X, Y, the verdict, residuals and conditioning.")
      .def_property_readonly("X", [](const HandEyeResult& r) { return pose_array(r.X); },
                             "(4,4) the hand-eye pose: tool_T_camera (eye in hand) or base_T_camera (eye to hand); "
                             "identity unless ok.")
      .def_property_readonly("Y", [](const HandEyeResult& r) { return pose_array(r.Y); },
                             "(4,4) the other end of the chain: base_T_board (eye in hand) or tool_T_board (eye to hand).")
      .def_property_readonly("X_linear", [](const HandEyeResult& r) { return pose_array(r.X_linear); },
                             "(4,4) X of the linear (SVD) motor solution, before refinement.")
      .def_property_readonly("status", [](const HandEyeResult& r) { return std::string(hand_eye_status_name(r.status)); },
                             "'ok', 'too_few_poses', 'no_rotation' or 'parallel_axes'.")
      .def_property_readonly("ok", &HandEyeResult::ok, "status == 'ok'.")
      .def_readonly("message", &HandEyeResult::message, "The verdict in words: which motion to add when not ok.")
      .def_readonly("rotation_rms", &HandEyeResult::rotation_rms, "RMS rotation residual of the chain (rad).")
      .def_readonly("translation_rms", &HandEyeResult::translation_rms,
                    "RMS translation residual of the chain, in the input's length unit.")
      .def_property_readonly("reprojection_rms", [](const HandEyeResult& r) -> py::object {
            if (r.reprojection_rms < 0) return py::none();
            return py::float_(r.reprojection_rms);
          }, "RMS distance of the reprojected board corners (px), or None without corners.")
      .def_readonly("condition", &HandEyeResult::condition,
                    "sigma_1 / sigma_6 of the stacked linear system: large for a nearly degenerate motion set.")
      .def_readonly("axis_spread", &HandEyeResult::axis_spread,
                    "The largest angle (rad) between a motion's rotation axis and that of the largest turn.")
      .def_readonly("motions", &HandEyeResult::motions, "Motion pairs (i < j) in the linear solution.")
      .def_readonly("iterations", &HandEyeResult::iterations, "Levenberg-Marquardt iterations of the last refinement.")
      .def("__repr__", [](const HandEyeResult& r) {
        return "HandEyeResult(status='" + std::string(hand_eye_status_name(r.status)) + "', rotation_rms=" +
               std::to_string(r.rotation_rms) + ", translation_rms=" + std::to_string(r.translation_rms) + ")";
      });

  m.def("hand_eye", &hand_eye_py, py::arg("robot_poses"), py::arg("camera_poses") = py::none(),
        py::arg("setup") = "eye_in_hand", py::kw_only(), py::arg("refine") = true, py::arg("min_angle") = 0.05,
        py::arg("min_axis_angle") = 0.05, py::arg("max_iterations") = 50, py::arg("corners") = py::none(),
        py::arg("board_points") = py::none(), py::arg("camera") = py::none(),
        "Hand-eye calibration by motors from (N,4,4) robot poses base_T_tool and camera poses camera_T_board; "
        "with corners, board_points and a Camera also refined by the reprojection error (camera_poses may then "
        "be None: solvePnP gives them).  A degenerate motion set gives a status and a message, never a wrong X.");
  m.def("robot_world_hand_eye", [](const py::object& robot, const py::object& camera, bool refine) {
        const auto P = poses(robot, "robot_poses"), C = poses(camera, "camera_poses");
        py::gil_scoped_release release;
        return robot_world_hand_eye(P, C, options(refine, 0.05, 0.05, 50));
      }, py::arg("robot_poses"), py::arg("camera_poses"), py::kw_only(), py::arg("refine") = true,
      "AX = ZB (cv::calibrateRobotWorldHandEye's problem): X = tool_T_camera and Y = base_T_world from robot poses "
      "base_T_tool and camera poses camera_T_world, refined together.");
  m.def("board_poses", &board_poses_py, py::arg("corners"), py::arg("board_points"), py::arg("camera"),
        "(N,4,4) camera_T_board per view from (M,2) corner pixels of (M,3) board points, by cv::solvePnP with the "
        "camera's K and distortion.");
  m.def("_opencv_hand_eye", &opencv_hand_eye_py, py::arg("robot_poses"), py::arg("camera_poses"), py::arg("method"),
        py::arg("setup") = "eye_in_hand", "X by cv::calibrateHandEye (tsai, park, horaud, andreff, daniilidis).");
}
