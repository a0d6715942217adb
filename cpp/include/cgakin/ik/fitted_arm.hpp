// Real arms are not ideal: the closed-form solvers on a chain that is only close to
// the nominal Arm5 / PanTilt (docs/design.md section 4).
//
// A calibrated arm's axes are not exactly parallel or perpendicular, and its joint
// points are not exactly where the nominal model puts them.  The closed form of
// section 6.1 (eqs 74-95) / 7.1 (114-118) assumes the ideal geometry: on the real arm it
// answers for the wrong arm.  FittedArm5 / FittedPanTilt take the exact chain (a
// kinematics Chain, e.g. from a URDF), fit the nominal model to it and report how far
// the chain is from it; their ik solves the nominal arm in closed form and polishes
// every branch by damped Gauss-Newton on the exact chain's forward kinematics (eq 58)
// and line Jacobian (eqs 71-73).
//
// Frame.  The chain's base frame is the nominal model's world frame (y up, base / pan
// axis l_y through the origin, home pose as in arm5.hpp / pan_tilt.hpp): the fit does
// not search for a base placement; a tilted or shifted base axis shows as the first
// axis's deviation.  A chain in another frame (e.g. a z-up URDF) is first re-expressed by
// chain_in_nominal_frame with the user's rigid base transform, or with the one that
// arm5_base_pose / pan_tilt_base_pose derive from the chain's first two axes.  Joint order and zero angles are the nominal model's.
//
// The fit (least squares, linear).  Each nominal joint line passes through a nominal
// point x_j(params) that is linear in the parameters: Arm5: origin, p0 = (r0, h, 0),
// p1 = (r0, h + d1, 0) (elbow and roll), p2 = (r0, h + d1 + d2, 0), tool point
// p_t = (r0, h + d1 + d2 + d3, 0); PanTilt: origin, p1 = (0, h, 0), camera centre
// p2 = (0, h + d2, 0).  The parameters minimize
//     sum_j |P_j (x_j - a_j)|^2 + |x_tool - t_home|^2,
// P_j = 1 - n_j n_j^T, with (a_j, n_j) a point and the unit direction of the chain's
// axis j at q = 0 and t_home the chain's home tip position: the squared distances of
// the nominal points from the chain's axis lines and of the nominal tool point from
// the chain's.  d0 = sqrt(r0^2 + h^2).
//
// The report (FitReport), per axis j and for the tool frame (last entry):
//   angle[j]   rad, the angle between the chain's axis direction and the nominal one
//              (tool: the rotation angle between the home tip frames);
//   offset[j]  input units, the distance of the nominal point x_j from the chain's axis
//              line (tool: the distance between the home tool points).
// The chain is refused (std::invalid_argument naming the entry, the deviation and the
// bound) unless it has exactly the nominal number of revolute joints, no mimic joint,
// every angle <= FitTolerance::max_angle and every offset <= max_offset_rel * size
// (size = d0 + d1 + d2 + d3 for the arm, |h| + d2 for the head, of the fitted model),
// and the fitted parameters make a valid nominal model (d1, d2, d3 > 0; r0 >= 0 and
// d2 >= 0 within the offset bound, else clamped to 0).
//
// Target kinds: every kind Arm5 accepts -- pose, oriented tool line, tool line with gripper
// plane (as a pose), position + gripper plane (96-101, 5 rows for 5 joints) and position
// only (3 rows: least squares on the target's constraints, minimum-norm steps).
//
// Polishing.  Residuals are dimensionless: position rows divided by the model's size,
// orientation rows are sines.  A step solves (J^T J + lambda 1) dq = -J^T r in fixed
// size (no allocation), accepted if |r| drops (lambda / 10), else rejected (lambda x 10);
// at most PolishOptions::max_iterations steps.  An arm's branch has converged when the
// position residual is <= tol_rel * size and the orientation residual <= tol_rad; a
// head's when the orientation residual (the angle of the optical axis to the target) is
// <= tol_rad and the target lies in front.  Every seed of the nominal solver stays in the
// result with its status: converged branches are the solutions; lost and duplicate ones
// keep their last iterate and residuals, and are not solutions.
//
// Seeds.  The exact chain's target can lie just beyond the nominal arm's reach for a
// branch whose elbow is nearly straight (the nominal meet P_n1 of eq 85 is then
// imaginary): the nominal solver drops that branch.  Where it gives fewer than 8
// branches, the missing labels are seeded from the same arm with d1 and d2 stretched by
// a factor 1 + rho (rho from the fit's deviations, at most 0.1).
//
// Extra seeds of position + plane targets.  The (96-101) condition has folds: where two roots
// of a shoulder / elbow combination nearly meet, the chain's deviation can make a root pair
// real that is complex for the nominal arm at the same target (or the reverse), so the
// nominal solver gives no seed for it.  After the nominal branches, ik_position_plane also
// polishes (each with 3 x max_iterations, kept only if it converges onto a new solution, so
// every entry beyond `seeded` is a solution and none is repeated):
//   * corrected targets: for each lost branch q, the target moved by the rigid correction
//     N(q) R(q)^-1 from the chain's tip pose to the nominal arm's, and its nominal roots;
//   * fold seeds: the local minima of |g_c| (the wrist axis's sine out of pi_t on the wrist
//     circle z_t, eq 97-98) that do not cross zero but lie within a depth set by the fit's
//     deviations (larger near l_y, where an offset turns the arm plane by offset / rho), and
//     the ends of a combination's existence (straight elbows): steps 2-5 there, the reflection
//     q0 + (q0 - q1) of the solution q1 each converges to, and, where one gives no new
//     solution, its corrected target's nominal roots;
//   * the reach-extended arm's roots;
//   * fold partners: where a solution's Jacobian is nearly singular (sigma_min < 0.1), the
//     second root of the pair predicted along v_min from the quadratic model;
//   * the wrist twin (theta_4 + pi, -theta_5) of every solution from an extra seed.
// Where only extra seeds give solutions, the verdict is the position's (tangent if p_t lies
// just beyond the nominal reach).
//
// Extra seeds of tool-line and pose targets.  Near a singular configuration of the tool line
// (a straight elbow or wrist, the wrist point near l_y) a nominal seed can lie outside
// Gauss-Newton's basin of the chain's root, or the chain has roots the nominal pair does not
// seed.  After the nominal branches, ik_direction and ik_pose also polish (kept only if they
// converge onto a new solution, as above; fitted_line_seeds.cpp):
//   * corrected targets: for each lost branch, the nominal roots at the target moved by
//     N(q) R(q)^-1;
//   * the reach-extended arm's roots;
//   * fold partners of every solution of the tool line (sigma_min < 0.1, as above), and for a
//     nominal one with sigma_min < 0.05 the root of its label at its corrected target and the
//     rings theta_4 + j pi / 3 (|theta_5| < r) and theta_1 + j pi / 3 (rho(p2) < r L),
//     j = 1..5, r = min(0.2, the fold depth);
//   * the wrist twin of every solution from an extra seed.
// A pose takes these seeds of its tool line (its other_plane entries count as known roots),
// keeps the new roots of the tool line, and polishes each on the pose.  The verdict stays the
// nominal solver's.
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(4, ik);

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "cgakin/ik/arm5.hpp"
#include "cgakin/ik/pan_tilt.hpp"
#include "cgakin/kinematics/chain.hpp"

namespace cgakin {

/// How far a chain may be from the nominal family and still be fitted.
struct FitTolerance {
  double max_angle = 0.05;       ///< rad: bound of every FitReport::angle
  double max_offset_rel = 0.05;  ///< bound of every FitReport::offset, relative to the fitted size
};

/// How close a chain is to its fitted nominal model (see the header comment).
struct FitReport {
  std::vector<std::string> names;  ///< the chain's joint names, then "tool" / "camera"
  std::vector<double> angle;       ///< rad, per axis and the home tip frame
  std::vector<double> offset;      ///< input units, per axis and the home tip point
  double max_angle = 0;            ///< the largest angle
  double max_offset = 0;           ///< the largest offset
  double size = 0;                 ///< the fitted model's size (the scale of max_offset_rel)
};

/// Options of the Gauss-Newton polish of each branch.
struct PolishOptions {
  int max_iterations = 10;  ///< steps per branch (accepted or rejected)
  double tol_rel = 1e-12;   ///< converged: position residual <= tol_rel * size ...
  double tol_rad = 1e-12;   ///< ... and orientation residual <= tol_rad
  double damping = 1e-9;    ///< initial lambda (dimensionless: the residuals are)
  /// Pose targets: a polished tool-line branch whose gripper plane is more than this (rad)
  /// off the target's is another pose's solution (status other_plane), not polished further.
  double plane_tol = 1e-7;
  /// Position + plane, tool-line and pose targets: also polish the extra seeds (see the
  /// header comment) that find the chain's roots with no nominal branch nearby; about 5-6x
  /// the time of the nominal branches alone (docs/benchmarks.md, bench_ik).
  bool extra_seeds = true;
};

/// The chain re-expressed in the nominal model's world frame: `base` (row-major 4x4, rigid)
/// is the pose of the nominal frame (y up, the base / pan axis through its origin) in the
/// chain's base frame, x_chain = base x_nominal; every axis line, joint frame and the home tip
/// are mapped by base^-1 (names, limits and mimic data kept).  E.g. a z-up URDF whose base
/// axis is its z: base = [[1,0,0,0],[0,0,-1,0],[0,1,0,0],[0,0,0,1]] (columns e1, e3, -e2).
/// Fit the result; its fk and the ik targets are then in the nominal frame.  Throws
/// std::invalid_argument for a non-finite or non-rigid base (kinematics' motor_from_matrix).
[[nodiscard]] Chain chain_in_nominal_frame(const Chain& chain, const double base[16]);

/// The nominal Arm5 frame found from the chain's own geometry (Python base_pose="auto"):
/// `base` (row-major 4x4, rigid, as chain_in_nominal_frame takes it) with y = the direction of
/// joint 1's axis (the base turns about +y, right-handed, eq 77), z = minus joint 2's axis
/// direction made orthogonal to y (the shoulder turns about -z at home), x = y x z (the arm
/// plane at home is then the xy-plane), and the origin at the foot on joint 1's axis of the
/// common perpendicular with joint 2's axis.  The lines fix every coordinate but the origin's
/// position along the base axis: d0 and h enter the nominal model only through the shoulder
/// point p0 = (r0, h, 0), so any origin on the axis fits equally well (h shifts with it).
/// The foot is the one point of the axis defined by the lines alone (it does not depend on
/// where the chain's root frame is), so the fit of a chain moved by any rigid transform is the
/// same; the fitted h is then ~0 and d0 = r0.  Joint 1's deviation is 0 by construction.
/// Throws std::invalid_argument for a chain not of 5 revolute joints (as the fit) or whose
/// first two axes are parallel (no azimuth).
void arm5_base_pose(const Chain& chain, double base[16]);

/// The nominal PanTilt frame found from the chain's own geometry (Python base_pose="auto"), as
/// arm5_base_pose: y = the pan axis's direction, x = the tilt axis's direction made orthogonal
/// to y (the tilt turns about +x at home), z = x x y, the origin at the tilt centre (the foot on
/// the pan axis of the common perpendicular with the tilt axis; the fitted h is then ~0 and the
/// size is d2, so a head whose camera centre is its tilt centre has no length to fit and is
/// refused by the fit).  Throws std::invalid_argument for a chain not of 2 revolute joints or
/// with parallel axes.
void pan_tilt_base_pose(const Chain& chain, double base[16]);

/// What became of one nominal branch on the exact chain.
enum class BranchStatus : unsigned char {
  converged,    ///< a solution: residuals within the tolerances
  lost,         ///< the polish did not converge (no nearby solution, or too far)
  duplicate,    ///< converged onto an earlier branch's solution (within 1e-7 rad)
  other_plane,  ///< pose targets: reaches the tool line, with another gripper plane
};

/// The status's name ("converged", "lost", "duplicate", "other_plane").
[[nodiscard]] const char* to_string(BranchStatus s) noexcept;

template <int Dof, int Max>
/// The polished branches of one call (Dof joints, capacity Max); no allocation.  Only the
/// entries with status converged are solutions.
struct PolishedResult {
  /// Capacity: the nominal solver's.
  static constexpr int max_solutions = Max;
  Reach reach = Reach::unreachable;      ///< the nominal solver's verdict at the target
  ReachReason reason = ReachReason::none;
  int count = 0;      ///< entries: the `seeded` polished seeds, then the solutions from extra seeds
  int seeded = 0;     ///< the nominal solver's branches (and reach-extended ones), all reported
  int converged = 0;  ///< of all entries, converged
  int lost = 0;       ///< of which lost (status lost)
  std::array<std::array<double, Dof>, Max> q{};     ///< polished (or last) joint vectors, rad
  std::array<unsigned, Max> branch{};               ///< the nominal branch bits
  std::array<bool, Max> within_limits{};            ///< inside the chain's limits (2 pi shifts allowed)
  std::array<BranchStatus, Max> status{};
  std::array<double, Max> position_residual{};      ///< input units
  std::array<double, Max> orientation_residual{};   ///< rad
  std::array<int, Max> iterations{};                ///< Gauss-Newton steps taken
};

/// The result of FittedArm5's ik calls, and of FittedPanTilt::ik.
using FittedArm5Result = PolishedResult<5, Arm5Result::max_solutions>;
using FittedPanTiltResult = PolishedResult<2, PanTiltResult::max_solutions>;

/// An exact 5-revolute chain close to an Arm5, with the fitted nominal Arm5.
class FittedArm5 {
 public:
  /// Fits the nominal arm (see the header comment); throws std::invalid_argument if the
  /// chain is not of the Arm5 family within `tol`.  Nominal limits: the chain's where
  /// finite, else [-pi, pi].
  explicit FittedArm5(const Chain& chain, const FitTolerance& tol = {});
  /// From URDF text / file (kinematics' loader, base and tip links as there).
  static FittedArm5 from_urdf_string(const std::string& xml, const std::string& tip = "",
                                     const std::string& base = "", const FitTolerance& tol = {});
  static FittedArm5 from_urdf_file(const std::string& path, const std::string& tip = "",
                                   const std::string& base = "", const FitTolerance& tol = {});

  /// The fitted nominal arm, the exact chain, the fit's report and tolerance.
  [[nodiscard]] const Arm5& nominal() const noexcept { return nominal_; }
  [[nodiscard]] const Chain& chain() const noexcept { return *chain_; }
  [[nodiscard]] const FitReport& report() const noexcept { return report_; }
  [[nodiscard]] const FitTolerance& tolerance() const noexcept { return tol_; }
  /// The exact chain's tip pose (row-major 4x4) at q.
  void fk(const double q[5], double pose[16]) const noexcept;

  /// A pose target as Arm5::ik_pose takes it: the nominal tool-line branches
  /// (ik_pose with match_plane = false; where it gives fewer than 8, also the reach-extended
  /// arm's branches of the missing labels, see the header comment) polished on position and
  /// tool axis (5 rows);
  /// those whose gripper plane is then within options.plane_tol of the target's (x = +-n)
  /// are polished on the whole pose (6 rows: position, tool axis, wrist axis . x), the
  /// others get status other_plane; then the solutions from the extra seeds (see the header
  /// comment; entries from out.seeded on).  Orientation residual: the rotation angle between the
  /// frames, up to the sign of x and y.  Throws std::invalid_argument for a non-finite
  /// pose or one whose rotation is not orthonormal within 1e-6.
  void ik_pose(const double pose[16], FittedArm5Result& out, const PolishOptions& options = {}) const;
  /// An oriented tool line (p_t, l_t): the near-point branches of Arm5::ik_direction (and
  /// of the reach-extended arm, as ik_pose) polished on position and tool axis, then the
  /// solutions from the extra seeds (entries from out.seeded on).  Orientation residual: the
  /// angle between the tool axis and l_t.  Throws std::invalid_argument as Arm5::ik_direction.
  void ik_direction(const Eigen::Vector3d& pt, const Eigen::Vector3d& lt, FittedArm5Result& out,
                    const PolishOptions& options = {}) const;
  /// A tool line with a gripper plane (Arm5::ik_direction_plane): solved as the pose
  /// x = the normal made orthogonal to lt, z = lt (ik_pose).  Throws std::invalid_argument as
  /// Arm5::ik_direction_plane.
  void ik_direction_plane(const Eigen::Vector3d& pt, const Eigen::Vector3d& lt, const Eigen::Vector3d& normal,
                          FittedArm5Result& out, const PolishOptions& options = {}) const;
  /// Position p_t and gripper plane pi_t of normal n, the tool direction in it free (the
  /// 5-DOF case, eqs 96-101): every branch of Arm5::ik_position_plane (with
  /// options.plane_tol) polished on 5 rows: (p - p_t) / L, z . n and y . n (tool axis and
  /// wrist axis in pi_t), then the solutions from the extra seeds (see the header comment;
  /// entries from out.seeded on, each with a root number of its own).  Orientation residual:
  /// the angle between the gripper plane's normal x and +-n.  Throws std::invalid_argument as
  /// Arm5::ik_position_plane.
  void ik_position_plane(const Eigen::Vector3d& pt, const Eigen::Vector3d& normal, FittedArm5Result& out,
                         const PolishOptions& options = {}) const;
  /// Position only (Arm5::ik_position, touching a point): each branch of the nominal
  /// default wrist point polished on the 3 position rows alone, with minimum-norm steps
  /// (dq = -J^T (J J^T + lambda 1)^-1 r): the least change of the seed's orientation.
  /// Orientation residual: 0 (no orientation is asked).  Throws as Arm5::ik_position.
  void ik_position(const Eigen::Vector3d& pt, FittedArm5Result& out, const PolishOptions& options = {}) const;

 private:
  std::shared_ptr<const Chain> chain_;
  FitReport report_;  // before nominal_: the fit fills it
  FitTolerance tol_;
  Arm5 nominal_;
  // The nominal arm with d1, d2 stretched by (1 + rho), rho = min(0.1, 3 (max_offset /
  // min(d1, d2) + max_angle)): the seeds of branches the nominal arm misses because the
  // target lies just beyond its reach (a near-straight elbow).
  Arm5 extended_;
};

/// An exact 2-revolute chain close to a PanTilt, with the fitted nominal head.
class FittedPanTilt {
 public:
  /// Fits the nominal head; throws std::invalid_argument if the chain is not of the
  /// PanTilt family within `tol`.  Nominal limits as FittedArm5's.
  explicit FittedPanTilt(const Chain& chain, const FitTolerance& tol = {});
  static FittedPanTilt from_urdf_string(const std::string& xml, const std::string& tip = "",
                                        const std::string& base = "", const FitTolerance& tol = {});
  static FittedPanTilt from_urdf_file(const std::string& path, const std::string& tip = "",
                                      const std::string& base = "", const FitTolerance& tol = {});

  /// The fitted nominal head, the exact chain, the fit's report and tolerance.
  [[nodiscard]] const PanTilt& nominal() const noexcept { return nominal_; }
  [[nodiscard]] const Chain& chain() const noexcept { return *chain_; }
  [[nodiscard]] const FitReport& report() const noexcept { return report_; }
  [[nodiscard]] const FitTolerance& tolerance() const noexcept { return tol_; }
  /// The exact chain's camera pose (row-major 4x4) at q.
  void fk(const double q[2], double pose[16]) const noexcept;

  /// Fixate p_t: both nominal branches (PanTilt::ik) polished so that the exact chain's
  /// optical axis (camera z) passes through p_t (2 rows: p_t - c along camera x and y,
  /// over |p_t - c|).  Position residual: the distance of p_t from the optical axis;
  /// orientation residual: the angle between the axis and p_t - c; converged also needs
  /// p_t in front (z . (p_t - c) > 0).  Throws std::invalid_argument for a non-finite target.
  void ik(const Eigen::Vector3d& pt, FittedPanTiltResult& out, const PolishOptions& options = {}) const;

 private:
  std::shared_ptr<const Chain> chain_;
  FitReport report_;  // before nominal_: the fit fills it
  FitTolerance tol_;
  PanTilt nominal_;
};

}  // namespace cgakin
