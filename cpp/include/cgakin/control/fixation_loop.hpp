// One iteration of the closed loop of section 9.5 without rendering: track the
// target in both frames (the background-subtracted centroid, eqs 149-152),
// triangulate it from the head's rig at q (eqs 153-154, section 8.1), and take
// one controller step (sections 9.2-9.3).
//
// Moving background: the paper resets the trackers when the camera moves
// ("reset N to 0", section 9.5).  With reset_on_motion (the default) the
// trackers are reset whenever the previous iteration commanded a non-zero
// pan or tilt rate; while they rebuild their background they find no target
// and the controller holds.  This is the paper's policy; the simulator layer
// may replace the trackers.
//
// Acquisition (cgakin/control/acquisition.hpp).  Beyond section 9.5 the loop
// turns towards a target that one camera sees (the 3-DOF law on the point of
// that camera's ray at the prior distance) and searches for one that neither
// sees (the spiral of cgakin/control/search.hpp), with the phase in the step.
// A frame whose tracker has no background yet (the first after a reset) is
// no measurement: a dropped frame.  The search needs a tracker that sees on a
// moving head: the `level` background; the running mean, reset at every
// motion, sees nothing while the head scans.
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(6, control);

#include <opencv2/core.hpp>

#include "cgakin/control/acquisition.hpp"
#include "cgakin/control/pan_tilt_controller.hpp"
#include "cgakin/vision/centroid_tracker.hpp"
#include "cgakin/vision/triangulation.hpp"

namespace cgakin {

/// Options of FixationLoop: the trackers' settings (as CentroidTracker), the reset policy and the acquisition.
struct FixationLoopOptions {
  int n = 10;               ///< frames in the trackers' background (CentroidTracker)
  double threshold = 20.0;  ///< grey levels
  double min_mass = 2000.0;  ///< mass below which a frame has no target (CentroidTracker)
  bool reset_on_motion = true;  ///< reset the trackers after a step that moved the head (section 9.5)
  CentroidBackground background = CentroidBackground::running_mean;  ///< the trackers' background model
  double level = 0.0;  ///< grey level of the `level` background (0..255)
  AcquisitionOptions acquisition;  ///< one camera, search, coasting, hand-over (header comment)
};

/// What one FixationLoop::iterate saw and did.
struct FixationStep {
  Centroid left, right;  ///< the centroid in each frame
  bool found = false;  ///< both centroids found and the rays meet in front of both cameras
  Eigen::Vector3d target = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());  ///< triangulated
  double gap = std::numeric_limits<double>::quiet_NaN();  ///< common perpendicular of the rays
  TriangulationStatus triangulation = TriangulationStatus::parallel;  ///< parallel also when a centroid is missing
  ControlResult control;  ///< the command: the controller step, or the search (status searching)
  bool reset = false;  ///< the trackers were reset before these frames
  AcquisitionPhase phase = AcquisitionPhase::holding;  ///< the loop's phase this frame
};

/// One closed-loop iteration of section 9.5 (see the header comment): trackers, triangulation, controller.
class FixationLoop {
 public:
  /// Two trackers with the options' settings; the controller's head gives the rig at each q.
  /// Throws std::invalid_argument for tracker options out of range (as CentroidTracker)
  /// or acquisition options out of range (as Acquisition).
  explicit FixationLoop(PanTiltController controller, FixationLoopOptions options = {});
  /// Track, triangulate at q = (pan, tilt, depth), step.  Throws as the
  /// controller and the trackers do (bad q, dt, frame sizes or types).
  FixationStep iterate(const cv::Mat& left, const cv::Mat& right, const double q[3], double dt);
  /// Forget the trackers' background and the acquisition's state (phase, search, prior distance).
  void reset() noexcept;
  /// The controller each iteration steps.
  [[nodiscard]] const PanTiltController& controller() const noexcept { return controller_; }
  /// The phases' state (the prior distance, the search's clock and centre).
  [[nodiscard]] const Acquisition& acquisition() const noexcept { return acquisition_; }

 private:
  void command(const FixationStep& s, const StereoRig& rig, const double q[3], double dt, ControlResult& out);
  PanTiltController controller_;
  FixationLoopOptions opt_;
  CentroidTracker left_, right_;
  Acquisition acquisition_;
  bool moved_ = false;
};

}  // namespace cgakin
