// One iteration of the grasp loop on images; see cgakin/control/grasp_loop.hpp.
#include "cgakin/control/grasp_loop.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace cgakin {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// Rigid: finite, last row (0, 0, 0, 1), R^T R = I and det R = +1 within tol.
void check_rigid(const Eigen::Matrix4d& T, const char* what, double tol) {
  if (!T.allFinite()) throw std::invalid_argument(std::string(what) + ": expected a finite 4x4 pose, got NaN or infinity");
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const double row = (T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff();
  const double orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double det = std::abs(R.determinant() - 1.0);
  if (row > tol || orth > tol || det > tol) {
    std::ostringstream msg;
    msg << what << ": expected a rigid pose (last row 0 0 0 1, R^T R = I, det R = +1 within " << tol
        << "), got deviations " << row << ", " << orth << ", " << det;
    throw std::invalid_argument(msg.str());
  }
}

void check_options(const GraspLoopOptions& o) {
  auto bad = [](const char* name, const char* expected, double v) {
    throw std::invalid_argument(std::string("GraspLoopOptions.") + name + ": expected " + expected + ", got " +
                                std::to_string(v));
  };
  if (!(std::isfinite(o.rho) && o.rho > 0)) bad("rho", "a finite radius > 0", o.rho);
  if (!(std::isfinite(o.dt) && o.dt > 0)) bad("dt", "a finite period > 0 (s)", o.dt);
  if (!(std::isfinite(o.clear_px) && o.clear_px >= 0)) bad("clear_px", "finite pixels >= 0", o.clear_px);
  if (!(std::isfinite(o.rigid_tolerance) && o.rigid_tolerance > 0)) bad("rigid_tolerance", "a finite value > 0", o.rigid_tolerance);
  const GraspImageOptions& m = o.image;
  if (!(std::isfinite(m.gate_px) && m.gate_px > 0)) bad("image.gate_px", "finite pixels > 0", m.gate_px);
  if (!(std::isfinite(m.roi_px) && m.roi_px >= 0)) bad("image.roi_px", "finite pixels >= 0", m.roi_px);
  if (!(std::isfinite(m.window_px) && m.window_px >= 0)) bad("image.window_px", "finite pixels >= 0", m.window_px);
  if (!(std::isfinite(m.marker_level) && m.marker_level >= 0 && m.marker_level < 255))
    bad("image.marker_level", "a grey level in [0, 255)", m.marker_level);
  if (!(std::isfinite(m.min_corner_strength) && m.min_corner_strength >= 0))
    bad("image.min_corner_strength", "a finite (grey level / px)^2 >= 0", m.min_corner_strength);
  if (!(std::isfinite(m.max_ray_gap_px) && m.max_ray_gap_px > 0)) bad("image.max_ray_gap_px", "finite pixels > 0", m.max_ray_gap_px);
  if (!(std::isfinite(m.model_px) && m.model_px > 0)) bad("image.model_px", "finite pixels of disparity > 0", m.model_px);
  if (m.corners.max_corners < 1) bad("image.corners.max_corners", "at least 1", m.corners.max_corners);
  if (!(m.corners.quality > 0 && m.corners.quality < 1)) bad("image.corners.quality", "0 < quality < 1", m.corners.quality);
  if (!(m.corners.min_distance >= 0)) bad("image.corners.min_distance", "pixels >= 0", m.corners.min_distance);
  if (m.corners.block_size < 1) bad("image.corners.block_size", "at least 1", m.corners.block_size);
  if (m.corners.subpix_window < 0) bad("image.corners.subpix_window", "at least 0", m.corners.subpix_window);
}

void check_markers(const std::array<Eigen::Vector3d, 3>& m) {
  for (const Eigen::Vector3d& p : m)
    if (!p.allFinite()) throw std::invalid_argument("markers_in_tool: expected finite points, got NaN or infinity");
  const Eigen::Vector3d a = m[1] - m[0], b = m[2] - m[0];
  if (!(a.cross(b).norm() > 1e-9 * std::max(a.squaredNorm(), b.squaredNorm())))
    throw std::invalid_argument("markers_in_tool: expected three non-collinear markers (they fix the gripper's pose)");
}

// No predicted marker within clear_px of a prior corner's projection in either image
// (pairs that do not project are skipped).
bool clear_of_gripper(const StereoRig& rig, const std::array<Eigen::Vector3d, 4>& corners,
                      const std::array<Eigen::Vector3d, 3>& markers, double clear_px) noexcept {
  for (const Camera* cam : {&rig.left(), &rig.right()}) {
    Eigen::Vector2d pc[4], pm[3];
    for (int i = 0; i < 4; ++i) cam->project(corners[i].data(), 1, pc[i].data());
    for (int j = 0; j < 3; ++j) cam->project(markers[j].data(), 1, pm[j].data());
    for (const Eigen::Vector2d& c : pc)
      for (const Eigen::Vector2d& m : pm)
        if ((c - m).norm() < clear_px) return false;
  }
  return true;
}

// The object estimate of this step (the held object of the header comment); NaN if none.
std::array<Eigen::Vector3d, 4> object_estimate(const GraspLoopOptions& o, GraspLoopData& data, bool clean,
                                               const GraspMeasurement& m, bool& held) noexcept {
  if (clean) {
    for (int i = 0; i < 4; ++i) data.x_sum[i] = m.x[i] + (data.x_count ? data.x_sum[i] : Eigen::Vector3d::Zero());
    ++data.x_count;
  }
  std::array<Eigen::Vector3d, 4> x = m.x;
  held = false;
  if (o.hold_object && data.x_count) {
    for (int i = 0; i < 4; ++i) x[i] = data.x_sum[i] / data.x_count;
    held = !clean;
  } else if (!clean) {
    x.fill(Eigen::Vector3d::Constant(nan));
  }
  return x;
}

}  // namespace

const char* grasp_loop_status_name(GraspLoopStatus s) noexcept {
  switch (s) {
    case GraspLoopStatus::moving: return "moving";
    case GraspLoopStatus::converged: return "converged";
    case GraspLoopStatus::unreachable: return "unreachable";
    case GraspLoopStatus::lost: return "lost";
  }
  return "unknown";
}

GraspLoopModel::GraspLoopModel(GraspController controller, const Eigen::Matrix4d& head_from_arm, double box_half,
                               const Eigen::Matrix4d& box_prior, const std::array<Eigen::Vector3d, 3>& markers_in_tool,
                               GraspLoopOptions options)
    : controller_(std::move(controller)),
      head_from_arm_(head_from_arm),
      arm_from_head_(Eigen::Matrix4d::Identity()),
      box_prior_(box_prior),
      box_half_(box_half),
      markers_in_tool_(markers_in_tool),
      options_(options) {
  check_options(options_);
  check_rigid(head_from_arm_, "head_from_arm", options_.rigid_tolerance);
  check_rigid(box_prior_, "box_prior", options_.rigid_tolerance);
  if (!(std::isfinite(box_half_) && box_half_ > 0))
    throw std::invalid_argument("box_half: expected a finite half size > 0, got " + std::to_string(box_half_));
  check_markers(markers_in_tool_);
  const Eigen::Matrix3d Rt = head_from_arm_.topLeftCorner<3, 3>().transpose();
  arm_from_head_.topLeftCorner<3, 3>() = Rt;
  arm_from_head_.topRightCorner<3, 1>() = -Rt * head_from_arm_.topRightCorner<3, 1>();
  prior_corners_ = box_corners(box_prior_, box_half_);
}

void grasp_loop_step(const GraspLoopModel& model, GraspLoopData& data, const StereoRig& rig, const cv::Mat& left,
                     const cv::Mat& right, const std::array<double, 5>& q, GraspLoopStep& out) {
  for (int i = 0; i < 5; ++i)
    if (!std::isfinite(q[i]))
      throw std::invalid_argument("q: expected 5 finite joint angles (rad), got NaN or infinity at entry " + std::to_string(i));
  check_grey_frame(left, rig.left().image_size(), "left");  // before any state changes
  check_grey_frame(right, rig.right().image_size(), "right");
  const GraspLoopOptions& o = model.options();
  if (!data.corners_chosen) {
    data.corner_index = grasp_corner_indices(model.prior_corners(), rig.left().center());
    data.corners_chosen = true;
  }
  std::array<Eigen::Vector3d, 4> prior;
  for (int i = 0; i < 4; ++i) prior[i] = model.prior_corners()[data.corner_index[i]];
  double fk[16];
  model.controller().arm().fk(q.data(), fk);
  const Eigen::Matrix4d G = model.head_from_arm() * Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(fk);
  std::array<Eigen::Vector3d, 3> predicted;  // where the encoders say the markers are
  for (int i = 0; i < 3; ++i) predicted[i] = G.topLeftCorner<3, 3>() * model.markers_in_tool()[i] + G.topRightCorner<3, 1>();
  GraspMeasurement& m = out.measurement;
  grasp_measure(rig, left, right, model.arm_from_head(), prior, predicted, model.markers_in_tool(), o.image,
                data.scratch, m);
  out.q = out.q_command = q;
  out.rates.fill(0.0);
  out.status = GraspLoopStatus::lost;
  out.circles = false;
  out.distance = out.angle = nan;
  const bool clean = m.corners_found() && clear_of_gripper(rig, prior, predicted, o.clear_px);
  const std::array<Eigen::Vector3d, 4> x = object_estimate(o, data, clean, m, out.object_held);
  bool object = true;
  for (const Eigen::Vector3d& p : x) object = object && p.allFinite();
  if (!m.markers_found() || !object) return;
  GraspingCircle g;
  try {
    g = grasping_circle(x[0], x[1], x[2], x[3]);  // (155)-(158)
  } catch (const std::invalid_argument&) {  // collinear base corners or no height: no circle
    for (int i = 0; i < 4; ++i) m.missing.set(GraspFeature(i), GraspView::geometry);
    return;
  }
  const Eigen::Vector3d p = m.gripper.topRightCorner<3, 1>();
  const GripperCircle h = gripper_circle(p, p + o.rho * m.gripper.col(0).head<3>(), p + o.rho * m.gripper.col(1).head<3>(),
                                         o.rho);  // (159)-(161): axis the gripper's z
  out.z_t = g.z_t;
  out.z_h = h.z_h;
  out.circles = true;
  out.control = model.controller().step(h.z_h, g.z_t, q);  // (162)-(172) and the IK
  out.distance = out.control.error.distance;
  out.angle = out.control.error.angle;
  out.status = static_cast<GraspLoopStatus>(static_cast<int>(out.control.status));
  if (out.control.status == GraspStatus::moving) {
    out.q_command = out.control.q;
    for (int i = 0; i < 5; ++i) out.rates[i] = (out.q_command[i] - q[i]) / o.dt;  // reach q' in one period
  }
}

}  // namespace cgakin
