// One closed-loop iteration (section 9.5); see cgakin/control/fixation_loop.hpp.
#include "cgakin/control/fixation_loop.hpp"

namespace cgakin {

FixationLoop::FixationLoop(PanTiltController controller, FixationLoopOptions options)
    : controller_(std::move(controller)),
      opt_(options),
      left_(options.n, options.threshold, options.min_mass),
      right_(options.n, options.threshold, options.min_mass) {}

void FixationLoop::reset() noexcept {
  left_.reset();
  right_.reset();
  moved_ = false;
}

FixationStep FixationLoop::iterate(const cv::Mat& left, const cv::Mat& right, const double q[3], double dt) {
  FixationStep s;
  if (opt_.reset_on_motion && moved_) {
    left_.reset();
    right_.reset();
    s.reset = true;
  }
  s.left = left_.update(left);    // (149)-(152)
  s.right = right_.update(right);
  if (s.left.found && s.right.found) {
    const StereoRig rig = controller_.head().rig(q);
    const double uvl[2] = {s.left.u, s.left.v}, uvr[2] = {s.right.u, s.right.v};
    double xyz[3];
    triangulate(rig, uvl, uvr, 1, xyz, &s.gap, &s.triangulation);  // (153)-(154)
    s.target = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
    s.found = s.triangulation == TriangulationStatus::ok;
  }
  s.control = controller_.step(q, s.found ? &s.target : nullptr, dt);
  moved_ = s.control.rates[0] != 0.0 || s.control.rates[1] != 0.0;
  return s;
}

}  // namespace cgakin
