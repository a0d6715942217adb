#include "cgakin/vision/stereo_tracker.hpp"

namespace cgakin {

StereoTrack StereoCentroidTracker::update(const cv::Mat& left, const cv::Mat& right) {
  StereoTrack out;
  out.left = left_.update(left);
  out.right = right_.update(right);
  if (!out.left.found || !out.right.found) return out;
  const double uvl[2] = {out.left.u, out.left.v}, uvr[2] = {out.right.u, out.right.v};
  double xyz[3], gap;
  TriangulationStatus status;
  triangulate(rig_, uvl, uvr, 1, xyz, &gap, &status);
  out.status = status;
  out.gap = gap;
  if (status != TriangulationStatus::parallel) out.point = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  out.found = status == TriangulationStatus::ok;
  return out;
}

}  // namespace cgakin
