// The ortho-parallel spherical-wrist 6R arm and its closed-form IK by spheres;
// see cgakin/ik/opw_arm.hpp.
#include "cgakin/ik/opw_arm.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cgakin/geometry/versors.hpp"
#include "cgakin/ik/tolerances.hpp"
#include "cgakin/numeric/angles.hpp"
#include "arm6_checks.hpp"
#include "axis_rotations.hpp"

namespace cgakin {

namespace {

using Mat3 = Eigen::Matrix3d;

using ik_detail::rot_y;
using ik_detail::rot_z;


}  // namespace

std::string opw_label(unsigned bits) {
  std::string s = (bits & opw_branch::back) ? "back" : "front";
  s += (bits & opw_branch::elbow_down) ? "/down" : "/up";
  s += (bits & opw_branch::wrist_neg) ? "/-" : "/+";
  return s;
}

std::array<double, 6> OpwArm::default_lower() noexcept { return {-pi, -pi, -pi, -pi, -pi, -pi}; }
std::array<double, 6> OpwArm::default_upper() noexcept { return {pi, pi, pi, pi, pi, pi}; }

OpwArm::OpwArm(OpwParameters p, std::array<double, 6> lower, std::array<double, 6> upper)
    : p_(p), lower_(lower), upper_(upper) {
  const double v[7] = {p.a1, p.a2, p.b, p.c1, p.c2, p.c3, p.c4};
  for (double x : v)
    if (!std::isfinite(x)) throw std::invalid_argument("OpwArm: the seven parameters must be finite");
  if (p.c2 == 0 || (p.a2 == 0 && p.c3 == 0))
    throw std::invalid_argument("OpwArm: c2 (the upper arm) and (a2, c3) (the forearm) must be non-zero");
  for (int i = 0; i < 6; ++i)
    if (!std::isfinite(lower[i]) || !std::isfinite(upper[i]) || lower[i] > upper[i])
      throw std::invalid_argument("OpwArm: joint " + std::to_string(i + 1) + " limits must be finite with lower <= upper");
  size_ = std::abs(p.a1) + std::abs(p.a2) + std::abs(p.b) + std::abs(p.c1) + std::abs(p.c2) + std::abs(p.c3) +
          std::abs(p.c4);
}

void OpwArm::fk(const double q[6], double pose[16]) const noexcept {
  const double c1 = std::cos(q[0]), s1 = std::sin(q[0]), c2 = std::cos(q[1]), s2 = std::sin(q[1]);
  const double c23 = std::cos(q[1] + q[2]), s23 = std::sin(q[1] + q[2]);
  const Mat3 R = rot_z(c1, s1) * rot_y(c23, s23) * rot_z(std::cos(q[3]), std::sin(q[3])) *
                 rot_y(std::cos(q[4]), std::sin(q[4])) * rot_z(std::cos(q[5]), std::sin(q[5]));
  // The wrist centre in the arm plane: joint 2, the upper arm, the forearm's offset (a2, c3).
  const double x = p_.a1 + p_.c2 * s2 + p_.a2 * c23 + p_.c3 * s23, z = p_.c1 + p_.c2 * c2 - p_.a2 * s23 + p_.c3 * c23;
  const Eigen::Vector3d c(c1 * x - s1 * p_.b, s1 * x + c1 * p_.b, z);
  const Eigen::Vector3d t = c + p_.c4 * R.col(2);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) pose[4 * i + j] = R(i, j);
    pose[4 * i + 3] = t[i];
  }
  pose[12] = pose[13] = pose[14] = 0.0;
  pose[15] = 1.0;
}

Chain OpwArm::chain() const {
  const Eigen::Vector3d ex(1, 0, 0), ey(0, 1, 0), ez(0, 0, 1);
  const Eigen::Vector3d w0(p_.a1 + p_.a2, p_.b, p_.c1 + p_.c2 + p_.c3);
  const std::vector<LineBivector> lines = {
      line_bivector(Eigen::Vector3d::Zero(), ez), line_bivector(Eigen::Vector3d(p_.a1, 0, p_.c1), ey),
      line_bivector(Eigen::Vector3d(p_.a1, 0, p_.c1 + p_.c2), ey), line_bivector(w0, ez),
      line_bivector(w0, ey), line_bivector(w0, ez)};
  return chain_from_lines(lines, translator(w0 + p_.c4 * ez), {}, {}, std::vector<double>(lower_.begin(), lower_.end()),
                          std::vector<double>(upper_.begin(), upper_.end()));
}

// The angles of one solve, gathered so that every atan2 runs in one branch-free batch
// (numeric::atan2_batch, as UrArm's): index 0-1 q1 of shoulder s; 2 + 5 k + {0..4} q2, q23,
// q5, q4, q6 of slot k = 2 s + e (shoulder, elbow), in the order the slots were found.
struct OpwAngles {
  static constexpr int n = 22;
  double y[n], x[n], a[n];
  int slots = 0;
  int shoulder[4] = {0, 0, 0, 0};
  unsigned bits[4] = {0, 0, 0, 0};
  bool free[4] = {false, false, false, false};  // the wrist axes 4 and 6 coincide
};

// Steps 3-4 of the header comment for one shoulder (c1, s1, rho): both elbows, both wrists;
// the answers' atan2 pairs go into A.
void OpwArm::solve_elbows(const double pose[16], double c1, double s1, double rho, int sh, OpwAngles& A,
                          bool& stretched, bool& free_wrist) const noexcept {
  const double* T = pose;
  const Eigen::Vector3d a(T[2], T[6], T[10]);
  const Eigen::Vector3d c = Eigen::Vector3d(T[3], T[7], T[11]) - p_.c4 * a;
  Mat3 R;
  R << T[0], T[1], T[2], T[4], T[5], T[6], T[8], T[9], T[10];
  // The arm plane: j2 = (a1, c1), the wrist centre (rho, cz); the elbow spheres c2 and k.
  const double dx = rho - p_.a1, dz = c.z() - p_.c1, s2 = dx * dx + dz * dz, s = std::sqrt(s2);
  const double k2 = p_.a2 * p_.a2 + p_.c3 * p_.c3, cg = (p_.c2 * p_.c2 + k2 - s2) / (2.0 * p_.c2 * std::sqrt(k2));
  constexpr double elbow_slack = 4e-15;  // rounding-level only: the elbow is ill-conditioned there (see ur_arm.cpp)
  if (!(s > 0) || std::abs(cg) > 1.0 + elbow_slack) return;
  const bool one = 1.0 - std::abs(cg) <= elbow_slack;
  stretched = stretched || one;
  const double alpha = (s2 + p_.c2 * p_.c2 - k2) / (2.0 * s), h = std::sqrt(std::max(0.0, p_.c2 * p_.c2 - alpha * alpha));
  A.y[sh] = s1, A.x[sh] = c1;
  // The forearm's offset angle phi3 = atan2(a2, c3) is a constant of the arm: its cos and sin.
  const double k = std::sqrt(k2), cf = p_.c3 / k, sf = p_.a2 / k;
  for (int e = 0; e < (one ? 1 : 2); ++e) {
    const int slot = A.slots++, b = 2 + 5 * slot;
    A.shoulder[slot] = sh;
    A.bits[slot] = (sh ? opw_branch::back : 0u) | (e ? opw_branch::elbow_down : 0u);
    const double sg = e ? -1.0 : 1.0;
    const double ex = p_.a1 + (alpha * dx - sg * h * dz) / s, ez = p_.c1 + (alpha * dz + sg * h * dx) / s;
    A.y[b] = ex - p_.a1, A.x[b] = ez - p_.c1;  // q2
    // q23 = atan2(fx, fz) - phi3 for the forearm (fx, fz) from the elbow to the wrist centre;
    // its cos and sin by the difference formula (no trig).
    const double fx = rho - ex, fz = c.z() - ez, fn = std::sqrt(fx * fx + fz * fz);
    const double c23 = (fz * cf + fx * sf) / fn, s23 = (fx * cf - fz * sf) / fn;
    A.y[b + 1] = s23, A.x[b + 1] = c23;
    const Mat3 M = (rot_z(c1, s1) * rot_y(c23, s23)).transpose() * R;  // = R_z(q4) R_y(q5) R_z(q6)
    const double s5abs = std::sqrt(M(0, 2) * M(0, 2) + M(1, 2) * M(1, 2)), c5 = M(2, 2);
    const bool free = s5abs <= ik_tol::straight_wrist * 1e2;
    free_wrist = free_wrist || free;
    A.free[slot] = free;
    if (free) {  // axes 4 and 6 coincide: q4 = 0, q5 = 0 or pi, q6 the whole turn about them
      A.y[b + 2] = 0.0, A.x[b + 2] = c5 > 0 ? 1.0 : -1.0;
      A.y[b + 3] = 0.0, A.x[b + 3] = 1.0;
      A.y[b + 4] = M(1, 0), A.x[b + 4] = c5 > 0 ? M(0, 0) : -M(0, 0);
    } else {  // the + wrist; the - wrist is (q4 + pi, -q5, q6 + pi)
      A.y[b + 2] = s5abs, A.x[b + 2] = c5;
      A.y[b + 3] = M(1, 2), A.x[b + 3] = M(0, 2);
      A.y[b + 4] = M(2, 1), A.x[b + 4] = -M(2, 0);
    }
  }
}

// The answers in slot order (shoulder, elbow, wrist) from the batch of angles.
void OpwArm::assemble(const OpwAngles& A, OpwResult& out) const noexcept {
  for (int k = 0; k < A.slots; ++k) {
    const double* g = A.a + 2 + 5 * k;
    const double q1 = A.a[A.shoulder[k]], q2 = g[0], q23 = g[1], q5 = g[2], q4 = g[3], q6 = g[4];
    for (int w = 0; w < (A.free[k] ? 1 : 2); ++w) {
      auto& q = out.q[out.count];
      q = {numeric::wrap_angle(q1), numeric::wrap_angle(q2), numeric::wrap_angle(q23 - q2),
           numeric::wrap_angle(w ? q4 + pi : q4), w ? -q5 : q5, numeric::wrap_angle(w ? q6 + pi : q6)};
      if (q[4] == -pi) q[4] = pi;
      out.branch[out.count] = A.bits[k] | (w ? opw_branch::wrist_neg : 0u);
      out.within_limits[out.count] = ik_detail::within_limits6(q.data(), lower_, upper_);
      ++out.count;
    }
  }
}

void OpwArm::ik(const double pose[16], OpwResult& out) const {
  ik_detail::require_rigid_pose6(pose, "OpwArm.ik");
  out.count = 0;
  out.reach = Reach::unreachable;
  out.reason = ReachReason::none;
  // Step 1: the wrist centre c = p - c4 a.
  const double cx = pose[3] - p_.c4 * pose[2], cy = pose[7] - p_.c4 * pose[6];
  // Step 2: the shoulder point pair: rho = +-sqrt(r^2 - b^2), the planes tangent to the cylinder |b|.
  const double r2 = cx * cx + cy * cy, w2 = r2 - p_.b * p_.b;
  const double pair_tol = 3e-8 * std::max(std::abs(p_.b), ik_tol::on_axis_rel * 1e4 * size_);
  if (w2 < -pair_tol * pair_tol) {
    out.reason = ReachReason::wrist_inside_shoulder_cylinder;
    return;
  }
  const double w = std::sqrt(std::max(0.0, w2));
  const bool on_axis = r2 <= pair_tol * pair_tol;  // b = 0 and c on the base axis: q1 free (the representative 0)
  const bool one_shoulder = w <= pair_tol;
  bool stretched = false, free_wrist = false;
  OpwAngles A;
  for (int i = 0; i < OpwAngles::n; ++i) A.y[i] = 0.0, A.x[i] = 1.0;
  for (int sh = 0; sh < (one_shoulder ? 1 : 2); ++sh) {
    const double rho = sh ? -w : w;
    const double c1 = on_axis ? 1.0 : (rho * cx + p_.b * cy) / r2, s1 = on_axis ? 0.0 : (rho * cy - p_.b * cx) / r2;
    solve_elbows(pose, c1, s1, rho, sh, A, stretched, free_wrist);
  }
  numeric::atan2_batch(A.y, A.x, A.a, 2 + 5 * A.slots);
  assemble(A, out);
  if (out.count == 0) {
    out.reason = ReachReason::elbow_beyond_reach;
    return;
  }
  out.reach = (on_axis || free_wrist) ? Reach::singular : (one_shoulder || stretched) ? Reach::tangent : Reach::finite;
  out.reason = on_axis          ? ReachReason::wrist_centre_on_base_axis
               : free_wrist     ? ReachReason::wrist_axes_coincide
               : one_shoulder   ? ReachReason::touches_shoulder_cylinder
               : stretched      ? ReachReason::arm_stretched
                                : ReachReason::none;
}

}  // namespace cgakin
