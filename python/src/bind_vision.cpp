// Python bindings of the vision layer (cgakin._core.vision, re-exported by cgakin.vision).
#include <cmath>
#include <string>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "bind.hpp"
#include "image_view.hpp"
#include "cgakin/vision/calibration.hpp"
#include "cgakin/vision/calibration_io.hpp"
#include "cgakin/vision/camera.hpp"
#include "cgakin/vision/centroid_tracker.hpp"
#include "cgakin/vision/features.hpp"
#include "cgakin/vision/renderer.hpp"
#include "cgakin/vision/stereo_rig.hpp"
#include "cgakin/vision/stereo_tracker.hpp"
#include "cgakin/vision/triangulation.hpp"
#include "numpy_util.hpp"

namespace py = pybind11;
using namespace cgakin;
using namespace cgakin::py_util;

namespace {

using u8array = py::array;


py::array to_numpy(const cv::Mat& m) {
  std::vector<py::ssize_t> shape{m.rows, m.cols};
  if (m.channels() > 1) shape.push_back(m.channels());
  py::array_t<std::uint8_t> out(shape);
  const cv::Mat c = m.isContinuous() ? m : m.clone();
  // memcpy from an empty Mat's null data is undefined even for 0 bytes (UBSan, make sanitize)
  if (c.total() > 0) std::memcpy(out.mutable_data(), c.data, c.total() * c.elemSize());
  return out;
}

template <int R, int C>
cv::Matx<double, R, C> to_matx(const py::handle& obj, const char* what) {
  darray a = to_darray(obj, what);
  if (a.size() != R * C || (a.ndim() == 2 && (a.shape(0) != R || a.shape(1) != C)))
    throw std::invalid_argument(std::string(what) + ": expected shape (" + std::to_string(R) + "," + std::to_string(C) +
                                "), got " + shape_str(a));
  check_finite(a, what);
  cv::Matx<double, R, C> m;
  std::copy(a.data(), a.data() + R * C, m.val);
  return m;
}

Eigen::Vector3d to_vec3(const py::handle& obj, const char* what) {
  const auto m = to_matx<3, 1>(obj, what);
  return {m(0), m(1), m(2)};
}

std::vector<double> to_dist(const py::object& obj) {
  if (obj.is_none()) return {};
  darray a = to_darray(obj, "distortion");
  check_finite(a, "distortion");
  return {a.data(), a.data() + a.size()};
}

template <int R, int C>
py::array_t<double> from_matx(const cv::Matx<double, R, C>& m) {
  py::array_t<double> a(C == 1 ? std::vector<py::ssize_t>{R} : std::vector<py::ssize_t>{R, C});
  std::copy(m.val, m.val + R * C, a.mutable_data());
  return a;
}

// (N,2) pixels or (2,) one pixel.
darray pixels(const py::handle& obj, const char* what, py::ssize_t& n, bool& single) {
  darray a = to_darray(obj, what);
  n = item_or_batch(a, 2, what);
  single = n < 0;
  if (single) n = 1;
  check_finite(a, what);
  return a;
}

py::array_t<double> points_array(const std::vector<cv::Point2d>& p) {
  py::array_t<double> a({static_cast<py::ssize_t>(p.size()), py::ssize_t{2}});
  for (std::size_t i = 0; i < p.size(); ++i) {
    a.mutable_at(i, 0) = p[i].x;
    a.mutable_at(i, 1) = p[i].y;
  }
  return a;
}

cv::Size to_size(const py::handle& obj, const char* what) {
  auto t = py::cast<std::pair<int, int>>(obj);
  if (t.first <= 0 || t.second <= 0)
    throw std::invalid_argument(std::string(what) + ": expected positive (width, height)");
  return {t.first, t.second};
}

struct TriangulationResult {
  py::array_t<double> points, gap;
  py::array_t<std::uint8_t> status;
};

TriangulationResult triangulate_py(const StereoRig& rig, const py::handle& l, const py::handle& r) {
  py::ssize_t nl, nr;
  bool sl, sr;
  darray a = pixels(l, "uv_left", nl, sl), b = pixels(r, "uv_right", nr, sr);
  if (nl != nr || sl != sr)
    throw std::invalid_argument("triangulate: uv_left " + shape_str(a) + " and uv_right " + shape_str(b) +
                                " must have the same shape");
  TriangulationResult out;
  out.points = sl ? py::array_t<double>(3) : py::array_t<double>({nl, py::ssize_t{3}});
  out.gap = sl ? py::array_t<double>(std::vector<py::ssize_t>{}) : py::array_t<double>(nl);
  out.status = sl ? py::array_t<std::uint8_t>(std::vector<py::ssize_t>{}) : py::array_t<std::uint8_t>(nl);
  double* xyz = out.points.mutable_data();
  double* gap = out.gap.mutable_data();
  auto* st = reinterpret_cast<TriangulationStatus*>(out.status.mutable_data());
  {
    py::gil_scoped_release release;
    triangulate(rig, a.data(), b.data(), static_cast<long>(nl), xyz, gap, st);
  }
  return out;
}

py::dict truth_dict(const GroundTruth& g) {
  const py::ssize_t n = static_cast<py::ssize_t>(g.points.size());
  py::array_t<double> P({n, py::ssize_t{3}}), L({n, py::ssize_t{2}}), R({n, py::ssize_t{2}});
  py::array_t<bool> vl(n), vr(n);
  py::array_t<std::uint8_t> kind(n);
  for (py::ssize_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) P.mutable_at(i, k) = g.points[i][k];
    for (int k = 0; k < 2; ++k) L.mutable_at(i, k) = g.uv_left[i][k], R.mutable_at(i, k) = g.uv_right[i][k];
    vl.mutable_at(i) = g.visible_left[i];
    vr.mutable_at(i) = g.visible_right[i];
    kind.mutable_at(i) = g.kind[i];
  }
  py::dict d;
  d["points"] = P;
  d["uv_left"] = L;
  d["uv_right"] = R;
  d["visible_left"] = vl;
  d["visible_right"] = vr;
  d["kind"] = kind;
  return d;
}

// A colour channel is a grey level 0..255: anything else was silently saturated by OpenCV.
double colour_level(double v) {
  if (v >= 0.0 && v <= 255.0) return v;
  throw std::invalid_argument("color: expected grey levels in 0..255, got " + std::to_string(v));
}

cv::Scalar colour(const py::handle& c) {
  if (py::isinstance<py::int_>(c) || py::isinstance<py::float_>(c))
    return cv::Scalar::all(colour_level(py::cast<double>(c)));
  darray a = to_darray(c, "color");
  std::vector<double> t(a.data(), a.data() + a.size());
  for (double v : t) colour_level(v);
  if (t.size() == 1) return cv::Scalar::all(t[0]);
  if (t.size() != 3) throw std::invalid_argument("color: expected a grey level or (B, G, R)");
  return {t[0], t[1], t[2]};
}

// Scene sizes: finite and > 0 (a NaN or negative radius drew nothing, silently).
double scene_size(double v, const char* what) {
  if (std::isfinite(v) && v > 0.0) return v;
  throw std::invalid_argument(std::string(what) + ": expected a finite value > 0, got " + std::to_string(v));
}

Eigen::Vector3d scene_sizes(const py::object& h, const char* what) {
  const Eigen::Vector3d v = to_vec3(h, what);
  return {scene_size(v[0], what), scene_size(v[1], what), scene_size(v[2], what)};
}

Eigen::Vector3d nonzero_vec3(const py::object& h, const char* what) {
  const Eigen::Vector3d v = to_vec3(h, what);
  if (v.norm() > 0.0) return v;
  throw std::invalid_argument(std::string(what) + ": expected a non-zero vector, got (0, 0, 0)");
}

cv::Matx33d scene_rotation(const py::object& R) {
  if (R.is_none()) return cv::Matx33d::eye();
  const cv::Matx33d M = to_matx<3, 3>(R, "rotation");
  const double err = cv::norm(M.t() * M - cv::Matx33d::eye(), cv::NORM_INF);
  if (!(err <= 1e-6 && cv::determinant(M) > 0))
    throw std::invalid_argument("rotation: expected a rotation matrix (R^T R = I within 1e-6, det +1), got "
                                "max |R^T R - I| = " + std::to_string(err) + ", det = " +
                                std::to_string(cv::determinant(M)));
  return M;
}

// Tracker options by name (CentroidTracker's weighting and background model).
CentroidWeighting tracker_weighting(const std::string& w) {
  if (w == "mask") return CentroidWeighting::mask;
  if (w == "difference") return CentroidWeighting::difference;
  throw std::invalid_argument("CentroidTracker: weighting must be 'mask' or 'difference', got '" + w + "'");
}
CentroidBackground tracker_background(const std::string& b) {
  if (b == "mean") return CentroidBackground::running_mean;
  if (b == "level") return CentroidBackground::level;
  throw std::invalid_argument("CentroidTracker: background must be 'mean' or 'level', got '" + b + "'");
}
}  // namespace

void wrap_vision(py::module_& parent) {
  py::module_ m = parent.def_submodule("vision", "Stereo vision: cameras as planes, calibration, triangulation, tracking.");

  py::class_<Camera>(m, "Camera", "A calibrated pinhole camera: x_cam = R x + t, OpenCV's distortion model.")
      .def(py::init([](const py::object& K, const py::object& dist, const py::object& R, const py::object& t,
                       const py::object& size) {
             return Camera(to_matx<3, 3>(K, "K"), to_dist(dist),
                           R.is_none() ? cv::Matx33d::eye() : to_matx<3, 3>(R, "R"),
                           t.is_none() ? Eigen::Vector3d::Zero().eval() : to_vec3(t, "t"), to_size(size, "image_size"));
           }),
           py::arg("K"), py::arg("dist") = py::none(), py::arg("R") = py::none(), py::arg("t") = py::none(),
           py::arg("image_size") = py::make_tuple(640, 480))
      .def_static("from_projection", [](const py::object& P, const py::object& size) {
            return Camera::from_projection(to_matx<3, 4>(P, "P"), to_size(size, "image_size"));
          }, py::arg("P"), py::arg("image_size") = py::make_tuple(640, 480),
          "From a 3x4 projection matrix (decomposed by cv::decomposeProjectionMatrix).")
      .def_property_readonly("K", [](const Camera& c) { return from_matx(c.K()); },
                             "(3,3) intrinsic matrix [fx s cx; 0 fy cy; 0 0 1] in pixels.")
      .def_property_readonly("dist", [](const Camera& c) {
        py::array_t<double> a(static_cast<py::ssize_t>(c.distortion().size()));
        std::copy(c.distortion().begin(), c.distortion().end(), a.mutable_data());
        return a;
      }, "(0,), (4,), (5,) or (8,) distortion coefficients in OpenCV's order k1 k2 p1 p2 [k3 [k4 k5 k6]].")
      .def_property_readonly("R", [](const Camera& c) { return from_matx(c.R()); },
                             "(3,3) rotation from world to camera axes: x_cam = R x + t.")
      .def_property_readonly("t", [](const Camera& c) { return from_matx(cv::Matx31d(c.t().data())); },
                             "(3,) translation from world to camera, x_cam = R x + t, in world units.")
      .def_property_readonly("center", [](const Camera& c) { return from_matx(cv::Matx31d(c.center().data())); },
                             "(3,) optical centre c = -R^T t in world coordinates.")
      .def_property_readonly("P", [](const Camera& c) { return from_matx(c.projection_matrix()); }, "K [R | t]")
      .def_property_readonly("image_size", [](const Camera& c) { return py::make_tuple(c.image_size().width, c.image_size().height); },
                             "(width, height) of the image in pixels.")
      .def("planes", [](const Camera& c) { auto p = c.planes(); return std::vector<Multivector>(p.begin(), p.end()); },
           "The three conformal planes pi_i = P_i1 e1 + P_i2 e2 + P_i3 e3 - P_i4 einf (eq 102).")
      .def("project_conformal", [](const Camera& c, const Multivector& X) { return from_matx(cv::Matx21d(c.project_conformal(X).val)); },
           py::arg("X"), "Pixel (pi1.X / pi3.X, pi2.X / pi3.X) of a conformal point, no distortion (eq 103-104).")
      .def("project", [](const Camera& c, const py::object& pts) {
            darray a = to_darray(pts, "points");
            const py::ssize_t n = item_or_batch(a, 3, "points");
            check_finite(a, "points");
            py::array_t<double> uv = n < 0 ? py::array_t<double>(2) : py::array_t<double>({n, py::ssize_t{2}});
            c.project(a.data(), n < 0 ? 1 : static_cast<long>(n), uv.mutable_data());
            return uv;
          }, py::arg("points"), "Pixels of (N,3) world points with distortion, as cv::projectPoints; NaN behind the camera.")
      .def("projection_jacobian", [](const Camera& c, const py::object& x) {
            const Eigen::Vector3d v = to_vec3(x, "x");
            py::array_t<double> J({2, 3});
            c.projection_jacobian(v, J.mutable_data());
            return J;
          }, py::arg("x"), "d(u,v)/dx (2,3) of the distortion-free camera (eq 107).")
      .def("normalize", [](const Camera& c, const py::object& uv) {
            py::ssize_t n; bool single;
            darray a = pixels(uv, "uv", n, single);
            py::array_t<double> out = single ? py::array_t<double>(2) : py::array_t<double>({n, py::ssize_t{2}});
            c.normalize(a.data(), static_cast<long>(n), out.mutable_data());
            return out;
          }, py::arg("uv"), "Normalized coordinates (x/z, y/z) of pixels, distortion removed.")
      .def("undistort", [](const Camera& c, const py::object& uv) {
            py::ssize_t n; bool single;
            darray a = pixels(uv, "uv", n, single);
            py::array_t<double> out = single ? py::array_t<double>(2) : py::array_t<double>({n, py::ssize_t{2}});
            c.undistort(a.data(), static_cast<long>(n), out.mutable_data());
            return out;
          }, py::arg("uv"), "Pixels of the ideal pinhole camera K, distortion removed.")
      .def("ray", [](const Camera& c, double u, double v) {
            const Ray r = c.ray(u, v);
            return py::make_tuple(from_matx(cv::Matx31d(r.origin.data())), from_matx(cv::Matx31d(r.direction.data())));
          }, py::arg("u"), py::arg("v"), "(origin, direction) of the back-projected ray.")
      .def("ray_line", &Camera::ray_line, py::arg("u"), py::arg("v"),
           "The ray as the OPNS CGA line up(c) ^ up(c + d) ^ einf (eq 153).")
      .def(py::pickle(
          [](const Camera& c) {
            return py::make_tuple(from_matx(c.K()), std::vector<double>(c.distortion()), from_matx(c.R()),
                                  from_matx(cv::Matx31d(c.t().data())),
                                  py::make_tuple(c.image_size().width, c.image_size().height));
          },
          [](const py::tuple& s) {
            if (s.size() != 5) throw std::invalid_argument("Camera: expected a pickled state of 5 entries");
            return Camera(to_matx<3, 3>(s[0], "K"), to_dist(s[1]), to_matx<3, 3>(s[2], "R"), to_vec3(s[3], "t"),
                          to_size(s[4], "image_size"));
          }))
      .def("__repr__", [](const Camera& c) {
        return "Camera(fx=" + std::to_string(c.K()(0, 0)) + ", fy=" + std::to_string(c.K()(1, 1)) +
               ", center=(" + std::to_string(c.center()[0]) + ", " + std::to_string(c.center()[1]) + ", " +
               std::to_string(c.center()[2]) + "))";
      });

  py::class_<TriangulationResult>(m, "TriangulationResult",
                                  "points (N,3), gap (N,) length of the common perpendicular, status (N,) "
                                  "0 ok, 1 parallel rays (points NaN), 2 behind a camera.")
      .def_readonly("points", &TriangulationResult::points,
                    "(N,3) triangulated points in world coordinates ((3,) for one pixel pair); NaN where status is 1.")
      .def_readonly("gap", &TriangulationResult::gap,
                    "(N,) length of the common perpendicular of the two rays, world units (0 when they meet).")
      .def_readonly("status", &TriangulationResult::status,
                    "(N,) uint8: 0 ok (cgakin.vision.OK), 1 parallel rays (PARALLEL), 2 behind a camera (BEHIND).");

  // Registered before StereoCalibration so that the signature of its `rig` names the Python type.
  py::class_<StereoRig> stereo_rig(m, "StereoRig", "Two cameras; x_r = R x_l + T (cv::stereoCalibrate's convention).");
  py::class_<StereoCalibration>(m, "StereoCalibration",
                                "The result of StereoRig.calibrate: the rig, its reprojection errors, which pairs "
                                "were used and the corners found in them.")
      .def_readonly("rig", &StereoCalibration::rig, "The calibrated StereoRig; the world frame is the left camera's.")
      .def_readonly("rms", &StereoCalibration::rms, "stereoCalibrate RMS reprojection error (px)")
      .def_readonly("rms_left", &StereoCalibration::rms_left, "calibrateCamera RMS reprojection error of the left camera (px)")
      .def_readonly("rms_right", &StereoCalibration::rms_right, "calibrateCamera RMS reprojection error of the right camera (px)")
      .def_readonly("used", &StereoCalibration::used, "indices of the pairs with the board found in both images")
      .def_readonly("rejected", &StereoCalibration::rejected, "indices of the pairs without")
      .def_property_readonly("per_view_errors", [](const StereoCalibration& c) {
        py::array_t<double> a({static_cast<py::ssize_t>(c.per_view_errors.size()), py::ssize_t{2}});
        for (std::size_t i = 0; i < c.per_view_errors.size(); ++i)
          a.mutable_at(i, 0) = c.per_view_errors[i][0], a.mutable_at(i, 1) = c.per_view_errors[i][1];
        return a;
      }, "(K,2) RMS per used pair, left and right (px)")
      .def_property_readonly("corners_left", [](const StereoCalibration& c) {
        py::list l; for (const auto& v : c.corners_left) l.append(points_array(v)); return l; },
        "list of (N,2) chessboard corners (px) in the left image of each used pair, in the order of used")
      .def_property_readonly("corners_right", [](const StereoCalibration& c) {
        py::list l; for (const auto& v : c.corners_right) l.append(points_array(v)); return l; },
        "list of (N,2) chessboard corners (px) in the right image of each used pair, in the order of used");

  stereo_rig.def(py::init<Camera, Camera>(), py::arg("left"), py::arg("right"))
      .def_static("from_opencv", [](const py::object& M1, const py::object& D1, const py::object& M2, const py::object& D2,
                                    const py::object& R, const py::object& T, const py::object& size) {
            return StereoRig::from_opencv(to_matx<3, 3>(M1, "M1"), to_dist(D1), to_matx<3, 3>(M2, "M2"), to_dist(D2),
                                          to_matx<3, 3>(R, "R"), to_vec3(T, "T"), to_size(size, "image_size"));
          }, py::arg("M1"), py::arg("D1"), py::arg("M2"), py::arg("D2"), py::arg("R"), py::arg("T"),
          py::arg("image_size") = py::make_tuple(640, 480),
          "From OpenCV's stereo parameters: intrinsics M1, M2 (3,3), distortions D1, D2, and R (3,3), T (3,) with "
          "x_r = R x_l + T. The world frame is the left camera's. Raises ValueError for bad shapes or values.")
      .def_static("load", &load_stereo_rig, py::arg("path"), py::arg("extrinsics_path") = "",
                  "From OpenCV FileStorage YAML/XML with M1 D1 M2 D2 (and R T, or in extrinsics_path).")
      .def("save", [](const StereoRig& r, const std::string& p) { save_stereo_rig(r, p); }, py::arg("path"),
           "Write M1 D1 M2 D2 R T image_width image_height (and the baseline, for reading) to one OpenCV "
           "FileStorage file; the format follows the extension (.yml/.yaml or .xml). Readable by load.")
      .def_static("load_ros", &load_ros_stereo, py::arg("left"), py::arg("right"),
                  "From the two ROS camera_info YAML files of a rectified pair (K, D, R_rect, P): "
                  "R = R_rect_right^T R_rect_left, T = R_rect_right^T (Tx/fx', 0, 0).")
      .def("save_ros", [](const StereoRig& r, const std::string& left, const std::string& right, double alpha,
                          const std::string& left_name, const std::string& right_name) {
            save_ros_stereo(r, left, right, alpha, left_name, right_name);
          }, py::arg("left"), py::arg("right"), py::arg("alpha") = 0.0, py::arg("left_name") = "left",
          py::arg("right_name") = "right",
          "As two ROS camera_info YAML files; R_rect and P from cv::stereoRectify (CALIB_ZERO_DISPARITY, alpha).")
      .def(py::pickle([](const StereoRig& r) { return py::make_tuple(r.left(), r.right()); },
                      [](const py::tuple& s) {
                        if (s.size() != 2) throw std::invalid_argument("StereoRig: expected a pickled state (left, right)");
                        return StereoRig(s[0].cast<Camera>(), s[1].cast<Camera>());
                      }))
      .def_property_readonly("left", &StereoRig::left, "The left Camera (with its world pose).")
      .def_property_readonly("right", &StereoRig::right, "The right Camera (with its world pose).")
      .def_property_readonly("R", [](const StereoRig& r) { return from_matx(r.relative_rotation()); },
                             "(3,3) rotation of the right camera relative to the left: x_r = R x_l + T.")
      .def_property_readonly("T", [](const StereoRig& r) { return from_matx(cv::Matx31d(r.relative_translation().data())); },
                             "(3,) translation of the right camera relative to the left: x_r = R x_l + T (world units).")
      .def_property_readonly("baseline", &StereoRig::baseline,
                             "Distance between the two optical centres (|T|), world units.")
      .def("with_pose", [](const StereoRig& r, const py::object& R, const py::object& t) {
            return r.with_pose(to_matx<3, 3>(R, "R"), to_vec3(t, "t"));
          }, py::arg("R"), py::arg("t"), "The rig with the left camera at pose (R, t); relative pose kept.")
      .def("triangulate", &triangulate_py, py::arg("uv_left"), py::arg("uv_right"),
           "Meet the back-projected rays (eq 153-154): the meeting point or the midpoint of the common "
           "perpendicular (section 8.1), with the gap length and a status per point.")
      .def_static("calibrate", [](const std::vector<py::array>& left, const std::vector<py::array>& right,
                                  std::pair<int, int> board, double square, int subpix_window) {
            std::vector<cv::Mat> l, r;
            for (const auto& a : left) l.push_back(image_view(a, "left image"));
            for (const auto& a : right) r.push_back(image_view(a, "right image"));
            CalibrationOptions o;
            o.board = {board.first, board.second};
            o.square = square;
            o.subpix_window = subpix_window;
            py::gil_scoped_release release;
            return calibrate_stereo(l, r, o);
          }, py::arg("left_images"), py::arg("right_images"), py::arg("board") = std::make_pair(9, 6),
          py::arg("square") = 0.025, py::arg("subpix_window") = 11,
          "findChessboardCorners + cornerSubPix + calibrateCamera (each) + stereoCalibrate(CALIB_FIX_INTRINSIC).");

  m.def("load_camera", &load_camera, py::arg("path"),
        "A camera from an OpenCV calibration file (camera_matrix, distortion_coefficients) or ROS camera_info YAML.");
  m.def("save_camera", [](const Camera& c, const std::string& p, bool ros) { ros ? save_camera_ros(c, p) : save_camera(c, p); },
        py::arg("camera"), py::arg("path"), py::arg("ros") = false,
        "Write a camera's intrinsics, distortion and image size to path: an OpenCV FileStorage file "
        "(camera_matrix, distortion_coefficients), or ROS camera_info YAML with ros=True. Readable by load_camera.");
  m.def("read_image", [](const std::string& p, bool grey) { return to_numpy(read_image(p, grey)); }, py::arg("path"),
        py::arg("grey") = true, "cv::imread as a uint8 numpy array (H,W) or (H,W,3) BGR.");
  m.def("read_video", [](const std::string& p, bool grey, int max_frames) {
        cv::VideoCapture cap(p);
        if (!cap.isOpened()) throw std::invalid_argument("read_video: cannot open '" + p + "'");
        py::list frames;
        cv::Mat f, g;
        while ((max_frames < 0 || static_cast<int>(frames.size()) < max_frames) && cap.read(f)) {
          if (grey) cv::cvtColor(f, g, cv::COLOR_BGR2GRAY); else g = f;
          frames.append(to_numpy(g));
        }
        // OpenCV's image-sequence backend opens any file: no decoded frame is not a video (it was [])
        if (frames.empty() && max_frames != 0)
          throw std::invalid_argument("read_video: no frame could be decoded from '" + p + "'");
        return frames;
      }, py::arg("path"), py::arg("grey") = true, py::arg("max_frames") = -1, "Frames of a video (cv::VideoCapture) as a "
      "list; ValueError if the file cannot be opened or decodes to no frame.");
  m.def("find_chessboard", [](const py::array& img, std::pair<int, int> board, int win) -> py::object {
        const cv::Mat v = image_view(img, "image");
        const ChessboardCorners c = find_chessboard(v, {board.first, board.second}, win);
        if (!c.found) return py::none();
        return points_array(c.corners);
      }, py::arg("image"), py::arg("board") = std::make_pair(9, 6), py::arg("subpix_window") = 11,
      "Inner chessboard corners (N,2), or None if the board is not found.");
  m.def("detect_corners", [](const py::array& img, int max_corners, double quality, double min_distance, int block,
                             int win) {
        CornerOptions o{max_corners, quality, min_distance, block, win};
        return points_array(detect_corners(image_view(img, "image"), o));
      }, py::arg("image"), py::arg("max_corners") = 100, py::arg("quality") = 0.01, py::arg("min_distance") = 10.0,
      py::arg("block_size") = 3, py::arg("subpix_window") = 5, "goodFeaturesToTrack + cornerSubPix, (N,2).");

  py::class_<Centroid>(m, "Centroid",
                       "One frame's result of CentroidTracker.update; falsy when there is no target (no "
                       "background yet, or mass < min_mass).")
      .def_readonly("found", &Centroid::found, "False: no target (no background yet, or mass < min_mass).")
      .def_readonly("u", &Centroid::u, "Column of the centroid (px, origin at the top-left pixel's centre); NaN if not found.")
      .def_readonly("v", &Centroid::v, "Row of the centroid (px, origin at the top-left pixel's centre); NaN if not found.")
      .def_readonly("mass", &Centroid::mass,
                    "Sum of I_k over the pixels above threshold (grey levels x pixels), also when not found.")
      .def_readonly("pixels", &Centroid::pixels, "Number of pixels above threshold.")
      .def("__bool__", [](const Centroid& c) { return c.found; })
      .def("__repr__", [](const Centroid& c) {
        return c.found ? "Centroid(u=" + std::to_string(c.u) + ", v=" + std::to_string(c.v) + ", mass=" + std::to_string(c.mass) + ")"
                       : std::string("Centroid(no target, mass=") + std::to_string(c.mass) + ")";
      });

  py::class_<CentroidTracker>(m, "CentroidTracker",
                              "Background-subtracted centroid tracker (eq 149-152, read as intended). background='mean': "
                              "I_k = |I - mean of the last n frames| (eq 150); background='level': I_k = I - level for "
                              "pixels brighter than level + threshold (a bright target segmented by intensity, no "
                              "memory, for a moving camera). weighting='mask': the centroid of the pixels with "
                              "I_k > threshold; 'difference': weighted by I_k (151-152 as printed). A frame has a "
                              "target when sum(I_k) >= min_mass.")
      .def(py::init([](int n, double threshold, double min_mass, const std::string& weighting,
                       const std::string& background, double level) {
             return CentroidTracker(n, threshold, min_mass, tracker_weighting(weighting), tracker_background(background),
                                    level);
           }),
           py::arg("n") = 10, py::arg("threshold") = 20.0, py::arg("min_mass") = 2000.0, py::arg("weighting") = "mask",
           py::arg("background") = "mean", py::arg("level") = 0.0)
      .def("update", [](CentroidTracker& t, const py::array& img) {
            const cv::Mat v = image_view(img, "frame");
            py::gil_scoped_release release;
            return t.update(v);
          }, py::arg("frame"), "uint8 (H,W) grey or (H,W,3) BGR, C-contiguous; no copy.")
      .def("reset", &CentroidTracker::reset,
           "Forget the background (the camera moved; section 9.5 resets N to 0): the next frame is background "
           "only. No-op for background='level'.")
      .def(py::pickle(
          [](const CentroidTracker& t) {
            // Parameters, then the state: the counters, the ring of frames, their sum, the channel count.
            const CentroidTracker::State st = t.state();
            return py::make_tuple(t.n(), t.threshold(), t.min_mass(), static_cast<int>(t.weighting()),
                                  static_cast<int>(t.background_model()), t.level(), st.rows, st.cols, st.count,
                                  st.head, py::bytes(reinterpret_cast<const char*>(st.ring.data()), st.ring.size()),
                                  py::bytes(reinterpret_cast<const char*>(st.sum.data()),
                                            st.sum.size() * sizeof(std::uint16_t)),
                                  st.channels);
          },
          [](const py::tuple& s) {
            if (s.size() != 13) throw std::invalid_argument("CentroidTracker: expected a pickled state of 13 entries");
            CentroidTracker t(s[0].cast<int>(), s[1].cast<double>(), s[2].cast<double>(),
                              static_cast<CentroidWeighting>(s[3].cast<int>()),
                              static_cast<CentroidBackground>(s[4].cast<int>()), s[5].cast<double>());
            CentroidTracker::State st;
            st.rows = s[6].cast<int>(), st.cols = s[7].cast<int>(), st.count = s[8].cast<int>(), st.head = s[9].cast<int>();
            st.channels = s[12].cast<int>();
            const std::string ring = s[10].cast<std::string>(), sum = s[11].cast<std::string>();
            if (sum.size() % sizeof(std::uint16_t)) throw std::invalid_argument("CentroidTracker: bad pickled sum");
            st.ring.assign(ring.begin(), ring.end());
            st.sum.resize(sum.size() / sizeof(std::uint16_t));
            // a fresh tracker's sum is empty: memcpy into its null data() is undefined (UBSan)
            if (!sum.empty()) std::memcpy(st.sum.data(), sum.data(), sum.size());
            t.restore(st);
            return t;
          }))
      .def_property_readonly("n", &CentroidTracker::n, "Frames in the running-mean background (1..255).")
      .def_property_readonly("threshold", &CentroidTracker::threshold,
                             "Grey levels by which a pixel must differ from the background to count.")
      .def_property_readonly("min_mass", &CentroidTracker::min_mass,
                             "Mass (grey levels x pixels) below which a frame has no target.")
      .def_property_readonly("weighting", [](const CentroidTracker& t) {
        return std::string(t.weighting() == CentroidWeighting::mask ? "mask" : "difference"); },
        "'mask' (each counted pixel weighs 1) or 'difference' (weighted by I_k, eq 151-152).")
      .def_property_readonly("background_model", [](const CentroidTracker& t) {
        return std::string(t.background_model() == CentroidBackground::level ? "level" : "mean"); },
        "'mean' (the mean of the last n frames, eq 150) or 'level' (a constant grey level); the constructor's "
        "background argument.")
      .def_property_readonly("level", &CentroidTracker::level, "Grey level of the 'level' background (0..255).")
      .def_property_readonly("frames_in_background", &CentroidTracker::frames_in_background,
                             "Frames in the current background mean (0..n); 0 after reset() and always for 'level'.")
      .def_property_readonly("background", [](const CentroidTracker& t) -> py::object {
        const cv::Mat b = t.background();
        if (b.empty()) return py::none();
        py::array_t<double> a({b.rows, b.cols});
        std::memcpy(a.mutable_data(), b.data, b.total() * sizeof(double));
        return a;
      }, "The current background I_b as a float64 (H,W) array (a copy), or None while no frame is in it (before the "
         "first frame, after reset()); for 'level' the constant level once a frame has set the size.");

  py::class_<StereoTrack>(m, "StereoTrack",
                          "One stereo frame's result of StereoCentroidTracker.update: both centroids and their "
                          "triangulated point.")
      .def_readonly("left", &StereoTrack::left, "The left image's Centroid.")
      .def_readonly("right", &StereoTrack::right, "The right image's Centroid.")
      .def_readonly("found", &StereoTrack::found,
                    "Both centroids found and their rays meet in front of both cameras.")
      .def_property_readonly("point", [](const StereoTrack& s) { return from_matx(cv::Matx31d(s.point.data())); },
                             "(3,) triangulated point in world coordinates; NaN unless both centroids were found and the rays are not parallel.")
      .def_readonly("gap", &StereoTrack::gap, "Length of the common perpendicular of the two rays (world units); NaN "
                    "unless both centroids were found.")
      .def_property_readonly("status", [](const StereoTrack& s) { return static_cast<int>(s.status); },
                             "Triangulation status: 0 ok, 1 parallel rays or no centroid pair, 2 behind a camera.");
  py::class_<StereoCentroidTracker>(m, "StereoCentroidTracker",
                                    "A CentroidTracker per camera of a StereoRig; the two centroids are "
                                    "back-projected and met (section 9.5, eq 153-154).")
      .def(py::init([](StereoRig rig, int n, double threshold, double min_mass, const std::string& weighting,
                       const std::string& background, double level) {
             return StereoCentroidTracker(std::move(rig), n, threshold, min_mass, tracker_weighting(weighting),
                                          tracker_background(background), level);
           }),
           py::arg("rig"), py::arg("n") = 10, py::arg("threshold") = 20.0, py::arg("min_mass") = 2000.0,
           py::arg("weighting") = "mask", py::arg("background") = "mean", py::arg("level") = 0.0,
           "Two CentroidTrackers with the same options and the rig's triangulation (eq 153-154).")
      .def("update", [](StereoCentroidTracker& t, const py::array& l, const py::array& r) {
            const cv::Mat a = image_view(l, "left frame"), b = image_view(r, "right frame");
            py::gil_scoped_release release;
            return t.update(a, b);
          }, py::arg("left"), py::arg("right"),
          "Process one stereo frame (uint8 (H,W) grey or (H,W,3) BGR each, C-contiguous); returns a StereoTrack. "
          "Raises ValueError for another dtype, shape, or a size that changed without reset().")
      .def("reset", &StereoCentroidTracker::reset, "Forget both backgrounds (see CentroidTracker.reset).");

  py::class_<Scene>(m, "Scene", "Objects for StereoRenderer: a textured background plane, boxes, balls, discs, markers.")
      .def(py::init<>())
      .def("set_background", [](Scene& s, bool enabled, const py::object& origin, const py::object& u, const py::object& v,
                                double contrast, double base, std::uint64_t seed) {
            s.background.enabled = enabled;
            s.background.origin = to_vec3(origin, "origin");
            s.background.axis_u = nonzero_vec3(u, "axis_u");
            s.background.axis_v = nonzero_vec3(v, "axis_v");
            colour_level(contrast);
            colour_level(base);
            s.background.contrast = contrast;
            s.background.base = base;
            s.background.seed = seed;
          }, py::arg("enabled") = true, py::arg("origin") = py::make_tuple(-1.5, -1.2, 3.0),
          py::arg("axis_u") = py::make_tuple(3.0, 0.0, 0.0), py::arg("axis_v") = py::make_tuple(0.0, 2.4, 0.0),
          py::arg("contrast") = 50.0, py::arg("base") = 110.0, py::arg("seed") = 1,
          "The background: a random-texture rectangle with corner origin and sides axis_u (width) and axis_v "
          "(height), world coordinates; contrast and base are grey levels (amplitude and mean; base is also the "
          "empty background); seed fixes the texture. enabled=False draws only the base grey.")
      .def("add_box", [](Scene& s, const py::object& c, const py::object& h, const py::object& R, const py::object& col) {
            s.boxes.push_back({to_vec3(c, "center"), scene_sizes(h, "half_size"), scene_rotation(R), colour(col)});
          }, py::arg("center"), py::arg("half_size"), py::arg("rotation") = py::none(),
          py::arg("color") = py::make_tuple(40, 140, 220),
          "Add a flat-shaded box: center (3,) and half_size (3,) in world units, rotation (3,3) its axes as "
          "columns (None: world axes), color a grey level or (B, G, R). Its corners are ground-truth kind 1.")
      .def("add_ball", [](Scene& s, const py::object& c, double r, const py::object& col) {
            s.balls.push_back({to_vec3(c, "center"), scene_size(r, "radius"), colour(col)});
          }, py::arg("center"), py::arg("radius"), py::arg("color") = py::make_tuple(60, 200, 60),
          "Add a ball (sphere) of one colour: center (3,), radius in world units; color a grey level or (B, G, R). "
          "Its centre is ground-truth kind 2.")
      .def("add_disc", [](Scene& s, const py::object& c, const py::object& n, double r, const py::object& col) {
            s.discs.push_back({to_vec3(c, "center"), nonzero_vec3(n, "normal"), scene_size(r, "radius"), colour(col)});
          }, py::arg("center"), py::arg("normal"), py::arg("radius"), py::arg("color") = py::make_tuple(200, 80, 80),
          "Add a flat disc: center (3,), normal (3,), radius in world units; color a grey level or (B, G, R). "
          "Its centre is ground-truth kind 3.")
      .def("add_marker", [](Scene& s, const py::object& p, double r, const py::object& col) {
            s.markers.push_back({to_vec3(p, "position"), scene_size(r, "radius_px"), colour(col)});
          }, py::arg("position"), py::arg("radius_px") = 4.0, py::arg("color") = py::make_tuple(255, 255, 255),
          "Add a point target at position (3,), world coordinates, drawn as a filled image circle of radius_px "
          "pixels; color a grey level or (B, G, R). It is ground-truth kind 0.")
      .def("clear_markers", [](Scene& s) { s.markers.clear(); }, "Remove every marker (boxes, balls, discs stay).");

  py::class_<StereoRenderer>(m, "StereoRenderer", "Renders a Scene from a StereoRig; returns (left, right, truth).")
      .def(py::init<StereoRig>(), py::arg("rig"))
      .def("render", [](const StereoRenderer& r, const Scene& s, bool color, double blur, double noise, std::uint64_t seed) {
            RenderOptions o{color, blur, noise, seed};
            StereoFrame f;
            {
              py::gil_scoped_release release;
              f = r.render(s, o);
            }
            return py::make_tuple(to_numpy(f.left), to_numpy(f.right), truth_dict(f.truth));
          }, py::arg("scene"), py::arg("color") = false, py::arg("blur_sigma") = 0.0, py::arg("noise_sigma") = 0.0,
          py::arg("seed") = 0,
          "truth: points (M,3), uv_left/uv_right (M,2), visible_left/right (M,), kind (M,) 0 marker 1 box corner "
          "2 ball centre 3 disc centre.")
      .def_property_readonly("rig", &StereoRenderer::rig, "The StereoRig the images are rendered from.");
}
