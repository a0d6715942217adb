// The UR-type 6R arm and its closed-form IK by spheres; see cgakin/ik/ur_arm.hpp.
#include "cgakin/ik/ur_arm.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cgakin/ik/tolerances.hpp"
#include "cgakin/numeric/angles.hpp"
#include "arm6_checks.hpp"
#include "cgakin/kinematics/dh.hpp"

namespace cgakin {

namespace {

using Mat4 = Eigen::Matrix<double, 4, 4, Eigen::RowMajor>;

/// A_i = Rz(q) Tz(d) Tx(a) Rx(alpha) with cos/sin of alpha given (alpha in {0, +-pi/2}).
Mat4 dh(double q, double d, double a, double ca, double sa) noexcept {
  const double c = std::cos(q), s = std::sin(q);
  Mat4 A;
  A << c, -s * ca, s * sa, a * c,  //
      s, c * ca, -c * sa, a * s,   //
      0, sa, ca, d,                //
      0, 0, 0, 1;
  return A;
}

double wrap(double x) noexcept { return numeric::wrap_angle(x); }

// cos / sin of alpha_i of the UR table.
constexpr double kCa[6] = {0, 1, 1, 0, 0, 1};
constexpr double kSa[6] = {1, 0, 0, 1, -1, 0};


}  // namespace

std::string ur_label(unsigned bits) {
  std::string s = (bits & ur_branch::shoulder) ? "right" : "left";
  s += (bits & ur_branch::wrist_neg) ? "/down" : "/up";
  s += (bits & ur_branch::elbow_down) ? "/down" : "/up";
  return s;
}

UrParameters UrArm::ur3() noexcept { return {0.1519, -0.24365, -0.21325, 0.11235, 0.08535, 0.0819}; }
UrParameters UrArm::ur5() noexcept { return {0.089159, -0.425, -0.39225, 0.10915, 0.09465, 0.0823}; }
UrParameters UrArm::ur10() noexcept { return {0.1273, -0.612, -0.5723, 0.163941, 0.1157, 0.0922}; }
UrParameters UrArm::ur3e() noexcept { return {0.15185, -0.24355, -0.2132, 0.13105, 0.08535, 0.0921}; }
UrParameters UrArm::ur5e() noexcept { return {0.1625, -0.425, -0.3922, 0.1333, 0.0997, 0.0996}; }
UrParameters UrArm::ur10e() noexcept { return {0.1807, -0.6127, -0.57155, 0.17415, 0.11985, 0.11655}; }
std::array<double, 6> UrArm::default_lower() noexcept { return {-2 * pi, -2 * pi, -2 * pi, -2 * pi, -2 * pi, -2 * pi}; }
std::array<double, 6> UrArm::default_upper() noexcept { return {2 * pi, 2 * pi, 2 * pi, 2 * pi, 2 * pi, 2 * pi}; }

UrArm::UrArm(UrParameters p, std::array<double, 6> lower, std::array<double, 6> upper)
    : p_(p), lower_(lower), upper_(upper) {
  const double v[6] = {p.d1, p.a2, p.a3, p.d4, p.d5, p.d6};
  for (double x : v)
    if (!std::isfinite(x)) throw std::invalid_argument("UrArm: the DH lengths must be finite");
  if (p.a2 == 0 || p.a3 == 0)
    throw std::invalid_argument("UrArm: a2 and a3 (the upper arm and forearm) must be non-zero, got " +
                                std::to_string(p.a2) + ", " + std::to_string(p.a3));
  for (int i = 0; i < 6; ++i)
    if (!std::isfinite(lower[i]) || !std::isfinite(upper[i]) || lower[i] > upper[i])
      throw std::invalid_argument("UrArm: joint " + std::to_string(i + 1) + " limits must be finite with lower <= upper");
  size_ = std::abs(p.d1) + std::abs(p.a2) + std::abs(p.a3) + std::abs(p.d4) + std::abs(p.d5) + std::abs(p.d6);
}

void UrArm::fk(const double q[6], double pose[16]) const noexcept {
  const double d[6] = {p_.d1, 0, 0, p_.d4, p_.d5, p_.d6}, a[6] = {0, p_.a2, p_.a3, 0, 0, 0};
  Mat4 T = dh(q[0], d[0], a[0], kCa[0], kSa[0]);
  for (int i = 1; i < 6; ++i) T = T * dh(q[i], d[i], a[i], kCa[i], kSa[i]);
  Eigen::Map<Mat4> out(pose);
  out = T;
}

Chain UrArm::chain() const {
  const double d[6] = {p_.d1, 0, 0, p_.d4, p_.d5, p_.d6}, a[6] = {0, p_.a2, p_.a3, 0, 0, 0};
  const double alpha[6] = {pi / 2, 0, 0, pi / 2, -pi / 2, 0};
  std::vector<DHRow> rows(6);
  for (int i = 0; i < 6; ++i) {
    rows[i].a = a[i], rows[i].alpha = alpha[i], rows[i].d = d[i];
    rows[i].lower = lower_[i], rows[i].upper = upper_[i];
  }
  return chain_from_dh(rows, DHConvention::standard);
}

// The angles of one solve, gathered so that every atan2 runs in one branch-free
// batch (numeric::atan2_batch): the octant branches of a scalar atan2 mispredict
// on every pose.  Index 0-1: q1 of shoulder s; 2 + 4k + {0, 1, 2, 3}: q5, q6,
// q2 + q3 + q4 and |q3| of wrist k = 2 s + w; 18 + slot: q2 of slot 4 s + 2 w + e.
struct UrAngles {
  static constexpr int n = 26;
  double y[n], x[n], a[n];
  bool wrist[4] = {false, false, false, false};  // wrist k has an elbow
  bool one_elbow[4] = {false, false, false, false};
  bool free[2] = {false, false};  // shoulder s is at the wrist singularity
  double q3sign[8] = {1, -1, 1, -1, 1, -1, 1, -1};
};

// Steps 3-4 of the header comment for one shoulder (c1, s1 = cos, sin q1): both
// wrists, both elbows.  Every rotation is carried as its (cos, sin) pair; the
// answers' atan2 pairs go into A (above).
void UrArm::solve_shoulder(const double pose[16], double c1, double s1, int sh, UrAngles& A,
                           bool& stretched) const noexcept {
  const Eigen::Map<const Mat4> T(pose);
  const Eigen::Vector3d n = T.block<3, 1>(0, 0), sv = T.block<3, 1>(0, 1), a = T.block<3, 1>(0, 2);
  const Eigen::Vector3d p5 = T.block<3, 1>(0, 3) - p_.d6 * a;
  const Eigen::Vector3d z1(s1, -c1, 0.0), x1(c1, s1, 0.0);
  A.y[sh] = s1, A.x[sh] = c1;
  // Row 3 of R_16 = z_1^T R = (s5 c6, -s5 s6, c5): |sin q5| from the flange's x and y
  // axes on z_1 (accurate near 0, where sqrt(1 - c5^2) is not).
  const double zn = z1.dot(n), zs = z1.dot(sv);
  const double c5 = std::clamp(z1.dot(a), -1.0, 1.0);
  const double s5abs = std::sqrt(zn * zn + zs * zs);  // unit axes: no overflow to guard against
  const bool free = s5abs <= ik_tol::straight_wrist * 1e2;  // sin q5 below 1e-10: the wrist singularity
  A.free[sh] = free;
  const double a2 = p_.a2, a3 = p_.a3;
  for (int w = 0; w < (free ? 1 : 2); ++w) {
    const int k = 2 * sh + w, b = 2 + 4 * k;
    const double s5 = free ? 0.0 : (w ? -s5abs : s5abs);
    // Axis 5 (z_4) is normal to z_1 and to the tool axis: z_1 x a = s5 z_4; at the
    // singularity the representative q6 = 0 puts x_4 = c5 n.
    const Eigen::Vector3d z4 = free ? Eigen::Vector3d(c5 * n.cross(z1)) : Eigen::Vector3d(z1.cross(a) / s5);
    const Eigen::Vector3d x4 = z1.cross(z4);
    const Eigen::Vector3d p4 = p5 - p_.d5 * z4;  // joint 4's point, on the arm plane
    const double x = x1.dot(p4), y = p4.z() - p_.d1;
    // The elbow: spheres |a2| around joint 2 (the frame-1 origin) and |a3| around p4, in the arm plane.
    const double c3raw = (x * x + y * y - a2 * a2 - a3 * a3) / (2.0 * a2 * a3);
    // Near the touching spheres q3 = acos(c3) is ill-conditioned (a singularity:
    // q3 moves as the square root of the pose); only rounding-level departures
    // (a few ulps of 1) are taken as the double point.
    constexpr double elbow_slack = 4e-15;
    if (std::abs(c3raw) > 1.0 + elbow_slack) continue;
    const double c3 = std::clamp(c3raw, -1.0, 1.0);
    A.wrist[k] = true;
    A.one_elbow[k] = 1.0 - std::abs(c3raw) <= elbow_slack;
    stretched = stretched || A.one_elbow[k];
    const double s3abs = std::sqrt(std::max(0.0, (1.0 - c3) * (1.0 + c3)));
    A.y[b] = s5, A.x[b] = c5;
    A.y[b + 1] = free ? 0.0 : -zs / s5, A.x[b + 1] = free ? 1.0 : zn / s5;
    A.y[b + 2] = x4.z(), A.x[b + 2] = x4.dot(x1);
    A.y[b + 3] = s3abs, A.x[b + 3] = c3;
    for (int e = 0; e < 2; ++e) {
      const double k1 = a2 + a3 * c3, k2 = a3 * (e ? -s3abs : s3abs);  // q2 = atan2(y, x) - atan2(k2, k1)
      A.y[18 + 2 * k + e] = y * k1 - x * k2, A.x[18 + 2 * k + e] = x * k1 + y * k2;
    }
  }
}

// The answers in slot order (shoulder, wrist, elbow) from the batch of angles.
void UrArm::assemble(const UrAngles& A, UrResult& out) const noexcept {
  for (int k = 0; k < 4; ++k) {
    if (!A.wrist[k]) continue;
    const int b = 2 + 4 * k;
    for (int e = 0; e < (A.one_elbow[k] ? 1 : 2); ++e) {
      const double q2 = A.a[18 + 2 * k + e], q3 = A.q3sign[e] * A.a[b + 3];
      auto& q = out.q[out.count];
      q = {wrap(A.a[k / 2]), wrap(q2), wrap(q3), wrap(A.a[b + 2] - q2 - q3), wrap(A.a[b]), wrap(A.a[b + 1])};
      out.branch[out.count] = ((k / 2) ? ur_branch::shoulder : 0u) | ((k & 1) ? ur_branch::wrist_neg : 0u) |
                              (e ? ur_branch::elbow_down : 0u);
      out.within_limits[out.count] = ik_detail::within_limits6(q.data(), lower_, upper_);
      ++out.count;
    }
  }
}

void UrArm::ik(const double pose[16], UrResult& out) const {
  ik_detail::require_rigid_pose6(pose, "UrArm.ik");
  out.count = 0;
  out.reach = Reach::unreachable;
  out.reason = ReachReason::none;
  // Step 1: the wrist point p5 = p - d6 a.
  const double p5x = pose[3] - p_.d6 * pose[2], p5y = pose[7] - p_.d6 * pose[6];
  // Step 2: the shoulder point pair.  w = sqrt(r^2 - d4^2) is half the pair's
  // separation (the distance of p5 from the tangent plane's touching line), and
  // q1 = phi + atan2(d4, +-w) (= phi + asin(d4 / r), phi + pi - asin(d4 / r); phi the azimuth of p5),
  // well conditioned up to the double point w = 0.
  const double w2 = p5x * p5x + p5y * p5y - p_.d4 * p_.d4;
  // w2 carries the rounding of the squares (~eps d4^2), so w is known to ~sqrt(eps) d4.
  const double pair_tol = 3e-8 * std::abs(p_.d4);
  if (w2 < -pair_tol * pair_tol) {
    out.reason = ReachReason::wrist_inside_shoulder_cylinder;
    return;
  }
  const double w = std::sqrt(std::max(0.0, w2));
  const bool one_shoulder = w <= pair_tol;
  // q1 = phi + atan2(d4, +-w): (cos, sin) of the sum from (p5x, p5y) / r and (+-w, d4) / r.
  const double r2 = p5x * p5x + p5y * p5y;
  bool stretched = false;
  UrAngles A;
  for (int i = 0; i < UrAngles::n; ++i) A.y[i] = 0.0, A.x[i] = 1.0;
  if (r2 > 0) {
    solve_shoulder(pose, (p5x * w - p5y * p_.d4) / r2, (p5y * w + p5x * p_.d4) / r2, 0, A, stretched);
    if (!one_shoulder) solve_shoulder(pose, (-p5x * w - p5y * p_.d4) / r2, (-p5y * w + p5x * p_.d4) / r2, 1, A, stretched);
  }
  numeric::atan2_batch(A.y, A.x, A.a, UrAngles::n);
  assemble(A, out);
  const bool free6 = A.free[0] || (!one_shoulder && A.free[1]);
  if (out.count == 0) {
    out.reason = ReachReason::elbow_beyond_reach;
    return;
  }
  out.reach = free6 ? Reach::singular : Reach::finite;
  out.reason = free6 ? ReachReason::wrist_free_theta6
               : one_shoulder ? ReachReason::touches_shoulder_cylinder
               : stretched    ? ReachReason::arm_stretched
                              : ReachReason::none;
  if (one_shoulder || stretched) out.reach = free6 ? Reach::singular : Reach::tangent;
}

}  // namespace cgakin
