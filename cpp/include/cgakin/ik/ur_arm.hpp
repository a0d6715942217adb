// Closed-form inverse kinematics by spheres of a Universal-Robots-type 6R arm
// (UR3/5/10 and the e-series): three parallel middle axes and an offset wrist.
//
// Model: standard Denavit-Hartenberg (Universal Robots' published tables),
//   A_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i),  alpha = (pi/2, 0, 0, pi/2, -pi/2, 0),
//   a = (0, a2, a3, 0, 0, 0), d = (d1, 0, 0, d4, d5, d6),  T = A_1 ... A_6 (the tool flange).
// Joint i turns about z_{i-1}; axis 1 is the base z axis, axes 2, 3, 4 are
// parallel (along z_1 = (sin q1, -cos q1, 0)), axis 5 is perpendicular to
// them, axis 6 to axis 5.
//
// The construction, in the paper's entities (section 6; cf. eqs 78-85 of the 5-DOF arm):
//   1. The wrist point p5 = p - d6 a (a the tool's z axis): the centre of the
//      sphere of radius d6 around the flange, met with the tool line.
//   2. Shoulder (q1).  Axes 2-4 lie in planes perpendicular to z_1, and
//      p5 lies at the offset d4 along z_1 from the base axis: z_1 . p5 = d4.
//      The planes containing the base axis direction and tangent to the
//      cylinder of radius |d4| around it that pass through p5 are the two
//      points of a point pair: the meet of the circle of radius |d4| around
//      the base axis with the circle on the diameter from the axis to p5 (the
//      Thales circle), in the plane z = p5_z.  q1 = phi + asin(d4 / r) or
//      phi + pi - asin(d4 / r) with r, phi the polar coordinates of p5.
//      Imaginary (r < |d4|): unreachable; a double point (r = |d4|): tangent.
//   3. Wrist (q5, q6).  The tool axis a against the shoulder normal z_1:
//      cos q5 = z_1 . a, the two signs of sin q5 the two wrists; q6 from the
//      flange's x and y axes on z_1: sin q5 cos q6 = z_1 . x, -sin q5 sin q6 = z_1 . y.
//      sin q5 = 0: axis 6 is parallel to axes 2-4 and q6 is free (verdict
//      singular, reason wrist_free_theta6; those branches carry the
//      representative q6 = 0, the other shoulder's branches are regular).
//   4. Elbow (q2, q3, q4).  Joint 4's point p4, known from step 3, and joint
//      2's point lie in the arm plane perpendicular to z_1; the elbow is the
//      meet of the sphere of radius |a2| around joint 2 with the sphere of
//      radius |a3| around p4, cut by the arm plane: a point pair (the paper's
//      P_n1 = S_1 ^ S_2 ^ pi_1, eq 85), the two elbows.  Then q2 and q3 from
//      the points, q4 = (q2 + q3 + q4) - q2 - q3 from the frame of joint 4.
//      No meet: unreachable (elbow_beyond_reach); touching spheres: the arm
//      stretched or folded (one elbow, arm_stretched).
// The spheres' meets are evaluated in closed Euclidean form (the same numbers
// as the conformal meets; tests check them against forward kinematics).
//
// Branches: 8 slots, bits shoulder (the second root of step 2), wrist_neg
// (sin q5 < 0), elbow_down (q3 < 0): slot = 4 shoulder + 2 wrist_neg + elbow_down.
// Angles are wrapped to (-pi, pi]; a joint range wider than 2 pi (UR's +-2 pi)
// admits q +- 2 pi as well, which is the same branch.
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(4, ik);

#include <array>
#include <string>

#include "cgakin/ik/reachability.hpp"
#include "cgakin/kinematics/chain.hpp"

namespace cgakin {

/// Bits of a UR branch label (see the header comment).
namespace ur_branch {
inline constexpr unsigned shoulder = 4u;    ///< the second root of the shoulder point pair
inline constexpr unsigned wrist_neg = 2u;   ///< sin q5 < 0
inline constexpr unsigned elbow_down = 1u;  ///< q3 < 0
inline constexpr int slots = 8;             ///< fixed branch slots of ik_batch: slot = the bits
}  // namespace ur_branch

/// "left/up/up" style label of UR branch bits (shoulder left|right / wrist up|down / elbow up|down).
[[nodiscard]] std::string ur_label(unsigned bits);

/// Standard DH lengths of a UR-type arm (see the header comment); a2, a3 negative for UR.
struct UrParameters {
  double d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915, d5 = 0.09465, d6 = 0.0823;  ///< UR5 (CB3)
};

/// Solutions of one UR IK call; fixed capacity, no allocation.
struct UrResult {
  static constexpr int max_solutions = 8;
  Reach reach = Reach::unreachable;
  ReachReason reason = ReachReason::none;
  int count = 0;
  std::array<std::array<double, 6>, max_solutions> q{};  ///< joint vectors (rad, wrapped to (-pi, pi])
  std::array<unsigned, max_solutions> branch{};          ///< ur_branch bits
  std::array<bool, max_solutions> within_limits{};       ///< all six angles (or q +- 2 pi) inside the limits
};

/// A UR-type 6R arm: parameters, forward kinematics, the closed-form IK by spheres.
class UrArm {
 public:
  /// UR's published DH tables (m): UR3, UR5, UR10 (CB3) and the e-series.
  [[nodiscard]] static UrParameters ur3() noexcept;
  [[nodiscard]] static UrParameters ur5() noexcept;
  [[nodiscard]] static UrParameters ur10() noexcept;
  [[nodiscard]] static UrParameters ur3e() noexcept;
  [[nodiscard]] static UrParameters ur5e() noexcept;
  [[nodiscard]] static UrParameters ur10e() noexcept;
  /// Default joint limits: [-2 pi, 2 pi] for every joint (UR's).
  [[nodiscard]] static std::array<double, 6> default_lower() noexcept;
  [[nodiscard]] static std::array<double, 6> default_upper() noexcept;

  /// Throws std::invalid_argument for non-finite lengths, a2 or a3 = 0 (d4 = 0 is
  /// allowed), lower > upper or non-finite limits.
  explicit UrArm(UrParameters p = {}, std::array<double, 6> lower = default_lower(),
                 std::array<double, 6> upper = default_upper());

  /// The DH lengths.
  [[nodiscard]] const UrParameters& parameters() const noexcept { return p_; }
  /// Lower joint limits (rad).
  [[nodiscard]] const std::array<double, 6>& lower() const noexcept { return lower_; }
  /// Upper joint limits (rad).
  [[nodiscard]] const std::array<double, 6>& upper() const noexcept { return upper_; }
  /// The sum of the link lengths (the scale of the tolerances).
  [[nodiscard]] double size() const noexcept { return size_; }

  /// The flange pose T = A_1 ... A_6 (row-major 4x4) at q.  q unchecked; allocation-free.
  void fk(const double q[6], double pose[16]) const noexcept;
  /// Every branch of the pose (row-major 4x4, rigid).  Throws std::invalid_argument
  /// for a non-finite or non-rigid pose.
  void ik(const double pose[16], UrResult& out) const;
  /// The arm as a kinematics-layer Chain (chain_from_dh of the table, with the limits).
  [[nodiscard]] Chain chain() const;

 private:
  void solve_shoulder(const double pose[16], double c1, double s1, int shoulder, struct UrAngles& angles,
                      bool& stretched) const noexcept;
  void assemble(const struct UrAngles& angles, UrResult& out) const noexcept;
  UrParameters p_;
  std::array<double, 6> lower_{}, upper_{};
  double size_ = 0;
};

}  // namespace cgakin
