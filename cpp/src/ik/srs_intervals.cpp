// The arm-angle intervals that an SRS arm's joint limits allow; see cgakin/ik/srs_arm.hpp.
//
// Why in closed form: turning the elbow by psi about the line SW turns the whole
// upper arm and forearm about it, so R03(psi) = Rot(u, psi) R03(0) (S and W stay), and
// by Rodrigues' formula Rot(u, psi) = (I + [u]^2) + sin psi [u] - cos psi [u]^2: every
// entry of R03 and of the wrist's M = Ry(q4) R03^T R is a sin psi + b cos psi + c
// (Shimizu et al., IEEE T-RO 2008, eqs 14-22, in matrix form).  A joint meets a limit l
// where
//   q2, q6 (the pivots, cos q = R_22):  R_22(psi) - cos l = 0;
//   q1, q3, q5, q7 (tan q = y / x):     x(psi) sin l - y(psi) cos l = 0;
// each a sin psi + b cos psi + c = 0, solved exactly.  The pivots' crossings of cos = +-1
// (where q1/q3 or q5/q7 jump by pi) are boundaries too.  These roots (a superset: q = l + pi
// and q = -l also solve them) cut the circle into arcs, and the IK at each arc's midpoint
// says which branches are within the limits there.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

#include "cgakin/ik/srs_arm.hpp"
#include "cgakin/numeric/angles.hpp"
#include "arm6_checks.hpp"
#include "srs_detail.hpp"

namespace cgakin {

namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

/// The coefficients of a sin psi + b cos psi + c of every entry of a matrix.
struct LinearForm {
  Mat3 a, b, c;
  [[nodiscard]] Eigen::Vector3d entry(int i, int j) const { return {a(i, j), b(i, j), c(i, j)}; }
};

Mat3 skew(const Vec3& u) {
  Mat3 K;
  K << 0, -u.z(), u.y(), u.z(), 0, -u.x(), -u.y(), u.x(), 0;
  return K;
}

/// Roots in (-pi, pi] of f . (sin psi, cos psi, 1) = 0, appended to out.
void roots(const Eigen::Vector3d& f, double scale, std::vector<double>& out) {
  const double r = std::hypot(f[0], f[1]);
  if (!(r > 1e-14 * scale) || std::abs(f[2]) > r) return;  // constant in psi, or never zero
  const double phi = std::atan2(f[1], f[0]), s = std::asin(std::clamp(-f[2] / r, -1.0, 1.0));
  out.push_back(numeric::wrap_angle(s - phi));
  out.push_back(numeric::wrap_angle(pi - s - phi));
}

/// The boundary candidates of one elbow's joints 1-3 (from R03) or 5-7 (from M): the limits
/// lo[k], hi[k] of the pivot (middle) and the two hinges around it.
void joint_roots(const LinearForm& F, const double lo[3], const double hi[3], std::vector<double>& out) {
  const double scale = 1.0;
  for (double l : {lo[1], hi[1]}) roots(F.entry(2, 2) - Eigen::Vector3d(0, 0, std::cos(l)), scale, out);
  for (double one : {1.0, -1.0}) roots(F.entry(2, 2) - Eigen::Vector3d(0, 0, one), scale, out);
  for (double l : {lo[0], hi[0]}) roots(F.entry(0, 2) * std::sin(l) - F.entry(1, 2) * std::cos(l), scale, out);
  for (double l : {lo[2], hi[2]}) roots(-F.entry(2, 0) * std::sin(l) - F.entry(2, 1) * std::cos(l), scale, out);
}

/// Appends the arc [a, b] (a <= b, within [-pi, pi]) to a sorted list, merging a touching end.
void append_arc(std::vector<std::array<double, 2>>& v, double a, double b) {
  if (!v.empty() && std::abs(v.back()[1] - a) <= 1e-15)
    v.back()[1] = b;
  else
    v.push_back({a, b});
}

}  // namespace

std::vector<ArmAngleIntervals> SrsArm::arm_angle_intervals(const double pose[16]) const {
  ik_detail::require_rigid_pose6(pose, "SrsArm.arm_angle_intervals");
  const Vec3 W = Vec3(pose[3], pose[7], pose[11]) - p_.d_wf * Vec3(pose[2], pose[6], pose[10]);
  const ElbowCircle c = srs_detail::circle_of(p_, W);
  if (!c.real) throw std::domain_error("SrsArm.arm_angle_intervals: the pose is unreachable (the shoulder and wrist "
                                       "spheres do not meet)");
  std::vector<double> cuts;
  if (c.radius > ik_tol::straight_forearm * size_) {
    Mat3 R;
    R << pose[0], pose[1], pose[2], pose[4], pose[5], pose[6], pose[8], pose[9], pose[10];
    const Vec3 S(0, 0, p_.d_bs), E0 = c.centre + c.radius * c.reference;
    const srs_detail::Frames03 F = srs_detail::frames03((E0 - S).normalized(), (W - E0).normalized());
    const Mat3 K = skew(c.normal), K2 = K * K;
    const double lo_s[3] = {lower_[0], lower_[1], lower_[2]}, hi_s[3] = {upper_[0], upper_[1], upper_[2]};
    const double lo_w[3] = {lower_[4], lower_[5], lower_[6]}, hi_w[3] = {upper_[4], upper_[5], upper_[6]};
    for (int e = 0; e < 2; ++e) {
      const Mat3& R0 = F.R03[e];
      const LinearForm R03{K * R0, -K2 * R0, (Mat3::Identity() + K2) * R0};
      Mat3 Ry4;  // Ry(q4) = Ry(-q4)^T
      Ry4 << F.c4, 0, F.s4[e], 0, 1, 0, -F.s4[e], 0, F.c4;
      const LinearForm M{Ry4 * R03.a.transpose() * R, Ry4 * R03.b.transpose() * R, Ry4 * R03.c.transpose() * R};
      joint_roots(R03, lo_s, hi_s, cuts);
      joint_roots(M, lo_w, hi_w, cuts);
    }
  }
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end(), [](double x, double y) { return y - x <= 1e-15; }), cuts.end());
  // The arcs between consecutive cuts (and across +-pi), each tested at its midpoint.
  std::vector<ArmAngleIntervals> out(srs_branch::slots);
  for (int b = 0; b < srs_branch::slots; ++b) out[b].branch = static_cast<unsigned>(b);
  const int n = static_cast<int>(cuts.size());
  std::vector<std::array<double, 2>> arcs;
  if (n == 0) {
    arcs.push_back({-pi, pi});
  } else {
    arcs.push_back({-pi, cuts[0]});
    for (int k = 0; k + 1 < n; ++k) arcs.push_back({cuts[k], cuts[k + 1]});
    arcs.push_back({cuts[n - 1], pi});
  }
  SrsResult r;
  for (const auto& arc : arcs) {
    if (!(arc[1] > arc[0])) continue;
    // The first and last arcs are one arc across +-pi: test them at its true midpoint.
    double mid = 0.5 * (arc[0] + arc[1]);
    if (n > 0 && (arc[0] == -pi || arc[1] == pi)) mid = numeric::wrap_angle(0.5 * (cuts[n - 1] + cuts[0] + 2 * pi));
    ik(pose, mid, r);
    for (int k = 0; k < r.count; ++k)
      if (r.within_limits[k]) append_arc(out[r.branch[k]].intervals, arc[0], arc[1]);
  }
  return out;
}

}  // namespace cgakin
