// The paper's 5-DOF arm and its closed-form inverse kinematics by spheres
// (section 6.1, Figs. 8-11, eqs 74-101; reachability section 8.1).
//
// Geometry (world frame y up, docs/design.md section 2).  The base turns about the
// y-axis l_y (77).  The shoulder point p0 lies on the plane pi_0: y = h (79) at
// distance d0 from the origin (78), i.e. at horizontal radius r0 = sqrt(d0^2 - h^2)
// on the circle z_0 = S_0 ^ pi_0 (80).  Upper arm p0 -> p1 of length d1,
// forearm p1 -> p2 of length d2, wrist-to-tool p2 -> p_t of length d3.
//
// Joints in the paper's order, all revolute, angles signed (right-hand rule
// about the stated axis directions), consistent with (91)-(95):
//   theta_1  base, about +y through the origin; the arm plane pi_1 makes the
//            angle theta_1 with pi_2 = the xy-plane (87, 91);
//   theta_2  shoulder, about the line through p0 normal to pi_1; 0 = upper arm
//            along +y (l_1 parallel to l_y, 92), positive leans away from the base axis;
//   theta_3  elbow, about the parallel line through p1; 0 = forearm straight on (93);
//   theta_4  forearm roll, about l_2 (p1 -> p2); 0 = the wrist plane pi_3 = plane
//            (p1, p2, p_t) coincides with pi_1 (94);
//   theta_5  wrist, about the normal of pi_3 through p2; 0 = tool straight on (l_3 parallel l_2, 95).
//
// Home pose (q = 0): the arm stands straight up in the xy-plane,
//   p0 = (r0, h, 0), p1 = p0 + d1 e2, p2 = p1 + d2 e2, p_t = p2 + d3 e2,
// joint lines L1: (0,0,0)+t e2, L2: p0 - t e3, L3: p1 - t e3, L4: p1 + t e2, L5: p2 - t e3.
// Forward kinematics is the product of joint motors M = M1 M2 M3 M4 M5 with
// M_i = exp(-theta_i/2 L_i) (eq 57-58), acting on the home gripper frame; chain()
// gives the same model as a kinematics-layer Chain.
//
// Gripper frame (what fk returns, a 4x4 homogeneous pose):
//   origin  p_t (the point of touch);
//   z axis  the tool direction l_t, from p2 towards p_t (approach);
//   y axis  the wrist axis (normal of pi_3), which lies in the gripper plane;
//   x axis  = y x z, the normal of the gripper plane pi_t.
// At home: x = e1, y = -e3, z = e2.  The gripper plane pi_t contains l_t and the
// wrist axis; its normal lies in pi_3, which is why a 5-DOF arm needs l_2 to meet
// the normal line j_z of pi_t at p_t (the paper's remark before eq 96).
//
// Branches.  Every solution is labelled by four choices (Arm5Branch bits):
//   shoulder front/back  the two points of P_p0 = z_0 ^ pi_1 (82): p0 on the side
//                        of p2 (theta_1 = azimuth of p2) or opposite (theta_1 + pi);
//   elbow up/down        the two points of P_n1 = S_1 ^ S_2 ^ pi_1 (85): "up" is the
//                        higher one (ties: the one farther from the base axis);
//   wrist near/far       the two points of P_n2 = l_t ^ S_t (76) (= P_p2 of 101):
//                        near p2 = p_t - d3 l_t (tool points along +l_t), far p2 = p_t + d3 l_t;
//   wrist +/-            pi_3 fixes the wrist axis up to sign: (theta_4, theta_5) or
//                        (theta_4 + pi, -theta_5); the arccos of (94)-(95) loses this.
//
// Base-axis families (verdict singular_base_axis, reason theta1_free).  If p_t lies on
// l_y and the request is invariant under rotations about l_y -- ik_position (position
// only), ik_direction / ik_pose(match_plane = false) with l_t parallel to l_y,
// ik_position_plane with the plane normal parallel to l_y -- then theta_1 is free:
// rotating any solution about l_y (adding any angle to theta_1) is again a solution.
// Detection (theta1_free): distance of p_t from l_y <= base_axis_tol * (d0 + d1 + d2 + d3)
// and, where a direction is given, its angle to l_y <= base_axis_tol rad (sine of it).
// The target is then snapped onto l_y (and the direction onto +-e2) and the answer is
// every branch of the ONE representative theta_1 = 0 (pi_1 = the xy-plane, shoulder
// p0 = (r0, h, 0)), labelled as usual: a branch computed at theta_1 = pi is rotated to
// theta_1 = 0 (its shoulder label still says on which side of l_y p2 lies relative to
// p0), duplicates removed.  Targets outside the band take the normal path.
// Files: arm5_model.cpp (model, FK, chain), arm5_reachability.cpp (section 8.1,
// verdicts), arm5_wrist.cpp (steps 2-5 from a wrist point), arm5_targets.cpp (pose,
// tool-line and position entry points), arm5_plane*.cpp (position + gripper plane,
// 96-101), arm5_entities.cpp (the entities with the generic algebra); tolerances in
// cgakin/ik/tolerances.hpp; departures from printed equations in docs/paper-errata.md.
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(4, ik);

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>

#include "cgakin/algebra/motor.hpp"
#include "cgakin/algebra/multivector.hpp"
#include "cgakin/ik/reachability.hpp"
#include "cgakin/kinematics/chain.hpp"

namespace cgakin {

namespace ik_detail {
struct Arm5Access;
}

/// Bits of a branch label of the 5-DOF arm (see the header comment).
namespace arm5_branch {
inline constexpr unsigned back = 1u;        ///< shoulder back (else front)
inline constexpr unsigned elbow_down = 2u;  ///< elbow down (else up)
inline constexpr unsigned wrist_far = 4u;   ///< p2 = p_t + d3 l_t (else near: p_t - d3 l_t)
inline constexpr unsigned wrist_neg = 8u;   ///< the (theta_4 + pi, -theta_5) twin (else theta_5 >= 0)
/// Number of fixed branch slots of a pose target (near wrist point: shoulder x elbow x wrist sign).
inline constexpr int pose_slots = 8;
/// Slot of a pose branch: 4 back + 2 elbow_down + wrist_neg (the far bit and the root
/// number, which pose targets never carry, are ignored).
[[nodiscard]] constexpr int pose_slot(unsigned bits) noexcept {
  return ((bits & back) ? 4 : 0) + ((bits & elbow_down) ? 2 : 0) + ((bits & wrist_neg) ? 1 : 0);
}
/// The label bits of pose slot k (inverse of pose_slot).
[[nodiscard]] constexpr unsigned pose_slot_bits(int k) noexcept {
  return ((k & 4) ? back : 0u) | ((k & 2) ? elbow_down : 0u) | ((k & 1) ? wrist_neg : 0u);
}
}  // namespace arm5_branch

/// "front/up/near/+" style label of branch bits.
[[nodiscard]] std::string arm5_label(unsigned bits);

/// Solutions of one 5-DOF IK call; fixed capacity, no allocation.
struct Arm5Result {
  static constexpr int max_solutions = 32;
  Reach reach = Reach::unreachable;
  ReachReason reason = ReachReason::none;
  int count = 0;
  std::array<std::array<double, 5>, max_solutions> q{};  ///< joint vectors (radians)
  std::array<unsigned, max_solutions> branch{};          ///< Arm5Branch bits (| root << 4 for plane targets)
  std::array<bool, max_solutions> within_limits{};       ///< all five angles inside the limits
};

/// The intermediate entities of one branch, as Multivectors, for plotting and
/// for checking the meets (IPNS = the paper's plain symbols, OPNS = starred).
struct Arm5Entities {
  Multivector S_t;    ///< (74) sphere around p_t of radius d3, IPNS
  Multivector l_t;    ///< tool line through p_t along l_t, IPNS (dual of p_t ^ (p_t + l_t) ^ einf)
  Multivector P_n2;   ///< (76) = P_p2 (101): l_t ^ S_t, IPNS point pair (grade 3)
  Multivector S_0;    ///< (78)
  Multivector pi_0;   ///< (79)
  Multivector z_0;    ///< (80) S_0 ^ pi_0, IPNS circle
  Multivector pi_1;   ///< IPNS plane: undual of (81) pi_1* = l_y* ^ p2
  Multivector P_p0;   ///< (82) z_0 ^ pi_1 (pi_1 dualized first), IPNS point pair
  Multivector S_1;    ///< (83) printed with centre p1; the centre is p0 (p1 is the unknown)
  Multivector S_2;    ///< (84)
  Multivector P_n1;   ///< (85) S_1 ^ S_2 ^ pi_1
  Multivector pi_3s;  ///< (86) p1 ^ p2 ^ p_t ^ einf, OPNS
  Multivector l_1s;   ///< (88) OPNS
  Multivector l_2s;   ///< (89) OPNS
  Multivector l_3s;   ///< (90) OPNS (p3 = p_t)
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();  ///< extracted from P_p0
  Eigen::Vector3d p1 = Eigen::Vector3d::Zero();  ///< extracted from P_n1
  Eigen::Vector3d p2 = Eigen::Vector3d::Zero();  ///< extracted from P_n2
};

/// The joint points p0, p1, p2, p_t of one configuration.
struct Arm5Points {
  Eigen::Vector3d p0, p1, p2, pt;
};

/// The paper's 5-DOF arm: parameters, forward kinematics and closed-form IK.
///
/// 3-vectors are Eigen::Vector3d.  Joint vectors and 4x4 poses are raw row-major
/// arrays (q[5], pose[16]) in fk / fk_motor / ik_pose / joint_points: those are the
/// batch kernels, called per row on numpy (N,5) / (N,4,4) buffers without copies.
class Arm5 {
 public:
  static constexpr double default_d0 = 0.125;  ///< m; with h gives r0 = 0.075
  static constexpr double default_h = 0.10;
  static constexpr double default_d1 = 0.20;
  static constexpr double default_d2 = 0.15;
  static constexpr double default_d3 = 0.08;
  /// Default joint limits (rad): theta_1, theta_4 in [-pi, pi]; theta_2 in [-pi/2, pi/2];
  /// theta_3, theta_5 in [-3pi/4, 3pi/4].
  static std::array<double, 5> default_lower() noexcept;
  static std::array<double, 5> default_upper() noexcept;

  /// Throws std::invalid_argument for non-finite or negative lengths, d1, d2, d3 <= 0,
  /// d0 < |h|, or limits with lower > upper.
  Arm5(double d0 = default_d0, double h = default_h, double d1 = default_d1, double d2 = default_d2,
       double d3 = default_d3, std::array<double, 5> lower = default_lower(),
       std::array<double, 5> upper = default_upper());

  double d0() const noexcept { return d0_; }
  double h() const noexcept { return h_; }
  double r0() const noexcept { return r0_; }
  double d1() const noexcept { return d1_; }
  double d2() const noexcept { return d2_; }
  double d3() const noexcept { return d3_; }
  /// The arm's size d0 + d1 + d2 + d3 (the scale of the relative tolerances).
  double size() const noexcept { return d0_ + d1_ + d2_ + d3_; }
  /// Joint limits theta_1..theta_5 (rad): lower() <= q <= upper() is "within limits".
  const std::array<double, 5>& lower() const noexcept { return lower_; }
  const std::array<double, 5>& upper() const noexcept { return upper_; }
  /// The five joint lines at the home pose (IPNS line bivectors, unit).
  const std::array<LineBivector, 5>& joint_lines() const noexcept { return lines_; }
  /// The home gripper frame as a motor (the pose fk returns at q = 0).
  const Motor& home_frame() const noexcept { return home_; }

  /// The joints' motor M1 M2 M3 M4 M5 (eq 58) by motor_exp of each joint line (without
  /// the home frame: the gripper frame's motor is fk_motor(q) * home_frame()).
  [[nodiscard]] Motor fk_motor(const double q[5]) const noexcept;
  /// Gripper pose as a row-major 4x4 homogeneous matrix (see the header comment):
  /// fk_motor(q) * home_frame().  (The same pose as chain()'s tip to rounding; the IK's
  /// near-axis tests are tuned on this evaluation's rounding.)
  void fk(const double q[5], double pose[16]) const noexcept;
  /// The joint points p0, p1, p2, p_t at q (for tests and plotting).
  [[nodiscard]] Arm5Points joint_points(const double q[5]) const noexcept;
  /// The same forward model as a kinematics-layer Chain (joints "base", "shoulder",
  /// "elbow", "roll", "wrist" with this arm's lines and limits, home tip = home_frame()):
  /// its fk equals fk, and it carries the line Jacobian of eqs (71)-(73).
  [[nodiscard]] const Chain& chain() const noexcept { return *chain_; }

  /// Steps 1-5 with the tool line l_t through p_t (74-76, 77-95): every branch.
  /// `both_points`: use both points of P_n2 (an unoriented line) or only the near
  /// one (l_t oriented from p2 to p_t).  Throws std::invalid_argument for
  /// non-finite input or a zero direction.
  void ik_direction(const Eigen::Vector3d& pt, const Eigen::Vector3d& lt, Arm5Result& out,
                    bool both_points = true) const;
  /// A pose as fk returns it: p_t, the tool direction (z) and the gripper plane
  /// (normal x).  Branches reaching p_t along l_t are kept if `match_plane` is false,
  /// else only those whose gripper plane is pi_t within `plane_tol` rad (unsigned: x = +-n).
  /// With p2 = p_t - d3 z on l_y and z along l_y, pi_1 is fixed by the plane: the wrist
  /// axis l_2 x l_t is then the normal of pi_1, so pi_1 must contain the (horizontal)
  /// gripper-plane normal x (theta_1 = its azimuth, or + pi).  With p2 on l_y and a tilted
  /// tool, the meridian triangle p0 p1 p2 (hence l_2 = fs u + fy e2 in pi_1) does not depend
  /// on theta_1, and the wrist axis lies in pi_t iff l_2 . w = 0, w = l_t x x (x lies in pi_3):
  /// fs (u . w_h) + fy w_y = 0 gives up to two arm-plane directions u per elbow, each solved
  /// as usual (duplicates removed).  If no elbow admits one, the verdict is unreachable /
  /// orientation_not_reachable.  (Without a plane, p2 on l_y takes pi_1 through l_t.)
  /// Just off l_y (match_plane, tilted tool, on_axis_rel L < rho(p2) <= near_axis_pose_rel L,
  /// L = size()) theta_1 = atan2 of p2's tiny offset is badly conditioned.  There the
  /// seeds are the on-axis construction above (p2 moved onto l_y) plus the normal path's
  /// branches (plane filter loosened), each polished by a few Gauss-Newton steps on the
  /// exact residual (position, tool axis, wrist axis . x; central differences of fk), and
  /// kept only if that residual is <= ik_tol::polish_accept (duplicates within
  /// ik_tol::polished_duplicate_rad removed); plane_tol is not used there.
  void ik_pose(const double pose[16], Arm5Result& out, bool match_plane = true, double plane_tol = 1e-7) const;
  /// A tool line with a gripper plane: p_t, the tool direction lt and the normal of a
  /// gripper plane pi_t containing lt; solved as the pose (x = the normal made orthogonal
  /// to lt, z = lt) with match_plane.  Throws std::invalid_argument for non-finite input,
  /// a zero direction or normal, a normal parallel to lt, or an lt that is not in pi_t
  /// (|n . lt| > sin(plane_tol) |n|).
  void ik_direction_plane(const Eigen::Vector3d& pt, const Eigen::Vector3d& lt, const Eigen::Vector3d& normal,
                          Arm5Result& out, double plane_tol = 1e-7) const;
  /// The 5-DOF case (96-101): position p_t and gripper plane pi_t (normal n), the tool
  /// direction l_t in pi_t left free.  p2 runs over z_t = S_t ^ pi_t (97); a branch
  /// solves the target where its wrist axis lies in pi_t (the paper's condition that
  /// l_2 meets j_z, 98).  Departure from the printed construction (docs/paper-errata.md):
  /// the paper's pi_j (99-101) picks the points of z_t nearest and farthest from l_y,
  /// which is exact only when n lies in the arm plane; here the condition itself is
  /// solved, completely:
  ///   * With p2(phi) on z_t and the elbow of (85) written as |D|^2 (p2 - p1) =
  ///     P D - eps sqrt(Q) D_perp, the condition squared over eps and multiplied over
  ///     the two shoulders is F(phi) = e_+ e_-, a trigonometric polynomial of degree <= 12
  ///     in phi (derived in arm5_plane.cpp; 10 in fact, tested) -- equivalently a
  ///     polynomial of degree 24 (20) in tan(phi/2).
  ///   * Its coefficients come exactly from a 32-point DFT; its real roots are isolated
  ///     by the certified interval scan of cgakin/numeric/trig_roots.hpp.
  ///   * F carries a factor ~rho^4 (rho = distance of p2 from l_y), and near-coincident
  ///     roots (theta_4 ~ 0 / pi, straight elbows) sit on its rounding floor; there each
  ///     shoulder's factor with rho^2 divided out is evaluated directly and sampled at
  ///     up to five scales (sign changes bisected, minima of |e| examined finer).
  ///   * Every root is re-bracketed on that well-scaled factor, polished by Newton steps
  ///     on the unsquared residual, and passed through steps 2-5; a branch is kept only
  ///     if its gripper plane is pi_t within `plane_tol` rad.
  /// If F vanishes identically (whole arcs of solutions) a sampled search of the branch
  /// residuals is used instead.
  ///   * Near l_y -- p_t within near_axis_rel L of l_y and the normal within
  ///     near_axis_tilt (sine) of +-e2, outside the theta1_free band -- F's ~rho^4
  ///     factor and the ill-conditioned theta_1 = atan2 of a tiny offset would make the
  ///     scan above miss or over-sample roots.  There the unknown is theta_1 itself: p2 is
  ///     the point of z_t (97) in the arm plane pi_1(theta_1) (81) (so p_t is reached
  ///     exactly), and the wrist-axis condition (98) of each shoulder / elbow combination,
  ///     unsquared, is bracketed on a grid in theta_1 and bisected to rounding.  In this
  ///     band a branch's gripper plane must match to ik_tol::near_axis_residual (the
  ///     bracket's residual), not plane_tol: every combination's residual is small there.
  /// Branch bits carry the root number k >= 1 in bits 4.. (label suffix "#k").
  void ik_position_plane(const Eigen::Vector3d& pt, const Eigen::Vector3d& normal, Arm5Result& out,
                         double plane_tol = 1e-7) const;
  /// Touching a point (section 8.1): the documented default member of the family:
  /// the highest reachable p2 on S_t in the meridian plane of p_t ("the upper
  /// point"), then every branch for that p2.
  void ik_position(const Eigen::Vector3d& pt, Arm5Result& out) const;
  /// The verdict of section 8.1 for the position p_t alone (joint limits ignored).
  [[nodiscard]] Reach reachability(const Eigen::Vector3d& pt, ReachReason* reason = nullptr) const;
  /// The default wrist point p2 of ik_position; false if the position is unreachable.
  bool default_wrist_point(const Eigen::Vector3d& pt, Eigen::Vector3d& p2) const;

  /// Relative tolerance of the base-axis family test (see the header comment).
  static constexpr double base_axis_tol = 1e-9;
  /// Band of the near-axis path of ik_position_plane (relative offset of p_t from l_y,
  /// and sine of the normal's tilt from +-e2).
  static constexpr double near_axis_rel = 1e-2;
  static constexpr double near_axis_tilt = 1e-3;
  /// Band of the near-axis path of ik_pose(match_plane = true): the wrist point p2 within
  /// near_axis_pose_rel L of l_y (but farther than ik_tol::on_axis_rel L) and a tilted tool
  /// (see ik_pose).
  static constexpr double near_axis_pose_rel = 1e-4;
  /// True if theta_1 is free for the target p_t (position only): p_t within
  /// base_axis_tol L of l_y.
  [[nodiscard]] bool theta1_free(const Eigen::Vector3d& pt) const noexcept;
  /// The same with the axial direction `dir` (the tool direction or the gripper-plane
  /// normal): also dir within base_axis_tol rad of +-e2.
  [[nodiscard]] bool theta1_free(const Eigen::Vector3d& pt, const Eigen::Vector3d& dir) const noexcept;

  /// The paper's entities for the branch `bits` of target (p_t, l_t), built with
  /// the generic algebra of the geometry layer (slow; for plotting and tests).  Throws
  /// std::domain_error if that branch does not exist.
  [[nodiscard]] Arm5Entities entities(const Eigen::Vector3d& pt, const Eigen::Vector3d& lt, unsigned bits) const;

 private:
  friend struct ik_detail::Arm5Access;  // the arm5_*.cpp files' helpers
  /// Steps 2-5 for a known wrist point p2; with plane_normal, keeps only branches whose
  /// wrist axis lies in the gripper plane (|w . n| <= plane_sin_tol), counting the others.
  void solve_from_wrist(const double p2[3], const double pt[3], unsigned far_bit, const double* plane_normal,
                        double plane_sin_tol, Arm5Result& out, bool& singular, int& rejected) const noexcept;
  /// Within-limits flags (angles shifted by 2 pi into the limits where that helps).
  void finish_limits(Arm5Result& out) const noexcept;
  /// n_hat . normal for the 4 (shoulder, elbow side a/b) combinations at wrist point p2;
  /// bit i of the return value says whether combination i exists.
  unsigned plane_residuals(const double p2[3], const double pt[3], const double normal[3], double g[4]) const noexcept;

  // A theta_1-free answer: set every theta_1 to the representative 0, drop duplicates,
  // apply the limits and give the verdict (singular_base_axis / theta1_free, or
  // unreachable with `none_reason` if no branch exists).
  void finish_theta1_family(const double pt[3], ReachReason none_reason, Arm5Result& out) const noexcept;
  // The sampled root search of the branch residuals (the fallback of ik_position_plane
  // when its condition vanishes identically); n must be unit.
  void ik_position_plane_scan(const double pt[3], const double n[3], Arm5Result& out, double plane_tol) const;
  // ik_position_plane near l_y: a root search in theta_1 instead of the angle on z_t; n unit.
  void ik_position_plane_near_axis(const double pt[3], const double n[3], Arm5Result& out, double plane_tol) const;
  // ik_position_plane off the axis bands: the trigonometric polynomial of (96-101); n unit.
  void ik_position_plane_roots(const double pt[3], const double n[3], Arm5Result& out, double plane_tol) const;
  // ik_pose just off l_y with a tilted tool: seeds polished by Gauss-Newton.
  void ik_pose_near_axis(const double pt[3], const double z[3], const double x[3], Arm5Result& out,
                         int& rejected) const;
  double d0_, h_, r0_, d1_, d2_, d3_;
  std::array<double, 5> lower_, upper_;
  std::array<LineBivector, 5> lines_;
  std::array<double, 3> tool_home_;
  Motor home_;
  std::shared_ptr<const Chain> chain_;  // immutable: copies of the arm share it
};

}  // namespace cgakin
