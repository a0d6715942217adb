// One closed-loop iteration (section 9.5) with acquisition; see cgakin/control/fixation_loop.hpp.
#include "cgakin/control/fixation_loop.hpp"

namespace cgakin {

FixationLoop::FixationLoop(PanTiltController controller, FixationLoopOptions options)
    : controller_(std::move(controller)),
      opt_(options),
      left_(options.n, options.threshold, options.min_mass, CentroidWeighting::mask, options.background, options.level),
      right_(options.n, options.threshold, options.min_mass, CentroidWeighting::mask, options.background,
             options.level),
      acquisition_(controller_.head(), options.acquisition) {}

void FixationLoop::reset() noexcept {
  left_.reset();
  right_.reset();
  moved_ = false;
  acquisition_.reset();
}

void FixationLoop::command(const FixationStep& s, const StereoRig& rig, const double q[3], double dt,
                           ControlResult& out) {
  switch (s.phase) {
    case AcquisitionPhase::tracking:
      out = controller_.step(q, &s.target, dt);
      acquisition_.set_distance((s.target - 0.5 * (rig.left().center() + rig.right().center())).norm());
      break;
    case AcquisitionPhase::acquiring: {
      const bool use_left = s.left.found;  // both found but not triangulated: the left camera's ray
      const double uv[2] = {use_left ? s.left.u : s.right.u, use_left ? s.left.v : s.right.v};
      const Eigen::Vector3d p = acquisition_.ray_target(rig, use_left ? 0 : 1, uv);
      out = controller_.step(q, &p, dt);
      break;
    }
    case AcquisitionPhase::searching: {
      out = controller_.step(q, nullptr, dt);  // checks q and dt
      const Eigen::Vector2d u = acquisition_.search_rates(q, dt);
      out.rates = Eigen::Vector3d(u[0], u[1], 0.0);
      out.status = ControlStatus::searching;
      break;
    }
    default:
      out = controller_.step(q, nullptr, dt);  // no_target; coasting repeats the last command below
  }
  acquisition_.command(out.rates.data(), 3, q, dt);
}

FixationStep FixationLoop::iterate(const cv::Mat& left, const cv::Mat& right, const double q[3], double dt) {
  FixationStep s;
  if (opt_.reset_on_motion && moved_) {
    left_.reset();
    right_.reset();
    s.reset = true;
  }
  // The first frame after a reset only builds the running mean: no measurement.
  const bool no_background = opt_.background == CentroidBackground::running_mean &&
                             (left_.frames_in_background() == 0 || right_.frames_in_background() == 0);
  s.left = left_.update(left);    // (149)-(152)
  s.right = right_.update(right);
  const StereoRig rig = controller_.head().rig(q);
  if (s.left.found && s.right.found) {
    const double uvl[2] = {s.left.u, s.left.v}, uvr[2] = {s.right.u, s.right.v};
    double xyz[3];
    triangulate(rig, uvl, uvr, 1, xyz, &s.gap, &s.triangulation);  // (153)-(154)
    s.target = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
    s.found = s.triangulation == TriangulationStatus::ok;
  }
  s.phase = acquisition_.update(Sighting{s.left.found, s.right.found, s.found, no_background && !s.found}, q);
  command(s, rig, q, dt, s.control);
  moved_ = s.control.rates[0] != 0.0 || s.control.rates[1] != 0.0;
  return s;
}

}  // namespace cgakin
