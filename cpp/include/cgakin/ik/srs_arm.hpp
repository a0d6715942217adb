// Closed-form inverse kinematics by spheres of a 7R arm with a spherical shoulder
// and a spherical wrist (the "SRS" arms: KUKA LBR iiwa, and the like), for a
// given arm angle.
//
// Model (the iiwa's own convention, as KUKA's and Drake's URDFs of the iiwa 14
// have it; world z up, all joints zero = the arm upright):
//   axes 1, 3, 5, 7: z;  axes 2 and 6: y;  axis 4: -y;
//   the shoulder S = (0, 0, d_bs) where axes 1, 2, 3 meet, the elbow
//   E = S + d_se e3 on axis 4, the wrist centre W = E + d_ew e3 where axes 5, 6, 7
//   meet, the flange at W + d_wf e3 with the world's axes.
//   R = Rz(q1) Ry(q2) Rz(q3) Ry(-q4) Rz(q5) Ry(q6) Rz(q7).
//
// The construction (the paper's section 6 with one more joint):
//   1. The wrist centre W = p - d_wf a: the centre of the flange's sphere met
//      with the tool line.
//   2. The elbow circle: the meet of the shoulder sphere (centre S, radius d_se)
//      and the wrist sphere (centre W, radius d_ew), z = S_s ^ S_w (eq 25).  Its
//      centre C = S + alpha u on the line SW (u = (W - S)/L), its radius
//      h = sqrt(d_se^2 - alpha^2), alpha = (L^2 + d_se^2 - d_ew^2)/(2L).
//   3. The arm angle psi picks the elbow on that circle:
//      E(psi) = C + h (cos psi v + sin psi u x v), v the unit component of e3
//      normal to u: psi = 0 is the elbow "up", in the vertical plane through SW
//      (the plane of the arms with q3 = 0 or pi); psi turns right-handedly
//      about SW.  With W on axis 1 that plane is undefined and v is the unit
//      component of e1 (reason arm_angle_reference_from_x).
//   4. Shoulder (q1, q2) from the upper arm's direction (E - S)/d_se, two signs
//      of q2; q3 and the elbow q4 from the forearm (W - E)/d_ew in the frame of
//      joint 3, two signs of q4; the wrist (q5, q6, q7) as the z-y-z Euler angles
//      of the rest, two signs of q6.  Every branch of one psi has the same elbow
//      point, so psi is the same for all eight (arm_angle(q) reads it back).
// Singular: sin q2 = 0 (the elbow on axis 1: axes 1 and 3 coincide, q1 free,
// the representative 0), sin q4 = 0 (the arm stretched: the circle is a point,
// axes 3 and 5 coincide, q3 free, the representative 0), sin q6 = 0 (axes 5
// and 7 coincide, q5 free, the representative 0).
//
// Branches: 8 slots, bits shoulder_neg (q2 < 0), elbow_neg (q4 < 0), wrist_neg
// (q6 < 0): slot = 4 shoulder_neg + 2 elbow_neg + wrist_neg.  Angles in (-pi, pi].
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(4, ik);

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cgakin/algebra/multivector.hpp"
#include "cgakin/ik/reachability.hpp"
#include "cgakin/kinematics/chain.hpp"

namespace cgakin {

/// Bits of an SRS branch label (see the header comment).
namespace srs_branch {
inline constexpr unsigned shoulder_neg = 4u;  ///< q2 < 0
inline constexpr unsigned elbow_neg = 2u;     ///< q4 < 0
inline constexpr unsigned wrist_neg = 1u;     ///< q6 < 0
inline constexpr int slots = 8;               ///< fixed slots of ik_batch: slot = the bits
}  // namespace srs_branch

/// "q2+|q2-/q4+|q4-/q6+|q6-" label of SRS branch bits.
[[nodiscard]] std::string srs_label(unsigned bits);

/// The four lengths of an SRS arm: base to shoulder, shoulder to elbow, elbow to
/// wrist, wrist to flange.  Defaults: the KUKA LBR iiwa 14 R820 (KUKA's data
/// sheet; the same as the DH table of Faria et al. 2018).
struct SrsParameters {
  double d_bs = 0.360, d_se = 0.420, d_ew = 0.400, d_wf = 0.126;  ///< lengths (any unit)
};

/// Solutions of one SRS IK call at one arm angle; fixed capacity, no allocation.
struct SrsResult {
  static constexpr int max_solutions = 8;
  Reach reach = Reach::unreachable;
  ReachReason reason = ReachReason::none;
  int count = 0;
  std::array<std::array<double, 7>, max_solutions> q{};  ///< joint vectors (rad, wrapped to (-pi, pi])
  std::array<unsigned, max_solutions> branch{};          ///< srs_branch bits
  std::array<bool, max_solutions> within_limits{};       ///< all seven angles (or q +- 2 pi) inside the limits
};

/// The elbow circle of a pose: centre, unit normal (S to W), radius, and the unit
/// reference direction of psi = 0 (see the header comment).
struct ElbowCircle {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();     ///< C = S + alpha u
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();    ///< u, from the shoulder to the wrist centre
  Eigen::Vector3d reference = Eigen::Vector3d::UnitX(); ///< v: the elbow at psi = 0 is C + h v
  double radius = 0.0;                                  ///< h (0: the arm stretched or folded)
  bool real = false;                                    ///< the spheres meet (h^2 >= 0 within rounding)
  bool reference_from_x = false;                        ///< W on axis 1: v from e1 instead of e3
};

/// Arm-angle intervals of one branch: closed intervals [lo, hi] of psi in [-pi, pi]
/// where every joint of that branch lies within its limits (an interval may be a
/// single point; the whole circle is the one interval [-pi, pi]).
struct ArmAngleIntervals {
  unsigned branch = 0;                              ///< srs_branch bits
  std::vector<std::array<double, 2>> intervals;     ///< sorted, disjoint
};

/// A 7R SRS arm: parameters, forward kinematics, the elbow circle, IK by spheres at an arm angle.
class SrsArm {
 public:
  /// The KUKA LBR iiwa 14 R820's limits (rad): +-170, +-120, +-170, +-120, +-170, +-120, +-175 degrees.
  [[nodiscard]] static std::array<double, 7> iiwa_lower() noexcept;
  /// Upper limits of the iiwa 14 (see iiwa_lower).
  [[nodiscard]] static std::array<double, 7> iiwa_upper() noexcept;
  /// Throws std::invalid_argument for non-finite lengths, d_se <= 0 or d_ew <= 0, or bad limits.
  explicit SrsArm(SrsParameters p = {}, std::array<double, 7> lower = iiwa_lower(),
                  std::array<double, 7> upper = iiwa_upper());

  /// The four lengths.
  [[nodiscard]] const SrsParameters& parameters() const noexcept { return p_; }
  /// Lower joint limits (rad).
  [[nodiscard]] const std::array<double, 7>& lower() const noexcept { return lower_; }
  /// Upper joint limits (rad).
  [[nodiscard]] const std::array<double, 7>& upper() const noexcept { return upper_; }
  /// The sum of the lengths (the scale of the tolerances).
  [[nodiscard]] double size() const noexcept { return size_; }

  /// The flange pose (row-major 4x4) at q.  q unchecked; allocation-free.
  void fk(const double q[7], double pose[16]) const noexcept;
  /// The arm angle of q (rad, (-pi, pi]): the angle of its elbow on the elbow circle of
  /// its own flange pose.  NaN-free: a stretched arm (no circle) gives 0.
  [[nodiscard]] double arm_angle(const double q[7]) const noexcept;
  /// The elbow circle of a pose (row-major 4x4, rigid; throws std::invalid_argument otherwise).
  [[nodiscard]] ElbowCircle elbow_circle(const double pose[16]) const;
  /// The elbow circle as the IPNS meet of the shoulder and wrist spheres (eq 25), for
  /// inspection; throws std::domain_error if the spheres do not meet.
  [[nodiscard]] Multivector elbow_circle_entity(const double pose[16]) const;
  /// Every branch of the pose (row-major 4x4, rigid) at the arm angle psi (rad, finite).
  /// Throws std::invalid_argument for a non-finite or non-rigid pose or a non-finite psi.
  void ik(const double pose[16], double psi, SrsResult& out) const;
  /// For each of the 8 branches, the arm angles where it keeps every joint within the
  /// limits: boundaries in closed form (each joint's angle is a ratio of terms linear
  /// in sin psi, cos psi, 1), membership checked on each arc.  Empty list for a
  /// branch that never fits; the pose must be reachable (throws std::domain_error if not).
  [[nodiscard]] std::vector<ArmAngleIntervals> arm_angle_intervals(const double pose[16]) const;
  /// The arm as a kinematics-layer Chain (its seven axis lines at home and the home flange).
  [[nodiscard]] Chain chain() const;

 private:
  void solve_branches(const Eigen::Matrix3d& R, const Eigen::Vector3d& W, const Eigen::Vector3d& E,
                      SrsResult& out, bool& free_shoulder, bool& free_wrist) const noexcept;
  SrsParameters p_;
  std::array<double, 7> lower_{}, upper_{};
  double size_ = 0;
};

}  // namespace cgakin
