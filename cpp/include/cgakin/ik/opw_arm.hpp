// Closed-form inverse kinematics by spheres of an ortho-parallel 6R arm with a
// spherical wrist: most industrial arms (KUKA, ABB, Fanuc, Staubli), described
// by the seven OPW parameters (Brandstotter, Angerer & Hofbaur, 2014).
//
// Model (the OPW convention; world z up, all joints zero = the arm upright):
//   axis 1: z through the origin;
//   axis 2: y through (a1, 0, c1);            axis 3: y through (a1, 0, c1 + c2);
//   axis 4: z through (a1 + a2, b, .);        the wrist centre w0 = (a1 + a2, b, c1 + c2 + c3);
//   axis 5: y through w0;                     axis 6: z through w0;
//   the flange at w0 + c4 e3, its frame the world axes at home.
// Joint angles turn right-handedly about those directions.  (A controller's
// joint zeros and signs may differ: q_robot = sign * q + offset, per robot.)
//
// The construction, in the paper's entities (section 6):
//   1. The wrist centre c = p - c4 a (a the flange's z axis): the centre of the
//      flange's sphere of radius c4 met with the tool line.
//   2. Shoulder (q1): the arm plane lies at the lateral offset b from the base
//      axis, so q1 comes from the point pair of the planes through c tangent
//      to the cylinder of radius |b| (as for the UR arm); rho = +-sqrt(r^2 - b^2)
//      is c's distance along the arm plane (front, back).
//   3. Elbow (q2, q3): the meet of the sphere of radius c2 around joint 2 with
//      the sphere of radius k = sqrt(a2^2 + c3^2) around c, cut by the arm plane
//      (the paper's P_n1 = S_1 ^ S_2 ^ pi_1, eq 85): the two elbows.
//   4. Wrist (q4, q5, q6): the remaining rotation (R_z(q1) R_y(q2 + q3))^T R is
//      R_z(q4) R_y(q5) R_z(q6) (the three wrist axes meet in c), read off as
//      Euler angles; the two signs of sin q5 are the two wrists.  sin q5 = 0:
//      axes 4 and 6 coincide, q4 + q6 is fixed and q4 is free (verdict
//      singular, reason wrist_axes_coincide; those branches carry the
//      representative q4 = 0, the other arm configurations' are regular).
// Shoulder singularity: c on the base axis (b = 0) leaves q1 free (verdict
// singular, reason wrist_centre_on_base_axis; the representative q1 = 0).
//
// Branches: 8 slots, bits shoulder_back, elbow_down, wrist_neg:
// slot = 4 back + 2 elbow_down + wrist_neg.  Angles wrapped to (-pi, pi].
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(4, ik);

#include <array>
#include <string>

#include "cgakin/ik/reachability.hpp"
#include "cgakin/kinematics/chain.hpp"

namespace cgakin {

/// Bits of an OPW branch label (see the header comment).
namespace opw_branch {
inline constexpr unsigned back = 4u;        ///< the shoulder reaching over its back (rho < 0)
inline constexpr unsigned elbow_down = 2u;  ///< the second elbow of the point pair
inline constexpr unsigned wrist_neg = 1u;   ///< sin q5 < 0
inline constexpr int slots = 8;             ///< fixed slots of ik_batch: slot = the bits
}  // namespace opw_branch

/// "front|back/up|down/+|-" label of OPW branch bits.
[[nodiscard]] std::string opw_label(unsigned bits);

/// The seven OPW parameters (lengths; see the header comment).
struct OpwParameters {
  double a1 = 0.025, a2 = -0.035, b = 0.0, c1 = 0.400, c2 = 0.315, c3 = 0.365, c4 = 0.080;  ///< KUKA KR 6 R700
};

/// Solutions of one OPW IK call; fixed capacity, no allocation.
struct OpwResult {
  static constexpr int max_solutions = 8;
  Reach reach = Reach::unreachable;
  ReachReason reason = ReachReason::none;
  int count = 0;
  std::array<std::array<double, 6>, max_solutions> q{};  ///< joint vectors (rad, wrapped to (-pi, pi])
  std::array<unsigned, max_solutions> branch{};          ///< opw_branch bits
  std::array<bool, max_solutions> within_limits{};       ///< all six angles (or q +- 2 pi) inside the limits
};

/// An ortho-parallel 6R arm with a spherical wrist: parameters, forward kinematics, IK by spheres.
class OpwArm {
 public:
  /// Default joint limits: [-pi, pi] for every joint.
  [[nodiscard]] static std::array<double, 6> default_lower() noexcept;
  [[nodiscard]] static std::array<double, 6> default_upper() noexcept;
  /// Throws std::invalid_argument for non-finite parameters, c2 = 0 or a2 = c3 = 0
  /// (no upper arm or forearm), or bad limits.
  explicit OpwArm(OpwParameters p = {}, std::array<double, 6> lower = default_lower(),
                  std::array<double, 6> upper = default_upper());

  /// The seven parameters.
  [[nodiscard]] const OpwParameters& parameters() const noexcept { return p_; }
  /// Lower joint limits (rad).
  [[nodiscard]] const std::array<double, 6>& lower() const noexcept { return lower_; }
  /// Upper joint limits (rad).
  [[nodiscard]] const std::array<double, 6>& upper() const noexcept { return upper_; }
  /// The sum of the lengths (the scale of the tolerances).
  [[nodiscard]] double size() const noexcept { return size_; }

  /// The flange pose (row-major 4x4) at q.  q unchecked; allocation-free.
  void fk(const double q[6], double pose[16]) const noexcept;
  /// Every branch of the pose (row-major 4x4, rigid).  Throws std::invalid_argument
  /// for a non-finite or non-rigid pose.
  void ik(const double pose[16], OpwResult& out) const;
  /// The arm as a kinematics-layer Chain (its six axis lines at home and the home flange).
  [[nodiscard]] Chain chain() const;

 private:
  void solve_elbows(const double pose[16], double c1, double s1, double rho, int shoulder, struct OpwAngles& angles,
                    bool& stretched, bool& free_wrist) const noexcept;
  void assemble(const struct OpwAngles& angles, OpwResult& out) const noexcept;
  OpwParameters p_;
  std::array<double, 6> lower_{}, upper_{};
  double size_ = 0;
};

}  // namespace cgakin
