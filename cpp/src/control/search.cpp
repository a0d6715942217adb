// The spiral search; see cgakin/control/search.hpp.
#include "cgakin/control/search.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cgakin/control/pan_tilt_controller.hpp"

namespace cgakin {

namespace {

constexpr double two_pi = 6.283185307179586;

void check_positive(double x, const char* what) {
  if (!std::isfinite(x) || !(x > 0))
    throw std::invalid_argument(std::string("SpiralSearch: ") + what + " must be a finite value > 0, got " +
                                std::to_string(x));
}

void check_finite2(const double v[2], const char* what) {
  if (!std::isfinite(v[0]) || !std::isfinite(v[1]))
    throw std::invalid_argument(std::string("SpiralSearch: ") + what + " contains NaN or infinity");
}

// s(theta) / a: the arc length of r = a theta from 0 to theta, over a.
double arc_over_a(double th) noexcept { return 0.5 * (th * std::sqrt(1.0 + th * th) + std::asinh(th)); }

}  // namespace

double SpiralSearch::inscribed_half_angle(const Camera& camera) noexcept {
  const cv::Matx33d& K = camera.K();
  const cv::Size sz = camera.image_size();
  const double cx = K(0, 2), cy = K(1, 2);
  const double hx = std::min(cx + 0.5, sz.width - 0.5 - cx), hy = std::min(cy + 0.5, sz.height - 0.5 - cy);
  return std::atan(std::min(hx / K(0, 0), hy / K(1, 1)));
}

SpiralSearch::SpiralSearch(const StereoHead& head, SearchOptions options) : opt_(options) {
  if (std::isnan(opt_.pitch)) opt_.pitch = inscribed_half_angle(head.camera());
  check_positive(opt_.speed, "speed");
  check_positive(opt_.pitch, "pitch");
  check_positive(opt_.gain, "gain");
  check_positive(opt_.max_rate[0], "max_rate[0]");
  check_positive(opt_.max_rate[1], "max_rate[1]");
  lower_ = head.pan_tilt().lower();
  upper_ = head.pan_tilt().upper();
  a_ = opt_.pitch / two_pi;
}

double SpiralSearch::theta_at(double s) const noexcept {
  // Newton on arc_over_a(theta) = s / a; d/dtheta = sqrt(1 + theta^2).  The
  // start sqrt(2 s/a) is the large-theta asymptote (s ~ a theta^2 / 2) and is
  // above the root, where the arc is convex: the iteration decreases monotonically.
  const double target = s / a_;
  if (!(target > 0)) return 0.0;
  double th = std::sqrt(2.0 * target) + 1.0;
  for (int i = 0; i < 40; ++i) {
    const double step = (arc_over_a(th) - target) / std::sqrt(1.0 + th * th);
    th -= step;
    if (std::abs(step) <= 1e-14 * (1.0 + th)) break;
  }
  return std::max(th, 0.0);
}

SearchReference SpiralSearch::reference(const double centre[2], double t) const {
  check_finite2(centre, "centre");
  if (!std::isfinite(t) || t < 0)
    throw std::invalid_argument("SpiralSearch: t must be a finite time >= 0, got " + std::to_string(t));
  SearchReference r;
  const double th = theta_at(opt_.speed * t);
  const double c = std::cos(th), s = std::sin(th);
  r.radius = a_ * th;
  // dq/dtheta = a (cos - theta sin, sin + theta cos), |dq/dtheta| = a sqrt(1 + theta^2):
  // at the speed v, qdot = v (dq/dtheta) / |dq/dtheta|.
  const double inv = opt_.speed / std::sqrt(1.0 + th * th);
  const double d[2] = {(c - th * s) * inv, (s + th * c) * inv};
  const double raw[2] = {r.radius * c, r.radius * s};
  for (int i = 0; i < 2; ++i) {
    const double ci = std::clamp(centre[i], lower_[i], upper_[i]);
    const double qi = ci + raw[i];
    r.q[i] = std::clamp(qi, lower_[i], upper_[i]);
    r.qdot[i] = (qi < lower_[i] || qi > upper_[i]) ? 0.0 : d[i];
  }
  return r;
}

double SpiralSearch::coverage_time(const double centre[2]) const {
  check_finite2(centre, "centre");
  double R = 0;
  for (int corner = 0; corner < 4; ++corner) {
    const double cp = (corner & 1) ? upper_[0] : lower_[0], ct = (corner & 2) ? upper_[1] : lower_[1];
    R = std::max(R, std::hypot(cp - std::clamp(centre[0], lower_[0], upper_[0]),
                               ct - std::clamp(centre[1], lower_[1], upper_[1])));
  }
  // A point at radius rho from c, in the direction phi, is within pitch/2 of a
  // crossing of the ray phi once the spiral has passed radius rho + pitch/2 in
  // that direction; one more turn passes every direction: a theta >= R + 1.5 pitch.
  return a_ * arc_over_a((R + 1.5 * opt_.pitch) / a_) / opt_.speed;
}

Eigen::Vector2d SpiralSearch::rates(const double centre[2], double t, const double q[2], double dt, bool* saturated,
                                    bool* limited) const {
  check_finite2(q, "q");
  if (!std::isfinite(dt) || !(dt > 0))
    throw std::invalid_argument("SpiralSearch: dt must be a finite time > 0, got " + std::to_string(dt));
  const SearchReference r = reference(centre, t);
  Eigen::Vector2d u = r.qdot + opt_.gain * (r.q - Eigen::Vector2d(q[0], q[1]));
  bool sat = false, lim = false;
  limit_rates(q, 2, dt, opt_.max_rate.data(), lower_.data(), upper_.data(), u.data(), sat, lim);
  if (saturated) *saturated = sat;
  if (limited) *limited = lim;
  return u;
}

}  // namespace cgakin
