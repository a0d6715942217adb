// Manipulation tasks by geometric primitives (paper section 8, eqs 119-124):
// touching a point (8.1), following the line where two planes meet (8.2, Figs
// 17-19), following a sphere at a fixed distance (8.3, Figs 20-21).
//
// Every task returns its construction (the planes, lines and spheres as IPNS
// Multivectors, the paper's plain symbols; OPNS where the paper stars them), the
// Cartesian path (tool point p_t and wrist point p_2 of each waypoint), the joint
// path, and the reachability of each waypoint.  Unreachable waypoints keep their
// place in the path with NaN joints and reachable = false; the stretches of them
// are listed.  Degenerate input (parallel planes, coplanar sphere points) is a
// status, not an exception.  World frame y up (the paper's arm).
//
// Joint paths.  At each waypoint Arm5::ik_direction with the tool line from p_2 to
// p_t gives every branch; among the branches within the limits the sequence with the
// least total squared joint motion from q_current through the reachable waypoints is
// taken (dynamic programming over the branches; a greedy nearest-branch choice can run
// into a joint limit and force an unwinding later).  TaskPath::joint_step shows the
// reconfigurations that remain.
//
// Departures from the printed equations (docs/paper-errata.md):
//   (8.2) T1 = 1 + gamma e2 einf moves by -2 gamma e2, T2 = 1 + d3 e2 einf by -2 d3 e2:
//         the 1/2 is missing and the sign flipped.  Used: translator(gamma e2), translator(d3 e2).
//   (8.2) T_L = 1 - Delta_L l einf multiplies by the line l, not its direction: it is not
//         a translator (a scalar plus a trivector).  Used: translator(Delta_L u), u = l's direction.
//   (121)-(122) D S ~D with the dilator about the origin moves the centre to factor * c.
//         Used: the dilator about the sphere's own centre (versors.hpp dilator(c, factor)).
//   (119)-(120) the E belongs inside the exponential (as in versors.hpp).
#pragma once

#include "cgakin/algebra/layer.hpp"
CGAKIN_LAYER(6, control);

#include <Eigen/Core>
#include <array>
#include <utility>
#include <vector>

#include "cgakin/algebra/motor.hpp"
#include "cgakin/algebra/multivector.hpp"
#include "cgakin/ik/arm5.hpp"

namespace cgakin {

/// Outcome of a task.
enum class TaskStatus : int {
  ok = 0,                  ///< every waypoint reachable
  partly_unreachable = 1,  ///< some waypoints unreachable (see TaskPath::unreachable_stretches)
  unreachable = 2,         ///< no waypoint reachable
  parallel_planes = 3,     ///< weld: the planes are parallel, they have no line in common
  coincident_planes = 4,   ///< weld: the two planes are the same plane
  vertical_line = 5,       ///< weld: l is vertical, so l' and l'' (translated along e2) are l itself
  collinear_points = 6,    ///< weld: three points of a plane are collinear (no plane)
  coplanar_points = 7      ///< sphere: the four points are coplanar (no sphere)
};
[[nodiscard]] const char* task_status_name(TaskStatus s) noexcept;

/// Waypoints of a task (all vectors of the same length).
struct TaskPath {
  std::vector<Eigen::Vector3d> p_t;        ///< tool points (the Cartesian path)
  std::vector<Eigen::Vector3d> p_2;        ///< wrist points: the tool line runs p_2 -> p_t
  std::vector<std::array<double, 5>> q;    ///< joints of each waypoint (NaN where unreachable)
  std::vector<unsigned> branch;            ///< Arm5 branch bits of q
  std::vector<Reach> reach;                ///< Arm5's verdict of each waypoint
  std::vector<char> reachable;             ///< a branch within the limits exists
  /// max_i |q_i - q_prev_i| from the previous reachable waypoint (the first: from
  /// q_current); 0 where unreachable.  A large value is a reconfiguration (another branch,
  /// or a joint unwinding at its limit): the straight joint motion between these two
  /// waypoints does not follow the Cartesian path.
  std::vector<double> joint_step;
  std::vector<std::pair<int, int>> unreachable_stretches;  ///< [first, last] index ranges
  [[nodiscard]] int size() const noexcept { return static_cast<int>(p_t.size()); }
};

/// Touching a point (section 8.1).
struct TouchTask {
  Reach reach = Reach::unreachable;   ///< verdict of p_t (S_t against S_e, Figs 14-15)
  ReachReason reason = ReachReason::none;
  Arm5Result branches;                ///< every IK branch of Arm5::ik_position (the upper point p2)
  int chosen = -1;                    ///< the branch within the limits nearest to q_current (-1: none)
  std::array<double, 5> q_goal{};     ///< its joints (NaN if none)
  Multivector S_t;                    ///< p_t - 1/2 d3^2 einf
  Multivector S_e;                    ///< p0 - 1/2 (d1 + d2)^2 einf, p0 the chosen branch's shoulder (else q_current's)
  /// Joints interpolated linearly from q_current to q_goal (steps + 1 rows; p_t, p_2 their
  /// fk; all reachable).  Empty if no branch.
  TaskPath path;
};
/// p_t (e.g. triangulated) -> verdict, every branch, the nearest branch within the
/// limits, and a joint path of `steps` equal joint increments (steps >= 1).  Throws
/// std::invalid_argument for non-finite input or steps < 1.
[[nodiscard]] TouchTask touch_point(const Arm5& arm, const Eigen::Vector3d& p_t, const std::array<double, 5>& q_current,
                                    int steps = 20);

/// Options of the weld-line task.
struct WeldOptions {
  double gamma = 0.02;                                  ///< height of the tool point above l (along e2)
  Eigen::Vector3d from = Eigen::Vector3d::Zero();       ///< the path starts at the foot of `from` on l ...
  Eigen::Vector3d to = Eigen::Vector3d::Zero();         ///< ... and ends at the foot of `to`
  int steps = 20;                                       ///< number of T_L steps (steps + 1 waypoints)
};

/// Following the line of two planes (section 8.2).
struct WeldTask {
  TaskStatus status = TaskStatus::ok;
  Multivector pi_a_opns, pi_b_opns;  ///< x1 ^ x2 ^ x3 ^ einf of each plane
  Multivector pi_a, pi_b;            ///< their IPNS forms, unit normal
  Multivector l;                     ///< l = pi_a ^ pi_b (the meet), IPNS, unit direction
  Multivector l1, l2;                ///< l' = T1 l ~T1, l'' = T2 l' ~T2 (IPNS)
  Motor T1, T2, T_L;                 ///< translator(gamma e2), translator(d3 e2), translator(Delta_L u)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();      ///< the point of l nearest the origin
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  ///< unit direction of l, from `from` to `to`
  TaskPath path;                     ///< p_t on l', p_2 on l'' (tool pointing down, -e2)
};
/// Three points on each plane -> planes, their line, the guide lines and the path.
/// Throws std::invalid_argument for non-finite input, steps < 1, gamma < 0.
[[nodiscard]] WeldTask weld_path(const Arm5& arm, const std::array<Eigen::Vector3d, 3>& plane_a,
                                 const std::array<Eigen::Vector3d, 3>& plane_b, const WeldOptions& options,
                                 const std::array<double, 5>& q_current);

/// Following a sphere (section 8.3).
struct SphereTask {
  TaskStatus status = TaskStatus::ok;
  Multivector S_opns;               ///< S* = x1 ^ x2 ^ x3 ^ x4 (21)
  Multivector S;                    ///< its IPNS form, e_inf . S = -1
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
  Multivector D_gamma, D_d;         ///< (119)-(120) dilators about the centre c (not the origin)
  Multivector S_1, S_2;             ///< (121)-(122) spheres of radii rho + gamma, rho + gamma + d3
  /// Waypoint k is p_t = M1(azimuth) M1(polar) p_s1 (~...) (123) with p_s1 the upper point of
  /// S_1 (c + (rho + gamma) e2), M(polar) about the axis through c along e3 and M(azimuth)
  /// about the vertical axis through c; p_2 likewise on S_2 (124).  The tool points at c.
  TaskPath path;
};
/// Four points -> the sphere, its guide spheres, and the path over it at the given
/// (azimuth, polar) angles (rad; polar = 0 is the upper point).  Throws
/// std::invalid_argument for non-finite input or gamma < 0.
[[nodiscard]] SphereTask sphere_path(const Arm5& arm, const std::array<Eigen::Vector3d, 4>& points, double gamma,
                                     const std::vector<std::array<double, 2>>& angles,
                                     const std::array<double, 5>& q_current);

}  // namespace cgakin
