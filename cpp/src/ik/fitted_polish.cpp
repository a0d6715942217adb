// The closed-form branches of the nominal Arm5 / PanTilt polished by damped Gauss-Newton
// on the exact chain (see cgakin/ik/fitted_arm.hpp): the residuals, their Jacobians
// from the line Jacobian (eqs 71-73), the Levenberg-Marquardt loop (fixed size, no
// allocation) and the per-branch bookkeeping.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cgakin/ik/fitted_arm.hpp"
#include "cgakin/ik/tolerances.hpp"
#include "fitted_detail.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "cgakin/numeric/angles.hpp"

namespace cgakin {

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using numeric::pi;
using numeric::two_pi;
using ik_detail::ArmKind;
using ik_detail::ArmTarget;

/// The tip frame (columns x, y, z), its origin and the columns (linear, angular) of the
/// frame Jacobian at the tip: column j = (n'_j x p + m'_j ; n'_j), L'_j = (n'_j, m'_j) the
/// axis of joint j at q (eq 71-73).  Fixed size: N = the chain's joints (no mimic).
template <int N>
struct TipJacobian {
  Mat3 R;
  Vec3 p;
  Eigen::Matrix<double, 3, N> Jv, Jw;
};

template <int N>
void tip_jacobian(const Chain& chain, const double* q, TipJacobian<N>& out, bool with_jacobian = true) noexcept {
  std::array<Motor, N> before;
  const Motor tip = with_jacobian
                        ? walk_joints(chain, q, [&](std::size_t j, const Motor& b, const Motor&) { before[j] = b; })
                        : tip_motor_unchecked(chain, q);
  double R[9];
  kin::motor_rotation(tip, R);
  out.R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R);
  motor_translation(tip, out.p.data());
  for (int j = 0; j < N && with_jacobian; ++j) {
    kin::motor_rotation(before[j], R);
    const LineBivector L = kin::transform_line(R, motor_translation(before[j]), chain.axes()[j]);
    const Vec3 n = kin::line_direction(L), m(L.c[3], L.c[4], L.c[5]);
    out.Jw.col(j) = n;
    out.Jv.col(j) = n.cross(out.p) + m;
  }
}

/// Residual measures in the inputs' units (position) and rad (orientation).
struct Measure {
  double position = 0, orientation = 0;
  bool in_front = true;
};

/// Damped Gauss-Newton on r(q) (M rows, N joints): eval(q, r, J) returns the Measure (J
/// may be nullptr: the residual alone, for the halved trial steps).  A
/// step dq solves (J^T J + lambda 1) dq = -J^T r; it is tried whole, then halved up to
/// 4 times (keeping the Gauss-Newton direction, which near a singular configuration points
/// along the flat joint where a larger lambda would only creep); the first that lowers
/// |r| is taken and lambda returns to options.damping, else lambda grows (x 100).  Returns the steps
/// taken; q holds the best iterate, m its measure.  Fixed size: no allocation.
template <int M, int N, class Eval, class Done>
int polish(Eval&& eval, Done&& done, std::array<double, N>& q, Measure& m, const PolishOptions& o) noexcept {
  using VecM = Eigen::Matrix<double, M, 1>;
  using MatMN = Eigen::Matrix<double, M, N>;
  using VecN = Eigen::Matrix<double, N, 1>;
  VecM r, r2;
  MatMN J, J2;
  m = eval(q.data(), r, &J);
  double cost = r.squaredNorm(), lambda = o.damping;
  int it = 0;
  for (; it < o.max_iterations && !done(m); ++it) {
    VecN dq;
    if constexpr (M < N) {  // fewer rows than joints: the minimum-norm step (the same as the
      Eigen::Matrix<double, M, M> G = J * J.transpose();  // normal equations' by J^T (J J^T + l) = (J^T J + l) J^T,
      G.diagonal().array() += lambda;                    // without squaring a rank-deficient J^T J)
      dq = -J.transpose() * G.ldlt().solve(r);
    } else {
      Eigen::Matrix<double, N, N> H = J.transpose() * J;
      H.diagonal().array() += lambda;
      dq = -H.ldlt().solve(J.transpose() * r);
    }
    if (!dq.allFinite()) break;
    bool taken = false;
    double step = 1.0;
    for (int half = 0; half <= 4 && !taken; ++half, step *= 0.5) {
      std::array<double, N> qn;
      for (int j = 0; j < N; ++j) qn[j] = q[j] + step * dq[j];
      const Measure mn = eval(qn.data(), r2, half ? nullptr : &J2);
      if (r2.squaredNorm() < cost) {
        q = qn, r = r2, m = mn, cost = r.squaredNorm();
        if (half)
          eval(q.data(), r2, &J);
        else
          J = J2;
        taken = true;
      }
    }
    if (taken) {
      lambda = o.damping;  // back to Gauss-Newton: a lingering lambda would converge only linearly
    } else {
      lambda *= 100.0;
      if (lambda > 1e6) break;  // stuck: no descent even with tiny steps
    }
  }
  return it;
}

/// The rotation angle between two frames (columns), accurate at small angles.
double rotation_angle(const Mat3& A, const Mat3& B) noexcept {
  const Mat3 Rr = A.transpose() * B;
  const Vec3 v(Rr(2, 1) - Rr(1, 2), Rr(0, 2) - Rr(2, 0), Rr(1, 0) - Rr(0, 1));
  return std::atan2(0.5 * v.norm(), 0.5 * (Rr.trace() - 1.0));
}

/// Wrap into (-pi, pi], then shift by 2 pi into the chain's limits where that helps.
template <int Dof, int Max>
void finish(const Chain& chain, PolishedResult<Dof, Max>& out) noexcept {
  out.converged = out.lost = 0;
  for (int k = 0; k < out.count; ++k) {
    bool ok = true;
    for (int j = 0; j < Dof; ++j) {
      double& a = out.q[k][j];
      a = numeric::wrap_angle(a);
      const double lo = chain.joint(j).lower, hi = chain.joint(j).upper;
      if (a >= lo && a <= hi) continue;
      if (a - two_pi >= lo && a - two_pi <= hi)
        a -= two_pi;
      else if (a + two_pi >= lo && a + two_pi <= hi)
        a += two_pi;
      else
        ok = false;
    }
    out.within_limits[k] = ok;
    if (out.status[k] != BranchStatus::converged) continue;
    for (int e = 0; e < k; ++e) {  // an earlier converged branch with the same angles
      if (out.status[e] != BranchStatus::converged) continue;
      bool same = true;
      for (int j = 0; j < Dof && same; ++j)
        same = std::abs(numeric::wrap_angle(out.q[k][j] - out.q[e][j])) <= ik_tol::polished_duplicate_rad;
      if (same) {
        out.status[k] = BranchStatus::duplicate;
        break;
      }
    }
  }
  for (int k = 0; k < out.count; ++k) {
    out.converged += out.status[k] == BranchStatus::converged;
    out.lost += out.status[k] == BranchStatus::lost;
  }
}

void check_options(const PolishOptions& o) {
  if (o.max_iterations < 0 || !(o.tol_rel > 0) || !(o.tol_rad > 0) || !(o.damping >= 0) || !(o.plane_tol >= 0) ||
      !std::isfinite(o.tol_rel + o.tol_rad + o.damping + o.plane_tol))
    throw std::invalid_argument("PolishOptions: max_iterations >= 0, tol_rel > 0, tol_rad > 0, damping >= 0 and plane_tol >= 0 "
                                "must hold (finite)");
}

// Rows: (p - p_T) / L (3), z . a, z . b (tool axis), and with Rows = 6 also y . x_T
// (the wrist axis in the target's gripper plane).  Measure: |p - p_T|; the angle of z to
// z_T (Rows = 5) or the rotation angle of the frame to the target's up to the sign of x
// and y (Rows = 6).
template <int Rows>
Measure arm_residual(const Chain& chain, const ArmTarget& T, double L, const double* q,
                     Eigen::Matrix<double, Rows, 1>& r, Eigen::Matrix<double, Rows, 5>* J) noexcept {
  TipJacobian<5> f;
  tip_jacobian<5>(chain, q, f, J != nullptr);
  const Vec3 x = f.R.col(0), y = f.R.col(1), z = f.R.col(2);
  r.template head<3>() = (f.p - T.p) / L;
  r[3] = z.dot(T.a), r[4] = z.dot(T.b);
  if (J) {
    J->template topRows<3>() = f.Jv / L;
    J->row(3) = z.cross(T.a).transpose() * f.Jw;  // d(z . a) = (w x z) . a = w . (z x a)
    J->row(4) = z.cross(T.b).transpose() * f.Jw;
  }
  Measure m;
  m.position = (f.p - T.p).norm();
  if constexpr (Rows == 6) {
    r[5] = y.dot(T.a);
    if (J) J->row(5) = y.cross(T.a).transpose() * f.Jw;
    Mat3 RT;
    RT << T.a, T.b, T.z;
    Mat3 flipped = f.R;
    flipped.col(0) = -x, flipped.col(1) = -y;
    m.orientation = std::min(rotation_angle(RT, f.R), rotation_angle(RT, flipped));
  } else {
    m.orientation = std::atan2(z.cross(T.z).norm(), z.dot(T.z));
  }
  return m;
}

// Position + gripper plane (96-101), rows (p - p_T) / L (3), z . n, y . n: the tool axis and
// the wrist axis in pi_t (x along +-n).  Position only: the first 3 rows.  Measure: |p - p_T|
// and the angle between x and +-n (0 for position only).
template <int Rows>
Measure plane_residual(const Chain& chain, const ArmTarget& T, double L, const double* q,
                       Eigen::Matrix<double, Rows, 1>& r, Eigen::Matrix<double, Rows, 5>* J) noexcept {
  TipJacobian<5> f;
  tip_jacobian<5>(chain, q, f, J != nullptr);
  r.template head<3>() = (f.p - T.p) / L;
  if (J) J->template topRows<3>() = f.Jv / L;
  Measure m;
  m.position = (f.p - T.p).norm();
  if constexpr (Rows == 5) {
    const Vec3 x = f.R.col(0), y = f.R.col(1), z = f.R.col(2);
    r[3] = z.dot(T.a), r[4] = y.dot(T.a);
    if (J) {
      J->row(3) = z.cross(T.a).transpose() * f.Jw;  // d(z . n) = (w x z) . n = w . (z x n)
      J->row(4) = y.cross(T.a).transpose() * f.Jw;
    }
    m.orientation = std::atan2(x.cross(T.a).norm(), std::abs(x.dot(T.a)));
  }
  return m;
}

// Polishes one seed towards T into slot k: tool line; for a pose then the gripper plane;
// position + plane or position alone on their own rows.
void polish_arm_branch(const Chain& chain, const ArmTarget& T, ArmKind kind, double L, const std::array<double, 5>& seed,
                       unsigned bits, int k, FittedArm5Result& out, const PolishOptions& o) noexcept {
  auto done = [&](const Measure& m) { return m.position <= o.tol_rel * L && m.orientation <= o.tol_rad; };
  const bool pose = kind == ArmKind::pose;
  std::array<double, 5> q = seed;
  Measure m;
  out.branch[k] = bits;
  if (kind == ArmKind::plane)
    out.iterations[k] = polish<5, 5>(
        [&](const double* qq, Eigen::Matrix<double, 5, 1>& r, Eigen::Matrix<double, 5, 5>* J) {
          return plane_residual<5>(chain, T, L, qq, r, J);
        },
        done, q, m, o);
  else if (kind == ArmKind::position)
    out.iterations[k] = polish<3, 5>(
        [&](const double* qq, Eigen::Matrix<double, 3, 1>& r, Eigen::Matrix<double, 3, 5>* J) {
          return plane_residual<3>(chain, T, L, qq, r, J);
        },
        done, q, m, o);
  else
    out.iterations[k] = polish<5, 5>(
        [&](const double* qq, Eigen::Matrix<double, 5, 1>& r, Eigen::Matrix<double, 5, 5>* J) {
          return arm_residual<5>(chain, T, L, qq, r, J);
        },
        done, q, m, o);
  out.status[k] = done(m) ? BranchStatus::converged : BranchStatus::lost;
  if (pose && out.status[k] == BranchStatus::converged) {
    Eigen::Matrix<double, 6, 1> r6;
    Eigen::Matrix<double, 6, 5> J6;
    m = arm_residual<6>(chain, T, L, q.data(), r6, &J6);
    if (std::asin(std::min(1.0, std::abs(r6[5]))) > o.plane_tol) {
      out.status[k] = BranchStatus::other_plane;
    } else {
      out.iterations[k] += polish<6, 5>(
          [&](const double* qq, Eigen::Matrix<double, 6, 1>& r, Eigen::Matrix<double, 6, 5>* J) {
            return arm_residual<6>(chain, T, L, qq, r, J);
          },
          done, q, m, o);
      out.status[k] = done(m) ? BranchStatus::converged : BranchStatus::lost;
    }
  }
  out.q[k] = q;
  out.position_residual[k] = m.position;
  out.orientation_residual[k] = m.orientation;
}

// Polishes every seed of the nominal arm, then the branches of the reach-extended arm
// (`more`) whose labels the nominal arm did not give: the exact chain's target may lie just
// outside the nominal workspace for a branch with a near-straight elbow.
void polish_arm(const Chain& chain, const ArmTarget& T, ArmKind kind, double L, const Arm5Result& seeds,
                const Arm5Result& more, FittedArm5Result& out, const PolishOptions& o) noexcept {
  out.reach = seeds.reach, out.reason = seeds.reason, out.count = 0;
  for (int k = 0; k < seeds.count; ++k) polish_arm_branch(chain, T, kind, L, seeds.q[k], seeds.branch[k], out.count++, out, o);
  for (int m = 0; m < more.count && out.count < FittedArm5Result::max_solutions; ++m) {
    bool seen = false;
    for (int k = 0; k < seeds.count && !seen; ++k) seen = seeds.branch[k] == more.branch[m];
    if (!seen) polish_arm_branch(chain, T, kind, L, more.q[m], more.branch[m], out.count++, out, o);
  }
  out.seeded = out.count;
  finish(chain, out);
}

}  // namespace

namespace ik_detail {

// Extra seeds (not branches of the nominal arm at the target: fold, reach-extended,
// corrected-target, partner and twin seeds): each is polished with 3 x the iterations and kept
// only if it converges onto a new solution (labelled with its seed's bits and the next root
// number, ++roots); with `mirror`, from a converged one q1 of seed q0 the reflection
// q0 + (q0 - q1) is tried as well (near a fold the two roots of a pair lie on either side of
// the fold point).  Then finish again.
void polish_extra(const Chain& chain, const ArmTarget& T, ArmKind kind, double L, const Arm5Result& extra, bool mirror,
                  int& roots, FittedArm5Result& out, const PolishOptions& o) noexcept {
  PolishOptions o3 = o;
  o3.max_iterations = 3 * o.max_iterations;
  auto keep = [&](const std::array<double, 5>& seed, unsigned bits) {
    const int k = out.count;
    if (k >= FittedArm5Result::max_solutions) return;
    polish_arm_branch(chain, T, kind, L, seed, bits, k, out, o3);
    if (out.status[k] != BranchStatus::converged) return;
    for (int e = 0; e < k; ++e) {
      if (out.status[e] != BranchStatus::converged) continue;
      bool same = true;
      for (int j = 0; j < 5 && same; ++j)
        same = std::abs(numeric::wrap_angle(out.q[k][j] - out.q[e][j])) <= ik_tol::polished_duplicate_rad;
      if (same) return;
    }
    out.branch[k] = (bits & 15u) | (static_cast<unsigned>(++roots) << 4);  // a root number of its own
    ++out.count;
  };
  for (int m = 0; m < extra.count; ++m) {
    const int k = out.count;
    keep(extra.q[m], extra.branch[m]);  // converged, kept or a duplicate: slot k holds it
    if (!mirror || k >= FittedArm5Result::max_solutions || out.status[k] != BranchStatus::converged) continue;
    const std::array<double, 5> q1 = out.q[k];
    std::array<double, 5> reflected;
    for (int j = 0; j < 5; ++j) reflected[j] = extra.q[m][j] + numeric::wrap_angle(extra.q[m][j] - q1[j]);
    keep(reflected, extra.branch[m]);
  }
  finish(chain, out);
}

// The fold partner of a solution q1 of a position + plane or tool-line target: where the
// Jacobian J = U S V^T of the 5 rows (plane_residual<5> or arm_residual<5>) is nearly singular
// (sigma_min < 0.1, a near-double root), the second root of the pair lies along v = v_min at
// s* = -2 sigma_min / (u_min . r_vv) (the quadratic model r(q1 + s v) = s sigma u + s^2 r_vv / 2
// projected on u; r_vv by central differences), closer than 0.5 rad.  Returns false where no partner is predicted.
bool fold_partner(const Chain& chain, const ArmTarget& T, ArmKind kind, double L, const std::array<double, 5>& q1,
                  std::array<double, 5>& seed, double* sigma_min) noexcept {
  Eigen::Matrix<double, 5, 1> r, rp, rm;
  Eigen::Matrix<double, 5, 5> J;
  auto res = [&](const double* q, Eigen::Matrix<double, 5, 1>& rr, Eigen::Matrix<double, 5, 5>* JJ) {
    if (kind == ArmKind::plane) return plane_residual<5>(chain, T, L, q, rr, JJ);
    return arm_residual<5>(chain, T, L, q, rr, JJ);  // the tool line (a pose's first rows)
  };
  res(q1.data(), r, &J);
  // v_min and sigma_min by inverse iteration on J^T J (a few LDLT solves; converges fast where
  // sigma_min is well below the next singular value, the case of interest)
  Eigen::Matrix<double, 5, 5> H = J.transpose() * J;
  H.diagonal().array() += 1e-14;
  const Eigen::LDLT<Eigen::Matrix<double, 5, 5>> ldlt(H);
  Eigen::Matrix<double, 5, 1> v = Eigen::Matrix<double, 5, 1>::Constant(1.0 / std::sqrt(5.0));
  for (int it = 0; it < 4; ++it) v = ldlt.solve(v).normalized();
  if (sigma_min) *sigma_min = NAN;
  if (!v.allFinite()) return false;
  const Eigen::Matrix<double, 5, 1> Jv = J * v;
  const double sigma = Jv.norm();
  if (sigma_min) *sigma_min = sigma;
  if (!(sigma < 0.1) || !(sigma > 0.0)) return false;
  const Eigen::Matrix<double, 5, 1> u = Jv / sigma;
  constexpr double h = 1e-3;
  std::array<double, 5> qp = q1, qm = q1;
  for (int j = 0; j < 5; ++j) qp[j] += h * v[j], qm[j] -= h * v[j];
  res(qp.data(), rp, nullptr);
  res(qm.data(), rm, nullptr);
  const double curvature = u.dot(rp + rm - 2.0 * r) / (h * h);
  const double s = -2.0 * sigma / curvature;  // u . J v = sigma
  if (!(std::abs(s) < 0.5) || !(std::abs(s) > 10 * h)) return false;
  for (int j = 0; j < 5; ++j) seed[j] = q1[j] + s * v[j];
  return true;
}

}  // namespace ik_detail

namespace {

// The extra seeds of a position + plane target, after the nominal branches (see the header):
// the nominal roots at the corrected target of each lost branch; the fold seeds of the
// nominal condition within `depth` (with reflections, and the corrected target of each that
// gives no new solution); the reach-extended arm's roots; the fold partner of every solution;
// the wrist twin (theta_4 + pi, -theta_5) of every solution from an extra seed.  `roots`: the
// largest root number so far (every kept entry takes the next one).
void polish_plane_extras(const Chain& chain, const Arm5& nominal, const Arm5& extended, const ArmTarget& T, double L,
                         double depth, int roots, FittedArm5Result& out, const PolishOptions& o) noexcept {
  auto corrected = [&](const std::array<double, 5>& q) {
    Vec3 p, n, z;
    ik_detail::corrected_target(chain, nominal, q.data(), T, p, n, z);
    Arm5Result s;
    try {
      nominal.ik_position_plane(p, n, s, o.plane_tol);
    } catch (const std::exception&) {
      return;  // not expected: the corrected target is finite and n a unit vector
    }
    ik_detail::polish_extra(chain, T, ArmKind::plane, L, s, false, roots, out, o);
  };
  const int count0 = out.count;
  for (int k = 0; k < count0; ++k)
    if (out.status[k] == BranchStatus::lost) corrected(out.q[k]);
  Arm5Result seeds, one;
  seeds.count = 0;
  ik_detail::plane_fold_seeds(nominal, T.p.data(), T.a.data(), depth, roots, seeds);
  for (int m = 0; m < seeds.count; ++m) {  // a fold seed that gives no new solution: correct it
    one.count = 1;
    one.q[0] = seeds.q[m], one.branch[0] = seeds.branch[m];
    const int before = out.count;
    ik_detail::polish_extra(chain, T, ArmKind::plane, L, one, true, roots, out, o);
    if (out.count == before) corrected(seeds.q[m]);
  }
  try {  // the reach-extended arm's roots (all of them: a nearby arm's roots are seeds too)
    extended.ik_position_plane(T.p, T.a, seeds, o.plane_tol);
    ik_detail::polish_extra(chain, T, ArmKind::plane, L, seeds, false, roots, out, o);
  } catch (const std::exception&) {
  }
  for (int k = 0; k < out.count; ++k) {  // the entries added here are examined in turn
    std::array<double, 5> partner;
    if (out.status[k] != BranchStatus::converged ||
        !ik_detail::fold_partner(chain, T, ArmKind::plane, L, out.q[k], partner))
      continue;
    seeds.count = 1;
    seeds.q[0] = partner, seeds.branch[0] = out.branch[k];
    ik_detail::polish_extra(chain, T, ArmKind::plane, L, seeds, false, roots, out, o);
  }
  seeds.count = 0;
  for (int k = out.seeded; k < out.count && seeds.count < Arm5Result::max_solutions; ++k) {
    if (out.status[k] != BranchStatus::converged) continue;  // (the nominal seeds come in twins)
    std::array<double, 5> twin = out.q[k];
    twin[3] += pi, twin[4] = -twin[4];
    seeds.q[seeds.count] = twin;
    seeds.branch[seeds.count++] = out.branch[k] ^ arm5_branch::wrist_neg;
  }
  ik_detail::polish_extra(chain, T, ArmKind::plane, L, seeds, false, roots, out, o);
}

// The fold depth: how far out of its nominal place (sine) the chain's deviation can move an
// axis, with a margin of 5 (a tilt of max_angle, an offset of max_offset over the shortest link).
double fold_depth(const FitReport& f, const Arm5& a) noexcept {
  return std::min(0.5, 5.0 * (f.max_angle + f.max_offset / std::min({a.d1(), a.d2(), a.d3()})));
}

// Two unit vectors orthogonal to the unit z (and to each other).
void complete_basis(const Vec3& z, Vec3& a, Vec3& b) noexcept {
  a = (std::abs(z[0]) < 0.9 ? Vec3::UnitX() : Vec3::UnitY());
  a = (a - z * z.dot(a)).normalized();
  b = z.cross(a);
}

}  // namespace

void FittedArm5::fk(const double q[5], double pose[16]) const noexcept {
  kin::motor_to_matrix(tip_motor_unchecked(*chain_, q), pose);
}

void FittedArm5::ik_pose(const double pose[16], FittedArm5Result& out, const PolishOptions& o) const {
  check_options(o);
  for (int i = 0; i < 16; ++i)
    if (!std::isfinite(pose[i]))
      throw std::invalid_argument("FittedArm5.ik_pose: pose contains NaN or infinity (entry " + std::to_string(i) + ")");
  Mat3 R;
  R << pose[0], pose[1], pose[2], pose[4], pose[5], pose[6], pose[8], pose[9], pose[10];
  const double defect = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
  if (!(defect <= 1e-6) || R.determinant() < 0)
    throw std::invalid_argument("FittedArm5.ik_pose: the rotation part is not orthonormal with det +1 (max |R^T R - 1| = " +
                                std::to_string(defect) + ", tolerance 1e-6)");
  ArmTarget T;
  T.p = Vec3(pose[3], pose[7], pose[11]);
  T.z = R.col(2).normalized();
  T.a = (R.col(0) - T.z * T.z.dot(R.col(0))).normalized();
  T.b = T.z.cross(T.a);
  Arm5Result seeds, more;
  nominal_.ik_pose(pose, seeds, false);
  if (seeds.count < arm5_branch::pose_slots) extended_.ik_pose(pose, more, false);
  polish_arm(*chain_, T, ArmKind::pose, report_.size, seeds, more, out, o);
  if (o.extra_seeds) ik_detail::polish_line_extras(*chain_, nominal_, extended_, T, ArmKind::pose, report_.size,
                                                  fold_depth(report_, nominal_), 0, out, o);
}

void FittedArm5::ik_direction(const Eigen::Vector3d& pt, const Eigen::Vector3d& lt, FittedArm5Result& out,
                              const PolishOptions& o) const {
  check_options(o);
  Arm5Result seeds, more;
  nominal_.ik_direction(pt, lt, seeds, false);  // checks the input
  if (seeds.count < arm5_branch::pose_slots) extended_.ik_direction(pt, lt, more, false);
  ArmTarget T;
  T.p = pt;
  T.z = lt.normalized();
  complete_basis(T.z, T.a, T.b);
  polish_arm(*chain_, T, ArmKind::line, report_.size, seeds, more, out, o);
  if (o.extra_seeds) ik_detail::polish_line_extras(*chain_, nominal_, extended_, T, ArmKind::line, report_.size,
                                                  fold_depth(report_, nominal_), 0, out, o);
}

void FittedArm5::ik_direction_plane(const Eigen::Vector3d& pt, const Eigen::Vector3d& lt, const Eigen::Vector3d& normal,
                                    FittedArm5Result& out, const PolishOptions& o) const {
  check_options(o);
  Arm5Result probe;
  nominal_.ik_direction_plane(pt, lt, normal, probe, o.plane_tol);  // checks the input as Arm5 does
  const Vec3 z = lt.normalized(), x = (normal - z * z.dot(normal)).normalized(), y = z.cross(x);
  const double pose[16] = {x[0], y[0], z[0], pt[0], x[1], y[1], z[1], pt[1], x[2], y[2], z[2], pt[2], 0, 0, 0, 1};
  ik_pose(pose, out, o);
}

void FittedArm5::ik_position_plane(const Eigen::Vector3d& pt, const Eigen::Vector3d& normal, FittedArm5Result& out,
                                   const PolishOptions& o) const {
  check_options(o);
  Arm5Result seeds, none;
  nominal_.ik_position_plane(pt, normal, seeds, o.plane_tol);  // checks the input
  ArmTarget T;
  T.p = pt;
  T.a = normal.normalized();
  polish_arm(*chain_, T, ArmKind::plane, report_.size, seeds, none, out, o);
  const double depth = fold_depth(report_, nominal_);  // how far out of pi_t the wrist axis can move
  int roots = 0;
  for (int k = 0; k < seeds.count; ++k) roots = std::max(roots, static_cast<int>(seeds.branch[k] >> 4));
  if (o.extra_seeds) polish_plane_extras(*chain_, nominal_, extended_, T, report_.size, depth, roots, out, o);
  if (out.reach == Reach::unreachable && out.converged > 0) {  // solutions from extra seeds only
    out.reach = nominal_.reachability(pt, &out.reason);
    if (out.reach == Reach::unreachable) out.reach = Reach::tangent, out.reason = ReachReason::touches_outer_sphere;
  }
}

void FittedArm5::ik_position(const Eigen::Vector3d& pt, FittedArm5Result& out, const PolishOptions& o) const {
  check_options(o);
  Arm5Result seeds, none;
  nominal_.ik_position(pt, seeds);  // checks the input
  ArmTarget T;
  T.p = pt;
  polish_arm(*chain_, T, ArmKind::position, report_.size, seeds, none, out, o);
}

void FittedPanTilt::fk(const double q[2], double pose[16]) const noexcept {
  kin::motor_to_matrix(tip_motor_unchecked(*chain_, q), pose);
}

void FittedPanTilt::ik(const Eigen::Vector3d& pt, FittedPanTiltResult& out, const PolishOptions& o) const {
  check_options(o);
  PanTiltResult seeds;
  nominal_.ik(pt, seeds);  // checks the input
  out.reach = seeds.reach, out.reason = seeds.reason, out.count = out.seeded = seeds.count;
  // Rows: (p_t - c) . x / D, (p_t - c) . y / D, D = |p_t - c| (the sines of the angle of the
  // optical axis to p_t - c).  d((p_t - c) . x) = -v . x + w . (x x (p_t - c)); the
  // derivative of 1/D multiplies a residual that vanishes at the solution and is left out.
  auto eval = [&](const double* q, Eigen::Matrix<double, 2, 1>& r, Eigen::Matrix<double, 2, 2>* J) {
    TipJacobian<2> f;
    tip_jacobian<2>(*chain_, q, f, J != nullptr);
    const Vec3 d = pt - f.p, x = f.R.col(0), y = f.R.col(1), z = f.R.col(2);
    const double D = std::max(d.norm(), 1e-300);
    r << d.dot(x) / D, d.dot(y) / D;
    if (J) {
      J->row(0) = (-x.transpose() * f.Jv + x.cross(d).transpose() * f.Jw) / D;
      J->row(1) = (-y.transpose() * f.Jv + y.cross(d).transpose() * f.Jw) / D;
    }
    Measure m;
    m.position = (d - z * z.dot(d)).norm();
    m.orientation = std::atan2(z.cross(d).norm(), z.dot(d));
    m.in_front = z.dot(d) > 0;
    return m;
  };
  auto done = [&](const Measure& m) { return m.in_front && m.orientation <= o.tol_rad; };
  for (int k = 0; k < seeds.count; ++k) {
    std::array<double, 2> q = seeds.q[k];
    Measure m;
    out.branch[k] = seeds.branch[k];
    out.iterations[k] = polish<2, 2>(eval, done, q, m, o);
    out.status[k] = done(m) ? BranchStatus::converged : BranchStatus::lost;
    out.q[k] = q;
    out.position_residual[k] = m.position;
    out.orientation_residual[k] = m.orientation;
  }
  finish(*chain_, out);
}

}  // namespace cgakin
