// The 7R SRS arm and its closed-form IK by spheres at an arm angle; see cgakin/ik/srs_arm.hpp.
#include "cgakin/ik/srs_arm.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "cgakin/geometry/entities.hpp"
#include "cgakin/geometry/versors.hpp"
#include "cgakin/ik/tolerances.hpp"
#include "cgakin/numeric/angles.hpp"
#include "arm6_checks.hpp"
#include "axis_rotations.hpp"
#include "srs_detail.hpp"

namespace cgakin {

namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

using ik_detail::rot_y;
using ik_detail::rot_z;

constexpr double deg = pi / 180.0;

}  // namespace

std::string srs_label(unsigned bits) {
  std::string s = (bits & srs_branch::shoulder_neg) ? "q2-" : "q2+";
  s += (bits & srs_branch::elbow_neg) ? "/q4-" : "/q4+";
  s += (bits & srs_branch::wrist_neg) ? "/q6-" : "/q6+";
  return s;
}

std::array<double, 7> SrsArm::iiwa_lower() noexcept {
  return {-170 * deg, -120 * deg, -170 * deg, -120 * deg, -170 * deg, -120 * deg, -175 * deg};
}
std::array<double, 7> SrsArm::iiwa_upper() noexcept {
  return {170 * deg, 120 * deg, 170 * deg, 120 * deg, 170 * deg, 120 * deg, 175 * deg};
}

SrsArm::SrsArm(SrsParameters p, std::array<double, 7> lower, std::array<double, 7> upper)
    : p_(p), lower_(lower), upper_(upper) {
  const double v[4] = {p.d_bs, p.d_se, p.d_ew, p.d_wf};
  for (double x : v)
    if (!std::isfinite(x)) throw std::invalid_argument("SrsArm: the four lengths must be finite");
  if (!(p.d_se > 0) || !(p.d_ew > 0))
    throw std::invalid_argument("SrsArm: d_se (upper arm) and d_ew (forearm) must be positive, got " +
                                std::to_string(p.d_se) + " and " + std::to_string(p.d_ew));
  for (int i = 0; i < 7; ++i)
    if (!std::isfinite(lower[i]) || !std::isfinite(upper[i]) || lower[i] > upper[i])
      throw std::invalid_argument("SrsArm: joint " + std::to_string(i + 1) + " limits must be finite with lower <= upper");
  size_ = std::abs(p.d_bs) + p.d_se + p.d_ew + std::abs(p.d_wf);
}

void SrsArm::fk(const double q[7], double pose[16]) const noexcept {
  const Mat3 R03 = rot_z(std::cos(q[0]), std::sin(q[0])) * rot_y(std::cos(q[1]), std::sin(q[1])) *
                   rot_z(std::cos(q[2]), std::sin(q[2]));
  const Mat3 R04 = R03 * rot_y(std::cos(q[3]), -std::sin(q[3]));
  const Mat3 R = R04 * rot_z(std::cos(q[4]), std::sin(q[4])) * rot_y(std::cos(q[5]), std::sin(q[5])) *
                 rot_z(std::cos(q[6]), std::sin(q[6]));
  const Vec3 t = Vec3(0, 0, p_.d_bs) + p_.d_se * R03.col(2) + p_.d_ew * R04.col(2) + p_.d_wf * R.col(2);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) pose[4 * i + j] = R(i, j);
    pose[4 * i + 3] = t[i];
  }
  pose[12] = pose[13] = pose[14] = 0.0;
  pose[15] = 1.0;
}

Chain SrsArm::chain() const {
  const Vec3 ey(0, 1, 0), ez(0, 0, 1), S(0, 0, p_.d_bs), E = S + p_.d_se * ez, W = E + p_.d_ew * ez;
  const std::vector<LineBivector> lines = {line_bivector(Vec3::Zero(), ez), line_bivector(S, ey), line_bivector(S, ez),
                                           line_bivector(E, -ey), line_bivector(E, ez), line_bivector(W, ey),
                                           line_bivector(W, ez)};
  return chain_from_lines(lines, translator(W + p_.d_wf * ez), {}, {}, std::vector<double>(lower_.begin(), lower_.end()),
                          std::vector<double>(upper_.begin(), upper_.end()));
}

ElbowCircle SrsArm::elbow_circle(const double pose[16]) const {
  ik_detail::require_rigid_pose6(pose, "SrsArm.elbow_circle");
  const Vec3 W = Vec3(pose[3], pose[7], pose[11]) - p_.d_wf * Vec3(pose[2], pose[6], pose[10]);
  return srs_detail::circle_of(p_, W);
}

Multivector SrsArm::elbow_circle_entity(const double pose[16]) const {
  ik_detail::require_rigid_pose6(pose, "SrsArm.elbow_circle_entity");
  const Vec3 W = Vec3(pose[3], pose[7], pose[11]) - p_.d_wf * Vec3(pose[2], pose[6], pose[10]);
  const ElbowCircle c = srs_detail::circle_of(p_, W);
  if (!c.real)
    throw std::domain_error("SrsArm.elbow_circle_entity: the shoulder and wrist spheres do not meet (|W - S| = " +
                            std::to_string((W - Vec3(0, 0, p_.d_bs)).norm()) + ")");
  // z = S_s ^ S_w (eq 25): the meet of the sphere around the shoulder and the one around the wrist centre.
  return sphere(Vec3(0, 0, p_.d_bs), p_.d_se) ^ sphere(W, p_.d_ew);
}

double SrsArm::arm_angle(const double q[7]) const noexcept {
  const Mat3 R02 = rot_z(std::cos(q[0]), std::sin(q[0])) * rot_y(std::cos(q[1]), std::sin(q[1]));
  const Mat3 R04 = R02 * rot_z(std::cos(q[2]), std::sin(q[2])) * rot_y(std::cos(q[3]), -std::sin(q[3]));
  const Vec3 S(0, 0, p_.d_bs), E = S + p_.d_se * R02.col(2), W = E + p_.d_ew * R04.col(2);
  const ElbowCircle c = srs_detail::circle_of(p_, W);
  const Vec3 d = E - c.centre;
  if (!(c.radius > ik_tol::straight_forearm * size_)) return 0.0;
  return numeric::fast_atan2(d.dot(c.normal.cross(c.reference)), d.dot(c.reference));
}

// Steps 4 of the header comment for one elbow point E: both elbows (q4 signs), both shoulders
// (q2 signs), both wrists (q6 signs), the angles by one batch of atan2.
void SrsArm::solve_branches(const Mat3& R, const Vec3& W, const Vec3& E, SrsResult& out, bool& free_shoulder,
                            bool& free_wrist) const noexcept {
  const Vec3 S(0, 0, p_.d_bs);
  const Vec3 u1 = (E - S).normalized(), u2 = (W - E).normalized();
  srs_detail::Frames03 F = srs_detail::frames03(u1, u2);
  free_shoulder = F.rho <= ik_tol::straight_wrist;
  const int n_elbow = F.straight ? 1 : 2;
  // y / x of atan2: per elbow e, q1 q2 q3 q4 q5 q6 q7 (the + shoulder and + wrist ones).
  double ys[14], xs[14], a[14];
  bool wfree[2] = {false, false};
  for (int e = 0; e < n_elbow; ++e) {
    const Mat3& R03 = F.R03[e];
    double* y = ys + 7 * e;
    double* x = xs + 7 * e;
    if (free_shoulder) {  // axes 1 and 3 coincide: q1 = 0, q2 = 0 or pi, q3 carries the turn
      y[0] = 0, x[0] = 1, y[1] = 0, x[1] = R03(2, 2), y[2] = R03(1, 0), x[2] = R03(0, 0) * R03(2, 2);
    } else {
      y[0] = R03(1, 2), x[0] = R03(0, 2), y[1] = F.rho, x[1] = R03(2, 2), y[2] = R03(2, 1), x[2] = -R03(2, 0);
    }
    y[3] = F.s4[e], x[3] = F.c4;
    const Mat3 R04 = R03 * rot_y(F.c4, -F.s4[e]);
    const Mat3 M = R04.transpose() * R;  // = Rz(q5) Ry(q6) Rz(q7)
    const double s6 = std::hypot(M(0, 2), M(1, 2));
    wfree[e] = s6 <= ik_tol::straight_wrist * 1e2;
    if (wfree[e]) {  // axes 5 and 7 coincide: q5 = 0, q6 = 0 or pi, q7 the whole turn
      y[4] = 0, x[4] = 1, y[5] = 0, x[5] = M(2, 2), y[6] = M(1, 0), x[6] = M(2, 2) > 0 ? M(0, 0) : -M(0, 0);
    } else {
      y[4] = M(1, 2), x[4] = M(0, 2), y[5] = s6, x[5] = M(2, 2), y[6] = M(2, 1), x[6] = -M(2, 0);
    }
  }
  numeric::atan2_batch(ys, xs, a, 7 * n_elbow);
  for (int e = 0; e < n_elbow; ++e) {
    const double* g = a + 7 * e;
    free_wrist = free_wrist || wfree[e];
    for (int sh = 0; sh < (free_shoulder ? 1 : 2); ++sh)
      for (int w = 0; w < (wfree[e] ? 1 : 2); ++w) {
        auto& q = out.q[out.count];
        // The - shoulder: q1 + pi, -q2, q3 + pi (the same R03); the - wrist: q5 + pi, -q6, q7 + pi.
        q[0] = sh ? numeric::wrap_angle(g[0] + pi) : g[0];
        q[1] = sh ? -g[1] : g[1];
        q[2] = sh ? numeric::wrap_angle(g[2] + pi) : g[2];
        q[3] = g[3];
        q[4] = w ? numeric::wrap_angle(g[4] + pi) : g[4];
        q[5] = w ? -g[5] : g[5];
        q[6] = w ? numeric::wrap_angle(g[6] + pi) : g[6];
        for (int j : {1, 5})
          if (q[j] == -pi) q[j] = pi;
        out.branch[out.count] = (sh ? srs_branch::shoulder_neg : 0u) | (e ? srs_branch::elbow_neg : 0u) |
                                (w ? srs_branch::wrist_neg : 0u);
        out.within_limits[out.count] = ik_detail::within_limits_n<7>(q.data(), lower_, upper_);
        ++out.count;
      }
  }
}

void SrsArm::ik(const double pose[16], double psi, SrsResult& out) const {
  ik_detail::require_rigid_pose6(pose, "SrsArm.ik");
  if (!std::isfinite(psi)) throw std::invalid_argument("SrsArm.ik: the arm angle psi must be finite, got " + std::to_string(psi));
  out.count = 0;
  out.reach = Reach::unreachable;
  out.reason = ReachReason::none;
  // Step 1: the wrist centre W = p - d_wf a.  Step 2: the elbow circle of the two spheres.
  const Vec3 W = Vec3(pose[3], pose[7], pose[11]) - p_.d_wf * Vec3(pose[2], pose[6], pose[10]);
  const ElbowCircle c = srs_detail::circle_of(p_, W);
  if (!c.real) {
    out.reason = ReachReason::elbow_spheres_apart;
    return;
  }
  // Step 3: the elbow at psi on the circle.
  const Vec3 E = c.centre + c.radius * (std::cos(psi) * c.reference + std::sin(psi) * c.normal.cross(c.reference));
  Mat3 R;
  R << pose[0], pose[1], pose[2], pose[4], pose[5], pose[6], pose[8], pose[9], pose[10];
  bool free_shoulder = false, free_wrist = false;
  solve_branches(R, W, E, out, free_shoulder, free_wrist);
  const bool straight = !(c.radius > ik_tol::straight_forearm * size_);
  out.reach = (free_shoulder || free_wrist || straight) ? Reach::singular : Reach::finite;
  out.reason = straight          ? ReachReason::elbow_straight
               : free_shoulder   ? ReachReason::shoulder_axes_coincide
               : free_wrist      ? ReachReason::wrist_axes_coincide_7
               : c.reference_from_x ? ReachReason::arm_angle_reference_from_x
                                 : ReachReason::none;
}

}  // namespace cgakin
