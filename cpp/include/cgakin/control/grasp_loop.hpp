// One iteration of the grasp loop of section 10 on stereo images (Figs. 29-32),
// without rendering: the C++ core of cgakin.sim.GraspLoop.
//
//   frames (left, right) at the joints q
//   -> corners x1..x4 near the object prior's projections and the gripper's markers near
//      their predictions from the encoders (fk(q)), triangulated (grasp_measurement.hpp)
//   -> the object estimate (the held object, below)
//   -> the grasping circle z_t (155-158) of x1..x4 and the gripper circle z_h (159-161)
//      of the gripper pose fitted to the markers (centre p_h, axis its z, radius rho)
//   -> GraspController::step (162-172 and Arm5 IK)
//   -> the joint command q' and the rates (q' - q) / dt that reach it in one period.
//
// What the loop knows and what it sees.  Known (GraspLoopModel): the arm and the
// controller, the arm's base in the head frame (hand-eye calibration), the object
// model (the box's half size and a coarse prior of its pose), the marker layout in the
// tool frame.  Seen: the corners and the markers; the circles and the error motor are
// built from the triangulated points alone.  The rig (the cameras' poses at the head's
// joints) is given with every frame.
//
// The held object (hold_object, the default): the object is still, so its estimate is
// the mean of its clean measurements -- all four corners found and passing the checks of
// grasp_measurement.hpp (an absolute corner strength, rays that meet, a rigid fit to the
// box model: GraspMeasurement::corners is found), and no predicted marker within clear_px
// of a prior corner's projection in either image (a corner next to the gripper may be
// hidden or pulled by it).  Corners that fail the checks (the box absent or hidden, floor
// texture, noise, a distractor's corner) are lost, never averaged in.  A step whose corners
// are lost or crowded uses that mean (object_held).
//
// Statuses (never exceptions): moving, converged, unreachable (the controller's), lost --
// a marker not found or not triangulated, or no object estimate yet (which feature, in
// which view, is in the measurement's GraspMissing; why the corners were lost in its
// verdict, grasp_corner_reason); a lost step commands no motion.
// Bad input throws std::invalid_argument naming the value: frames of another type or
// size than the rig's cameras, non-finite joints, a non-rigid pose, a degenerate marker
// layout, options out of range.
//
// Model/Data split: GraspLoopModel is immutable and may be shared; GraspLoopData holds
// the state of one loop (the chosen corners, the held object, the scratch of the corner
// detector).  grasp_loop_step allocates nothing once the scratch has grown (OpenCV's
// corner detector keeps its own working memory).
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(6, control);

#include <Eigen/Core>
#include <array>
#include <limits>

#include <opencv2/core.hpp>

#include "cgakin/control/grasp.hpp"
#include "cgakin/control/grasp_controller.hpp"
#include "cgakin/control/grasp_measurement.hpp"
#include "cgakin/vision/stereo_rig.hpp"

namespace cgakin {

/// Settings of the grasp loop (lengths in the model's units; pixels are pixels).
struct GraspLoopOptions {
  double rho = 0.03;               ///< radius of both circles (the gripper's half aperture)
  double dt = 0.1;                 ///< control period (s): rates = (q' - q) / dt
  double clear_px = 15.0;          ///< a prior corner this close to a predicted marker is not clean
  bool hold_object = true;         ///< use the mean of the clean object measurements
  double rigid_tolerance = 1e-9;   ///< |R^T R - I| and |det R - 1| of the given poses
  GraspImageOptions image;         ///< the measurement's gates and detector settings
};

/// The status of one loop step.
enum class GraspLoopStatus : int {
  moving = 0,       ///< a step towards the grasping circle was commanded
  converged = 1,    ///< the measured circles coincide within the controller's tolerances
  unreachable = 2,  ///< no IK branch reaches even the shortest step: no motion
  lost = 3          ///< a marker or the object was not seen (see the measurement): no motion
};
/// "moving", "converged", "unreachable", "lost".
[[nodiscard]] const char* grasp_loop_status_name(GraspLoopStatus s) noexcept;

/// The constant part of a grasp loop (see the header comment).
class GraspLoopModel {
 public:
  /// head_from_arm: the arm's base in the head (rig) frame; box_half and box_prior (4x4, head
  /// frame): the object model; markers_in_tool: the marker layout (rows, tool frame of
  /// Arm5::fk).  Throws std::invalid_argument for a non-rigid or non-finite pose, box_half
  /// <= 0, collinear or non-finite markers, or options out of range.
  GraspLoopModel(GraspController controller, const Eigen::Matrix4d& head_from_arm, double box_half,
                 const Eigen::Matrix4d& box_prior, const std::array<Eigen::Vector3d, 3>& markers_in_tool,
                 GraspLoopOptions options = {});

  /// The controller (and through it the arm).
  [[nodiscard]] const GraspController& controller() const noexcept { return controller_; }
  /// The poses given and the inverse used to map triangulated points into the arm's frame.
  [[nodiscard]] const Eigen::Matrix4d& head_from_arm() const noexcept { return head_from_arm_; }
  [[nodiscard]] const Eigen::Matrix4d& arm_from_head() const noexcept { return arm_from_head_; }
  [[nodiscard]] const Eigen::Matrix4d& box_prior() const noexcept { return box_prior_; }
  /// The object model's half size and its prior corners (head frame, box_corners order).
  [[nodiscard]] double box_half() const noexcept { return box_half_; }
  [[nodiscard]] const std::array<Eigen::Vector3d, 8>& prior_corners() const noexcept { return prior_corners_; }
  /// The marker layout in the tool frame.
  [[nodiscard]] const std::array<Eigen::Vector3d, 3>& markers_in_tool() const noexcept { return markers_in_tool_; }
  /// The options.
  [[nodiscard]] const GraspLoopOptions& options() const noexcept { return options_; }

 private:
  GraspController controller_;
  Eigen::Matrix4d head_from_arm_, arm_from_head_, box_prior_;
  double box_half_;
  std::array<Eigen::Vector3d, 8> prior_corners_;
  std::array<Eigen::Vector3d, 3> markers_in_tool_;
  GraspLoopOptions options_;
};

/// The state of one grasp loop (see the header comment).
struct GraspLoopData {
  bool corners_chosen = false;         ///< x1..x4 are chosen at the first step
  std::array<int, 4> corner_index{};   ///< into box_corners: x1, x2, x3, x4
  std::array<Eigen::Vector3d, 4> x_sum{};  ///< sum of the clean object measurements (arm frame)
  int x_count = 0;                     ///< how many
  GraspScratch scratch;                ///< the measurement's working memory
  /// Forget the chosen corners and the held object.
  void reset() noexcept {
    corners_chosen = false;
    x_count = 0;
  }
};

/// One iteration's result.
struct GraspLoopStep {
  GraspLoopStatus status = GraspLoopStatus::lost;  ///< see GraspLoopStatus
  GraspMeasurement measurement;  ///< what the frames gave
  bool object_held = false;      ///< the held object's estimate was used (corners hidden or crowded)
  bool circles = false;          ///< z_t, z_h and control are set (status is not lost)
  Multivector z_t;               ///< the grasping circle (158) of the object estimate, IPNS
  Multivector z_h;               ///< the gripper circle (161) of the measured gripper pose, IPNS
  GraspStep control;             ///< the controller's step (162-172 and the IK)
  double distance = std::numeric_limits<double>::quiet_NaN();  ///< |c_t - c_h| measured (NaN if lost)
  double angle = std::numeric_limits<double>::quiet_NaN();     ///< angle of the axes measured (NaN if lost)
  std::array<double, 5> q{};          ///< the joints given
  std::array<double, 5> q_command{};  ///< the joints commanded (= q unless moving)
  std::array<double, 5> rates{};      ///< (q_command - q) / dt (zero unless moving)
};

/// One iteration (see the header comment) from the frames `left`, `right` (CV_8UC1 of the
/// rig's image sizes) taken by `rig` at the arm's joints q.  Throws std::invalid_argument
/// for bad frames or non-finite q; every other outcome is a status.
void grasp_loop_step(const GraspLoopModel& model, GraspLoopData& data, const StereoRig& rig, const cv::Mat& left,
                     const cv::Mat& right, const std::array<double, 5>& q, GraspLoopStep& out);

/// A model and its data: the loop as one object.
class GraspLoop {
 public:
  /// The loop of `model`, fresh state.
  explicit GraspLoop(GraspLoopModel model) : model_(std::move(model)) {}
  /// One iteration (grasp_loop_step).
  [[nodiscard]] GraspLoopStep step(const StereoRig& rig, const cv::Mat& left, const cv::Mat& right,
                                   const std::array<double, 5>& q) {
    GraspLoopStep s;
    grasp_loop_step(model_, data_, rig, left, right, q, s);
    return s;
  }
  /// Forget the chosen corners and the held object.
  void reset() noexcept { data_.reset(); }
  /// The model.
  [[nodiscard]] const GraspLoopModel& model() const noexcept { return model_; }
  /// The state (read, or written to restore a saved loop).
  [[nodiscard]] const GraspLoopData& data() const noexcept { return data_; }
  [[nodiscard]] GraspLoopData& data() noexcept { return data_; }

 private:
  GraspLoopModel model_;
  GraspLoopData data_;
};

}  // namespace cgakin
