// The phases of acquisition; see cgakin/control/acquisition.hpp.
#include "cgakin/control/acquisition.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "cgakin/control/pan_tilt_controller.hpp"

namespace cgakin {

const char* to_string(AcquisitionPhase p) noexcept {
  switch (p) {
    case AcquisitionPhase::tracking: return "tracking";
    case AcquisitionPhase::acquiring: return "acquiring";
    case AcquisitionPhase::searching: return "searching";
    case AcquisitionPhase::coasting: return "coasting";
    case AcquisitionPhase::holding: return "holding";
  }
  return "unknown";
}

namespace {

double resolved_prior(const StereoHead& head, double prior) {
  if (std::isnan(prior)) return 8.0 * head.size();
  if (!std::isfinite(prior) || !(prior > 0))
    throw std::invalid_argument("Acquisition: prior_distance must be a finite length > 0, got " +
                                std::to_string(prior));
  return prior;
}

}  // namespace

Acquisition::Acquisition(const StereoHead& head, AcquisitionOptions options)
    : search_(head, options.search_options), opt_(options) {
  if (opt_.coast < 0)
    throw std::invalid_argument("Acquisition: coast must be a number of frames >= 0, got " + std::to_string(opt_.coast));
  if (!std::isfinite(opt_.handover_time) || opt_.handover_time < 0)
    throw std::invalid_argument("Acquisition: handover_time must be a finite time >= 0, got " +
                                std::to_string(opt_.handover_time));
  opt_.prior_distance = resolved_prior(head, opt_.prior_distance);
  opt_.search_options = search_.options();
  lower_ = search_.lower();
  upper_ = search_.upper();
  distance_ = opt_.prior_distance;
}

bool Acquisition::law_phase(AcquisitionPhase p) const noexcept {
  return p == AcquisitionPhase::tracking || p == AcquisitionPhase::acquiring || p == AcquisitionPhase::searching;
}

AcquisitionPhase Acquisition::update(const Sighting& s, const double q[2]) {
  if (!std::isfinite(q[0]) || !std::isfinite(q[1]))
    throw std::invalid_argument("Acquisition: q contains NaN or infinity");
  const AcquisitionPhase prev = phase_;
  const bool can_coast = lost_ < opt_.coast && (prev == AcquisitionPhase::tracking ||
                                                prev == AcquisitionPhase::acquiring ||
                                                prev == AcquisitionPhase::coasting);
  AcquisitionPhase next;
  if (s.triangulated) {
    next = AcquisitionPhase::tracking;
  } else if (s.dropped) {
    next = prev == AcquisitionPhase::searching ? AcquisitionPhase::searching
           : can_coast                         ? AcquisitionPhase::coasting
                                               : AcquisitionPhase::holding;
  } else if (opt_.acquire && (s.left || s.right)) {
    next = AcquisitionPhase::acquiring;
  } else if (can_coast) {
    next = AcquisitionPhase::coasting;
  } else {
    next = opt_.search ? AcquisitionPhase::searching : AcquisitionPhase::holding;
  }
  lost_ = next == AcquisitionPhase::coasting ? lost_ + 1 : 0;
  if (next == AcquisitionPhase::searching && prev != AcquisitionPhase::searching) {
    centre_ = Eigen::Vector2d(q[0], q[1]);  // the spiral starts where the head is: no jump in the reference
    search_t_ = 0;
  } else if (next != AcquisitionPhase::searching) {
    search_t_ = 0;
  }
  // A change between the laws' phases fades in (header comment).  Coasting
  // continues the last law's command and hands back without a fade.
  if (next != prev && law_phase(next) && law_phase(prev)) fade_start_ = true;
  phase_ = next;
  return next;
}

Eigen::Vector2d Acquisition::search_rates(const double q[2], double dt) {
  const Eigen::Vector2d u = search_.rates(centre_.data(), search_t_, q, dt);
  search_t_ += dt;
  return u;
}

Eigen::Vector3d Acquisition::ray_target(const StereoRig& rig, int camera, const double uv[2]) const {
  if (camera != 0 && camera != 1)
    throw std::invalid_argument("Acquisition: camera must be 0 (left) or 1 (right), got " + std::to_string(camera));
  if (!std::isfinite(uv[0]) || !std::isfinite(uv[1]))
    throw std::invalid_argument("Acquisition: the pixel contains NaN or infinity");
  const Ray r = (camera == 0 ? rig.left() : rig.right()).ray(uv[0], uv[1]);
  return r.origin + distance_ * r.direction.normalized();
}

void Acquisition::set_distance(double distance) noexcept {
  if (std::isfinite(distance) && distance > 0) distance_ = distance;
}

void Acquisition::command(double* rates, int n, const double q[2], double dt) {
  if (n != 2 && n != 3) throw std::invalid_argument("Acquisition: command takes 2 or 3 rates, got " + std::to_string(n));
  if (!std::isfinite(q[0]) || !std::isfinite(q[1])) throw std::invalid_argument("Acquisition: q contains NaN or infinity");
  if (!std::isfinite(dt) || !(dt > 0))
    throw std::invalid_argument("Acquisition: dt must be a finite time > 0, got " + std::to_string(dt));
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(rates[i])) throw std::invalid_argument("Acquisition: the rates contain NaN or infinity");
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) u[i] = rates[i];
  if (phase_ == AcquisitionPhase::holding) {
    u.setZero();
    fade_n_ = 0;
  } else if (phase_ == AcquisitionPhase::coasting) {
    u = last_;
  } else {
    if (fade_start_) {
      delta_ = last_ - u;
      fade_n_ = opt_.handover_time > 0 ? static_cast<int>(std::ceil(opt_.handover_time / dt - 1e-9)) : 0;
      fade_j_ = 0;
    }
    if (fade_j_ < fade_n_) {
      u += delta_ * (static_cast<double>(fade_n_ - fade_j_) / (fade_n_ + 1));
      ++fade_j_;
    }
  }
  fade_start_ = false;
  {  // the joint limits over dt (no rate bound: the faded rates are within the laws' bounds)
    const double inf = std::numeric_limits<double>::infinity();
    const double max_rate[2] = {inf, inf};
    bool sat = false, lim = false;
    limit_rates(q, 2, dt, max_rate, lower_.data(), upper_.data(), u.data(), sat, lim);
  }
  last_ = u;
  for (int i = 0; i < n; ++i) rates[i] = u[i];
}

void Acquisition::reset() noexcept {
  phase_ = AcquisitionPhase::holding;
  distance_ = opt_.prior_distance;
  lost_ = 0;
  search_t_ = 0;
  centre_.setZero();
  last_.setZero();
  delta_.setZero();
  fade_start_ = false;
  fade_j_ = fade_n_ = 0;
}

}  // namespace cgakin
