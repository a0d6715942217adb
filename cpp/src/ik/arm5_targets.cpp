// The entry points of the 5-DOF IK for a pose, a tool line and a position
// (section 6.1 steps 1-5, section 8.1): step 1 (P_n2 = l_t ^ S_t, 76) here, steps
// 2-5 in arm5_wrist.cpp, the verdicts in arm5_reachability.cpp.
#include <Eigen/Cholesky>

#include "arm5_detail.hpp"
#include "cgakin/geometry/typed_meets.hpp"

namespace cgakin {

using namespace ik_detail;

void Arm5::ik_direction(const Eigen::Vector3d& ptv, const Eigen::Vector3d& lt, Arm5Result& out, bool both_points) const {
  require_finite(ptv.data(), 3, "target position");
  double t[3];
  require_unit(lt, "tool direction", t);
  const double* pt = ptv.data();
  out.count = 0;
  int rejected = 0;
  bool singular = false;
  if (theta1_free(ptv, Eigen::Vector3d(t[0], t[1], t[2]))) {  // a family in theta_1: every branch of theta_1 = 0
    const double ps[3] = {0.0, pt[1], 0.0}, ts = t[1] > 0.0 ? 1.0 : -1.0;
    const double near[3] = {0.0, pt[1] - d3_ * ts, 0.0}, far[3] = {0.0, pt[1] + d3_ * ts, 0.0};
    solve_from_wrist(near, ps, 0u, nullptr, 0.0, out, singular, rejected);
    if (both_points) solve_from_wrist(far, ps, arm5_branch::wrist_far, nullptr, 0.0, out, singular, rejected);
    finish_theta1_family(ps, ReachReason::direction_not_reachable, out);
    return;
  }
  // Step 1: P_n2 = l_t ^ S_t (76): the line through the sphere's centre p_t meets it in
  // p_t -+ d3 l_t (b = near, a = far).
  const PointPairPoints P = point_pair_of_line_and_sphere(ptv, Eigen::Vector3d(t[0], t[1], t[2]), ptv, d3_);
  solve_from_wrist(P.b.data(), pt, 0u, nullptr, 0.0, out, singular, rejected);
  if (both_points) solve_from_wrist(P.a.data(), pt, arm5_branch::wrist_far, nullptr, 0.0, out, singular, rejected);
  finish_verdict(*this, pt, ReachReason::direction_not_reachable, singular, out);
}

// ---------------------------------------------------------------- near-axis pose polishing
namespace {
using Residual = Eigen::Matrix<double, 7, 1>;

// Residual of a full pose target at q: position (3, in units of the arm's size L, so the
// residual and its tolerances are dimensionless), tool axis z (3) and the wrist axis
// (y column) against the gripper-plane normal x_T (1: y . x_T = 0 <=> x = +-x_T).
Residual pose_residual(const Arm5& arm, const double q[5], const double pt[3], const double z[3],
                       const double x[3]) noexcept {
  double F[16];
  arm.fk(q, F);
  Residual r;
  const double iL = 1.0 / arm.size();
  r << (F[3] - pt[0]) * iL, (F[7] - pt[1]) * iL, (F[11] - pt[2]) * iL, F[2] - z[0], F[6] - z[1], F[10] - z[2],
      F[1] * x[0] + F[5] * x[1] + F[9] * x[2];
  return r;
}

// Gauss-Newton on pose_residual (central differences of the FK); at most `steps` steps, each kept only if it lowers
// max |residual|.  Returns the final max |residual|.
double polish_pose(const Arm5& arm, std::array<double, 5>& q, const double pt[3], const double z[3], const double x[3],
                   int steps) noexcept {
  Residual r = pose_residual(arm, q.data(), pt, z, x);
  double err = r.cwiseAbs().maxCoeff();
  constexpr double hstep = ik_tol::polish_fd_step;
  for (int it = 0; it < steps && err > ik_tol::polish_converged; ++it) {
    Eigen::Matrix<double, 7, 5> J;
    for (int j = 0; j < 5; ++j) {
      std::array<double, 5> qp = q, qm = q;
      qp[j] += hstep, qm[j] -= hstep;
      J.col(j) = (pose_residual(arm, qp.data(), pt, z, x) - pose_residual(arm, qm.data(), pt, z, x)) / (2.0 * hstep);
    }
    // the normal equations (J^T J) dq = -J^T r, by Eigen's robust Cholesky (LDL^T, pivoting)
    const Eigen::Matrix<double, 5, 5> JtJ = J.transpose() * J;
    const Eigen::Matrix<double, 5, 1> dq = JtJ.ldlt().solve(-(J.transpose() * r));
    if (!dq.allFinite()) break;
    std::array<double, 5> qn;
    for (int c = 0; c < 5; ++c) qn[c] = wrap_angle(q[c] + dq[c]);
    const Residual rn = pose_residual(arm, qn.data(), pt, z, x);
    const double en = rn.cwiseAbs().maxCoeff();
    if (!(en < err)) break;
    q = qn;
    err = en;
    r = rn;
  }
  return err;
}
}  // namespace

void Arm5::ik_pose_near_axis(const double pt[3], const double z[3], const double x[3], Arm5Result& out,
                             int& rejected) const {
  // Just off l_y with a tilted tool: theta_1 = atan2 of p2's tiny offset is badly
  // conditioned.  Seeds: the on-axis construction (p2 moved onto l_y, theta_1 from the
  // plane condition per elbow) and the normal path's branches; each polished by
  // Gauss-Newton on the exact pose residual.
  const double p2[3] = {pt[0] - d3_ * z[0], pt[1] - d3_ * z[1], pt[2] - d3_ * z[2]};
  Arm5Result seeds;
  seeds.count = 0;
  bool sing_dummy = false;
  int rej_dummy = 0;
  const double p2s[3] = {0.0, p2[1], 0.0}, pts[3] = {d3_ * z[0], pt[1], d3_ * z[2]};
  solve_from_wrist(p2s, pts, 0u, x, ik_tol::near_axis_seed_sin, seeds, sing_dummy, rej_dummy);
  solve_from_wrist(p2, pt, 0u, x, ik_tol::near_axis_loose_sin, seeds, sing_dummy, rej_dummy);
  for (int i = 0; i < seeds.count && out.count < Arm5Result::max_solutions; ++i) {
    auto q = seeds.q[i];
    if (!(polish_pose(*this, q, pt, z, x, ik_tol::polish_steps) <= ik_tol::polish_accept)) continue;
    append_unique(out, q, seeds.branch[i], ik_tol::polished_duplicate_rad);
  }
  rejected += out.count == 0;
}

namespace {

// A pose target must be a rigid transform (ik_tol::rigid_pose): a scaled or sheared
// matrix is not a pose, and answering it "unreachable" would hide the mistake.
// Without match_plane only the z column (the tool direction) and p_t are used: then the
// last row and |z| = 1 are checked, not the x and y columns.
void require_rigid_pose(const double T[16], bool match_plane) {
  double defect = std::max({std::abs(T[12]), std::abs(T[13]), std::abs(T[14]), std::abs(T[15] - 1.0)});
  if (!match_plane) {
    defect = std::max(defect, std::abs(T[2] * T[2] + T[6] * T[6] + T[10] * T[10] - 1.0));
    if (!(defect <= ik_tol::rigid_pose))
      throw std::invalid_argument("target pose: not a pose (last row's departure from (0,0,0,1) or |z|^2 - 1: " +
                                  std::to_string(defect) + "; tolerance " + std::to_string(ik_tol::rigid_pose) + ")");
    return;
  }
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      const double rtr = T[a] * T[b] + T[4 + a] * T[4 + b] + T[8 + a] * T[8 + b];  // (R^T R)_ab
      defect = std::max(defect, std::abs(rtr - (a == b ? 1.0 : 0.0)));
    }
  const double det = T[0] * (T[5] * T[10] - T[6] * T[9]) - T[1] * (T[4] * T[10] - T[6] * T[8]) +
                     T[2] * (T[4] * T[9] - T[5] * T[8]);
  if (!(defect <= ik_tol::rigid_pose) || !(det > 0.0))
    throw std::invalid_argument("target pose: not a rigid transform (largest entry of |R^T R - 1| and of the last row's "
                                "departure from (0,0,0,1): " + std::to_string(defect) + ", det R = " +
                                std::to_string(det) + "; tolerance " + std::to_string(ik_tol::rigid_pose) + ")");
}

}  // namespace

void Arm5::ik_pose(const double pose[16], Arm5Result& out, bool match_plane, double plane_tol) const {
  require_finite(pose, 16, "target pose");
  require_rigid_pose(pose, match_plane);
  const double pt[3] = {pose[3], pose[7], pose[11]};
  double z[3] = {pose[2], pose[6], pose[10]}, x[3] = {pose[0], pose[4], pose[8]};
  const double nz = std::sqrt(dot3(z, z));
  if (!(nz > ik_tol::min_direction_norm)) throw std::invalid_argument("target pose: the tool direction (z column) is zero");
  for (double& v : z) v /= nz;
  // gripper-plane normal: the x column, made orthogonal to l_t
  const double xz = dot3(x, z);
  for (int i = 0; i < 3; ++i) x[i] -= xz * z[i];
  const double nx = std::sqrt(dot3(x, x));
  if (match_plane && !(nx > ik_tol::min_plane_normal))
    throw std::invalid_argument("target pose: the gripper-plane normal (x column) is zero or parallel to the tool direction (z column)");
  if (match_plane)
    for (double& v : x) v /= nx;
  out.count = 0;
  int rejected = 0;
  bool singular = false;
  const Eigen::Vector3d ptv(pt[0], pt[1], pt[2]);
  if (!match_plane && theta1_free(ptv, Eigen::Vector3d(z[0], z[1], z[2]))) {  // a family in theta_1
    const double ps[3] = {0.0, pt[1], 0.0}, near[3] = {0.0, pt[1] - d3_ * (z[1] > 0.0 ? 1.0 : -1.0), 0.0};
    solve_from_wrist(near, ps, 0u, nullptr, 0.0, out, singular, rejected);
    finish_theta1_family(ps, ReachReason::direction_not_reachable, out);
    return;
  }
  // Step 1 with an oriented tool line: the near point of P_n2 = l_t ^ S_t (76).
  const double p2[3] = {pt[0] - d3_ * z[0], pt[1] - d3_ * z[1], pt[2] - d3_ * z[2]};
  const double scale = size(), rho2 = norm2d(p2[0], p2[2]);
  if (match_plane && rho2 > ik_tol::on_axis_rel * scale && rho2 <= near_axis_pose_rel * scale &&
      norm2d(z[0], z[2]) > ik_tol::vertical_unit) {
    ik_pose_near_axis(pt, z, x, out, rejected);
  } else {
    solve_from_wrist(p2, pt, 0u, match_plane ? x : nullptr, std::sin(plane_tol), out, singular, rejected);
  }
  finish_verdict(*this, pt, rejected ? ReachReason::orientation_not_reachable : ReachReason::direction_not_reachable,
                 singular, out, rejected != 0);
}

void Arm5::ik_direction_plane(const Eigen::Vector3d& pt, const Eigen::Vector3d& lt, const Eigen::Vector3d& normal,
                              Arm5Result& out, double plane_tol) const {
  require_finite(pt.data(), 3, "target position");
  double u[3], n[3];
  require_unit(lt, "tool direction", u);
  require_unit(normal, "plane normal", n);
  const double nu = dot3(n, u);
  const double x[3] = {n[0] - nu * u[0], n[1] - nu * u[1], n[2] - nu * u[2]};
  const double nx = std::sqrt(dot3(x, x));
  if (!(nx > ik_tol::min_plane_normal))
    throw std::invalid_argument("plane: the direction l_t must lie in the gripper plane (normal parallel to l_t)");
  if (std::abs(nu) > std::sin(plane_tol))
    throw std::invalid_argument("plane: the direction l_t does not lie in the gripper plane pi_t (|n . l_t| = " +
                                std::to_string(std::abs(nu)) + ")");
  // The pose of fk's convention: x = the normal, z = l_t, y = z x x, origin p_t.
  const double X[3] = {x[0] / nx, x[1] / nx, x[2] / nx};
  double Y[3];
  cross3(u, X, Y);
  const double pose[16] = {X[0], Y[0], u[0], pt[0], X[1], Y[1], u[1], pt[1], X[2], Y[2], u[2], pt[2], 0, 0, 0, 1};
  ik_pose(pose, out, true, plane_tol);
}

void Arm5::ik_position(const Eigen::Vector3d& ptv, Arm5Result& out) const {
  require_finite(ptv.data(), 3, "target position");
  const double* pt = ptv.data();
  out.count = 0;
  int rejected = 0;
  const PositionVerdict v = position_verdict(*this, pt);
  out.reach = v.reach;
  out.reason = v.reason;
  if (v.reach == Reach::unreachable) return;
  Eigen::Vector3d p2;
  bool singular = false;
  if (theta1_free(ptv)) {  // a family in theta_1: the default wrist point and every branch of theta_1 = 0
    const double ps[3] = {0.0, pt[1], 0.0};
    if (default_wrist_point(Eigen::Vector3d(ps[0], ps[1], ps[2]), p2))
      solve_from_wrist(p2.data(), ps, 0u, nullptr, 0.0, out, singular, rejected);
    finish_theta1_family(ps, ReachReason::beyond_outer_sphere, out);
    if (out.count == 0) out.reason = ReachReason::beyond_outer_sphere;
    return;
  }
  if (!default_wrist_point(ptv, p2)) {  // only if r0 > d1 + d2 (no in-plane wrist point)
    out.reach = Reach::unreachable;
    out.reason = ReachReason::beyond_outer_sphere;
    return;
  }
  solve_from_wrist(p2.data(), pt, 0u, nullptr, 0.0, out, singular, rejected);
  finish_limits(out);
  if (v.on_axis) {
    out.reach = Reach::singular_base_axis;
    out.reason = ReachReason::target_on_base_axis;
  } else if (singular) {
    out.reach = Reach::singular_base_axis;
    out.reason = ReachReason::wrist_on_base_axis;
  }
  if (out.count == 0) {
    out.reach = Reach::unreachable;
    out.reason = ReachReason::beyond_outer_sphere;
  }
}

}  // namespace cgakin
