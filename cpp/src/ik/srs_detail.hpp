// The pieces of the SRS construction shared by its IK and its arm-angle intervals
// (private to the ik layer; cgakin/ik/srs_arm.hpp has the construction).
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cgakin/ik/srs_arm.hpp"
#include "cgakin/ik/tolerances.hpp"

namespace cgakin::srs_detail {

/// Step 2: the circle z = S_s ^ S_w of the shoulder sphere (S, d_se) and the wrist sphere
/// (W, d_ew), in Euclidean terms: centre S + alpha u, radius h, and the reference v of psi.
/// Real when the cosine of the elbow angle (d_se^2 + d_ew^2 - L^2)/(2 d_se d_ew) is within
/// [-1, 1] up to rounding (4e-15: the elbow is ill-conditioned there, as for the UR arm).
inline ElbowCircle circle_of(const SrsParameters& p, const Eigen::Vector3d& W) noexcept {
  ElbowCircle c;
  const Eigen::Vector3d S(0, 0, p.d_bs), d = W - S;
  const double L = d.norm(), scale = p.d_se + p.d_ew;
  const double ce = (p.d_se * p.d_se + p.d_ew * p.d_ew - L * L) / (2.0 * p.d_se * p.d_ew);
  constexpr double elbow_slack = 4e-15;
  c.real = std::abs(ce) <= 1.0 + elbow_slack;
  const bool at_shoulder = L <= ik_tol::on_axis_rel * scale;  // W = S (d_se = d_ew): any direction is the axis
  c.normal = at_shoulder ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d(d / L);
  const double alpha = at_shoulder ? 0.0 : (L * L + p.d_se * p.d_se - p.d_ew * p.d_ew) / (2.0 * L);
  c.centre = S + alpha * c.normal;
  c.radius = std::sqrt(std::max(0.0, p.d_se * p.d_se - alpha * alpha));
  Eigen::Vector3d v = Eigen::Vector3d::UnitZ() - c.normal.z() * c.normal;
  c.reference_from_x = !(v.norm() > ik_tol::on_axis_rel * 1e3);
  if (c.reference_from_x) v = Eigen::Vector3d::UnitX() - c.normal.x() * c.normal;
  c.reference = v.normalized();
  return c;
}

/// The frame of joint 3 for both elbows, trig-free: z3 = u1 (the upper arm), the forearm
/// u2 = R03 Ry(-q4) e3 = -s4 x3 + c4 z3, so x3 = (c4 z3 - u2)/s4 with c4 = u1 . u2 and
/// s4 = +-|u1 x u2|; y3 = z3 x x3.  Straight arm (s4 = 0): x3 = Rz(q1) Ry(q2) e1 (q3 = 0).
struct Frames03 {
  Eigen::Matrix3d R03[2];
  double c4 = 1, s4[2] = {0, 0};
  double rho = 0;  ///< |u1 x e3|: sin q2 (0: the elbow on axis 1)
  bool straight = false;
};

inline Frames03 frames03(const Eigen::Vector3d& u1, const Eigen::Vector3d& u2) noexcept {
  Frames03 F;
  F.rho = std::hypot(u1.x(), u1.y());
  F.c4 = u1.dot(u2);
  const double s = u1.cross(u2).norm();
  F.straight = s <= ik_tol::straight_forearm;
  for (int e = 0; e < 2; ++e) {
    Eigen::Vector3d x3;
    if (F.straight) {
      x3 = F.rho > ik_tol::straight_wrist ? Eigen::Vector3d(u1.x() * u1.z() / F.rho, u1.y() * u1.z() / F.rho, -F.rho)
                                          : Eigen::Vector3d(u1.z() > 0 ? 1.0 : -1.0, 0, 0);
      F.s4[e] = 0;
    } else {
      F.s4[e] = e ? -s : s;
      x3 = (F.c4 * u1 - u2) / F.s4[e];
      // Rounding in c4 u1 - u2 grows by 1/s4 near the straight arm: make R03 orthonormal again,
      // or the angles read from it (q1 and q3 by 1/sin q2, q5 and q7 by 1/sin q6) disagree
      // with the matrix that the wrist was read from.
      x3 = (x3 - x3.dot(u1) * u1).normalized();
    }
    F.R03[e].col(0) = x3;
    F.R03[e].col(1) = u1.cross(x3);
    F.R03[e].col(2) = u1;
  }
  return F;
}

}  // namespace cgakin::srs_detail
