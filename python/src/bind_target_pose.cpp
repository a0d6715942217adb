// Python bindings of the target pose from image points (cgakin._core.vision: target_pose,
// target_pose_stereo, TargetPose; re-exported by cgakin.vision).
#include <string>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "bind.hpp"
#include "cgakin/geometry/versors.hpp"
#include "cgakin/vision/target_pose.hpp"
#include "numpy_util.hpp"
#include "pose_util.hpp"

namespace py = pybind11;
using namespace cgakin;
using namespace cgakin::py_util;

namespace {

// An (N,k) finite array named `what`.
darray rows(const py::handle& obj, py::ssize_t k, const char* what) {
  darray a = to_darray(obj, what);
  if (a.ndim() != 2 || a.shape(1) != k)
    throw std::invalid_argument(std::string(what) + ": expected shape (N," + std::to_string(k) + "), got " +
                                shape_str(a));
  check_finite(a, what);
  return a;
}

void same_count(const darray& obj, const darray& px, const char* what) {
  if (px.shape(0) != obj.shape(0))
    throw std::invalid_argument(std::string(what) + ": expected one pixel per object point (" +
                                std::to_string(obj.shape(0)) + "), got " + std::to_string(px.shape(0)));
}

// The camera / rig as ValueError (not pybind11's TypeError) when it is something else.
template <class T>
const T& typed(const py::object& obj, const char* what, const char* type) {
  if (!py::isinstance<T>(obj))
    throw std::invalid_argument(std::string(what) + ": expected a cgakin.vision." + type + ", got " +
                                py::str(py::type::of(obj)).cast<std::string>());
  return obj.cast<const T&>();
}

TargetPose mono(const py::object& cam, const py::handle& object_points, const py::handle& pixels) {
  const Camera& camera = typed<Camera>(cam, "camera", "Camera");
  const darray obj = rows(object_points, 3, "object_points"), uv = rows(pixels, 2, "pixels");
  same_count(obj, uv, "pixels");
  py::gil_scoped_release release;
  return target_pose(camera, obj.data(), uv.data(), static_cast<long>(obj.shape(0)));
}

TargetPose stereo(const py::object& stereo_rig, const py::handle& object_points, const py::handle& left,
                  const py::handle& right) {
  const StereoRig& rig = typed<StereoRig>(stereo_rig, "rig", "StereoRig");
  const darray obj = rows(object_points, 3, "object_points");
  const darray l = rows(left, 2, "left_pixels"), r = rows(right, 2, "right_pixels");
  same_count(obj, l, "left_pixels");
  same_count(obj, r, "right_pixels");
  py::gil_scoped_release release;
  return target_pose_stereo(rig, obj.data(), l.data(), r.data(), static_cast<long>(obj.shape(0)));
}

}  // namespace

void wrap_target_pose(py::module_& m) {
  py::class_<TargetPose>(m, "TargetPose",
                         "The pose of a target from its image points: pose (4,4) object -> camera "
                         "(x_cam = R x_obj + t; the left camera's for a rig), the reprojection errors and a status.")
      .def_property_readonly("pose", [](const TargetPose& r) { return motor_pose_array(r.pose); },
                             "(4,4) object -> camera homogeneous matrix [R t; 0 1] (left camera for a rig).")
      .def_readonly("rms_px", &TargetPose::rms_px, "RMS reprojection error (px; over both images for a rig).")
      .def_readonly("max_px", &TargetPose::max_px, "Largest reprojection error of a point (px).")
      .def_readonly("max_gap", &TargetPose::max_gap,
                    "Stereo: the largest gap between a point's two rays (length unit); NaN for one camera.")
      .def_property_readonly("status", [](const TargetPose& r) { return std::string(to_string(r.status)); },
                             "'ok', 'behind' (a point behind a camera at the pose found) or 'failed' (no pose).")
      .def_property_readonly("ok", &TargetPose::ok, "status == 'ok'.")
      .def("__bool__", &TargetPose::ok, "True when status is 'ok'.")
      .def("__repr__", [](const TargetPose& r) {
        return "TargetPose(status='" + std::string(to_string(r.status)) + "', rms_px=" + std::to_string(r.rms_px) + ")";
      });
  m.def("target_pose", &mono, py::arg("camera"), py::arg("object_points"), py::arg("pixels"),
        "The pose of (N,3) object points (N >= 4, not collinear) seen at (N,2) pixels by a Camera (its K and "
        "distortion; its own pose is not used): cv::solvePnP's SQPnP, then Levenberg-Marquardt on the reprojection "
        "error.  Returns a TargetPose (object -> camera).");
  m.def("target_pose_stereo", &stereo, py::arg("rig"), py::arg("object_points"), py::arg("left_pixels"),
        py::arg("right_pixels"),
        "The pose of (N,3) object points (N >= 3, not collinear) in the left camera of a StereoRig from their (N,2) "
        "pixels in both images: triangulation by lines (the midpoints of the rays' common perpendiculars), then the "
        "rigid (Kabsch) fit of the object points.  Returns a TargetPose (object -> left camera).");
}
