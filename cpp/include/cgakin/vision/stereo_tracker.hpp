// Stereo centroid tracking (paper section 9.5): the centroid of the moving
// target in both images, back-projected as the lines (153)-(154) and met
// (midpoint of the common perpendicular when they miss).
#pragma once

#include "cgakin/vision/centroid_tracker.hpp"
#include "cgakin/vision/triangulation.hpp"
#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(5, vision);

namespace cgakin {

struct StereoTrack {  ///< the centroids of one stereo frame and their triangulated point
  Centroid left, right;
  bool found = false;  ///< both centroids found and the rays meet in front of both cameras
  Eigen::Vector3d point = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double gap = std::numeric_limits<double>::quiet_NaN();  ///< length of the common perpendicular (m)
  TriangulationStatus status = TriangulationStatus::parallel;
};

class StereoCentroidTracker {  ///< a CentroidTracker per camera, the centroids triangulated
 public:
  /// The two trackers take the same options (see CentroidTracker).
  explicit StereoCentroidTracker(StereoRig rig, int n = 10, double threshold = 20.0, double min_mass = 2000.0,
                                 CentroidWeighting weighting = CentroidWeighting::mask,
                                 CentroidBackground background = CentroidBackground::running_mean, double level = 0.0)
      : rig_(std::move(rig)),
        left_(n, threshold, min_mass, weighting, background, level),
        right_(n, threshold, min_mass, weighting, background, level) {}
  StereoTrack update(const cv::Mat& left, const cv::Mat& right);
  void reset() noexcept {
    left_.reset();
    right_.reset();
  }
  [[nodiscard]] const StereoRig& rig() const noexcept { return rig_; }

 private:
  StereoRig rig_;
  CentroidTracker left_, right_;
};

}  // namespace cgakin
