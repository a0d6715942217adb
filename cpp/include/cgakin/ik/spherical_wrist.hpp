// Closed-form inverse kinematics of any 6R chain whose last three axes meet in a point
// (a spherical wrist) and whose first three place that point in closed form: axes 1 and
// 2 meet (the shoulder point), or axes 2 and 3 are parallel (the planar elbow).  PUMA-,
// Stanford-elbow- and most industrial arms are of this kind, with any link offsets and
// any (not only right) angles between the axes.
//
// The chain's home axes (n_i through p_i) and home tip M give, in product-of-exponentials
// form, T(q) = Rot_1(q1) ... Rot_6(q6) M; the wrist centre W0 (where axes 4-6 meet) stays
// put under joints 4-6, so:
//   1. the wrist centre of the target, c = T_t M^-1 W0 (the centre of the wrist sphere);
//   2. the position of c by joints 1-3 (cgakin/ik subproblems, in the paper's entities):
//      - shoulder point O (axes 1, 2 meet): joints 1 and 2 keep |x - O|, so q3 is where
//        the circle of W0 about axis 3 meets the sphere (O, |c - O|) (two roots: `elbow`),
//        then (q1, q2) where the cones about axes 1 and 2 meet (two roots: `shoulder`);
//      - planar elbow (axes 2, 3 parallel): joints 2 and 3 keep the component along their
//        direction, so q1 is where the circle of that direction about axis 1 meets a plane
//        (two roots: `shoulder`), q3 where the circle of W0 about axis 3 meets the
//        cylinder about axis 2 through c (two roots: `elbow`), q2 by one turn;
//   3. the wrist: Rot_4 Rot_5 Rot_6 = (Rot_1 Rot_2 Rot_3)^T R_t R_M^T: (q4, q5) where the
//      cones about axes 4 and 5 carry n_6 onto its target (two roots: `wrist`), q6 by one
//      turn.
// Verdicts: finite; tangent (two roots of a step coincide); singular (a free joint: q1 with
// c on axis 1, q4 with axes 4 and 6 in line; the representative 0); unreachable.
// Branches: bits shoulder = 4, elbow = 2, wrist = 1 (slot = bits).  Angles in (-pi, pi].
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(4, ik);

#include <array>
#include <string>

#include <Eigen/Core>

#include "cgakin/ik/reachability.hpp"
#include "cgakin/kinematics/chain.hpp"

namespace cgakin {

/// Bits of a spherical-wrist branch label.
namespace sw_branch {
inline constexpr unsigned shoulder = 4u;  ///< the second root of the shoulder step
inline constexpr unsigned elbow = 2u;     ///< the second root of the elbow step
inline constexpr unsigned wrist = 1u;     ///< the second root of the wrist step
inline constexpr int slots = 8;           ///< fixed slots of ik_batch: slot = the bits
}  // namespace sw_branch

/// "s1|s2/e1|e2/w1|w2" label of spherical-wrist branch bits.
[[nodiscard]] std::string sw_label(unsigned bits);

/// Solutions of one spherical-wrist IK call; fixed capacity, no allocation.
struct SwResult {
  static constexpr int max_solutions = 8;
  Reach reach = Reach::unreachable;
  ReachReason reason = ReachReason::none;
  int count = 0;
  std::array<std::array<double, 6>, max_solutions> q{};  ///< joint vectors (rad, wrapped to (-pi, pi])
  std::array<unsigned, max_solutions> branch{};          ///< sw_branch bits
  std::array<bool, max_solutions> within_limits{};       ///< all six angles (or q +- 2 pi) inside the chain's limits
};

/// A 6R chain with a spherical wrist, solved in closed form (see the header comment).
class SphericalWristArm {
 public:
  /// Which construction places the wrist centre.
  enum class Shoulder { point, planar_elbow };
  /// Why the chain is not of this kind ("" if it is): not 6 revolute joints without mimics,
  /// axes 4-6 not meeting, or neither axes 1-2 meeting nor axes 2-3 parallel; tol is
  /// relative to the chain's size (distances) and in radians (angles).
  [[nodiscard]] static std::string why_not(const Chain& chain, double tol = 1e-9);
  /// Throws std::invalid_argument with why_not's reason unless the chain is of this kind.
  explicit SphericalWristArm(Chain chain, double tol = 1e-9);

  /// The chain (its fk is this solver's).
  [[nodiscard]] const Chain& chain() const noexcept { return chain_; }
  /// The construction of step 2.
  [[nodiscard]] Shoulder shoulder() const noexcept { return shoulder_; }
  /// The wrist centre at home (where axes 4-6 meet).
  [[nodiscard]] const Eigen::Vector3d& wrist_centre() const noexcept { return w0_; }
  /// The scale of the tolerances: the sum of the distances between consecutive axis points.
  [[nodiscard]] double size() const noexcept { return size_; }
  /// The tip pose (row-major 4x4) at q (the chain's fk).  q unchecked.
  void fk(const double q[6], double pose[16]) const noexcept;
  /// Every branch of the pose (row-major 4x4, rigid).  Throws std::invalid_argument for a
  /// non-finite or non-rigid pose.
  void ik(const double pose[16], SwResult& out) const;

 private:
  struct Flags {
    bool tangent = false, free_shoulder = false, free_wrist = false;
  };
  void wrist(const Eigen::Matrix3d& R13, const Eigen::Matrix3d& Rt, const double q123[3], unsigned bits,
             SwResult& out, Flags& f) const noexcept;
  Chain chain_;
  Shoulder shoulder_ = Shoulder::point;
  std::array<Eigen::Vector3d, 6> n_{}, p_{};
  Eigen::Vector3d w0_ = Eigen::Vector3d::Zero(), o_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d RM_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d tM_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d ref6_ = Eigen::Vector3d::UnitX();  ///< a unit vector normal to axis 6 (q6 is read from it)
  std::array<double, 6> lower_{}, upper_{};
  double size_ = 1;
};

}  // namespace cgakin
