// The extra seeds of FittedArm5's tool-line and pose targets (see cgakin/ik/fitted_arm.hpp):
// after the nominal branches, seeds for the chain's roots that no nominal branch lies near
// (a lost branch's root moved by the chain's deviation, a root just beyond the nominal reach,
// the partner of a near-double root), each kept only if it converges onto a new solution.
// Also the rigid tip correction shared with the position + plane extras.
#include <Eigen/Dense>
#include <cmath>
#include <algorithm>
#include <exception>

#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "cgakin/numeric/angles.hpp"
#include "fitted_detail.hpp"

namespace cgakin::ik_detail {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

void corrected_target(const Chain& chain, const Arm5& nominal, const double* q, const ArmTarget& T, Vec3& p, Vec3& a,
                      Vec3& z) noexcept {
  double C[16], P[16];
  kin::motor_to_matrix(tip_motor_unchecked(chain, q), C);
  nominal.fk(q, P);
  Mat3 RC, RN;
  RC << C[0], C[1], C[2], C[4], C[5], C[6], C[8], C[9], C[10];
  RN << P[0], P[1], P[2], P[4], P[5], P[6], P[8], P[9], P[10];
  const Mat3 Rc = RN * RC.transpose();
  p = Rc * (T.p - Vec3(C[3], C[7], C[11])) + Vec3(P[3], P[7], P[11]);
  a = Rc * T.a;
  z = Rc * T.z;
}

// Tool line (l_t through p_t) or pose, after the nominal branches: the nominal near-point
// roots at the corrected target of each lost branch (a fixed-point step of "nominal solve,
// correct": where the chain's deviation moves a root out of the nominal seed's Gauss-Newton
// basin, near a singular configuration, the corrected target's root lies next to the chain's);
// the reach-extended arm's roots (all of them); for every solution of the tool line, the fold
// partner where its Jacobian is nearly singular (sigma_min < 0.1), and for a nominal solution
// with sigma_min < 0.05 also the root of its label at its corrected target and the rings of a
// nearly straight wrist (|theta_5| < r: theta_4 + j pi / 3, j = 1..5) and of a wrist point near
// l_y (rho(p2) < r L: theta_1 + j pi / 3), r = min(0.2, depth): there the chain can have roots
// around the ring that the nominal arm's pair does not seed (ring seeds polished with
// max_iterations in all, most are lost); the wrist twin (theta_4 + pi, -theta_5) of every solution from an
// extra seed.  A pose: these seeds of its tool line, each polished on the tool line and kept
// if new (the pose's other_plane entries count as known), then every new one polished on the
// pose (a tool-line root with another gripper plane can lie next to the pose's).
namespace {

void line_extras(const Chain& chain, const Arm5& nominal, const Arm5& extended, const ArmTarget& T, ArmKind kind,
                 double L, double depth, int& roots, FittedArm5Result& out, const PolishOptions& o) noexcept {
  Arm5Result seeds;
  // The near-point roots of `arm` at (p, z); with `label` < 16 only those of that branch label.
  auto roots_of = [&](const Arm5& arm, const Vec3& p, const Vec3& z, unsigned label) {
    try {
      arm.ik_direction(p, z, seeds, false);
    } catch (const std::exception&) {
      return;  // not expected: p is finite and z a unit vector
    }
    int n = 0;
    for (int m = 0; m < seeds.count; ++m)
      if (label >= 16 || (seeds.branch[m] & 15u) == label) seeds.q[n] = seeds.q[m], seeds.branch[n++] = seeds.branch[m];
    seeds.count = n;
    polish_extra(chain, T, kind, L, seeds, false, roots, out, o);
  };
  const double ring = std::min(0.2, depth);  // the rings' reach (rad, and over L)
  PolishOptions o_ring = o;  // ring seeds: polish_extra's 3 x, over 3 (most are lost, and cost)
  o_ring.max_iterations = std::max(1, o.max_iterations / 3);
  const int count0 = out.count;
  for (int k = 0; k < count0; ++k) {
    if (out.status[k] != BranchStatus::lost) continue;
    Vec3 p, a, z;
    corrected_target(chain, nominal, out.q[k].data(), T, p, a, z);
    roots_of(nominal, p, z, 16);
  }
  roots_of(extended, T.p, T.z, 16);
  for (int k = 0; k < out.count; ++k) {  // the entries added here are examined in turn
    std::array<double, 5> partner;
    double sigma = NAN;
    // (a pose's other_plane entries are solutions of its tool line: their partners count too)
    const bool on_line = out.status[k] == BranchStatus::converged || out.status[k] == BranchStatus::other_plane;
    if (!on_line) continue;
    const std::array<double, 5> qk = out.q[k];
    const unsigned bits = out.branch[k];
    if (fold_partner(chain, T, kind, L, qk, partner, &sigma)) {
      seeds.count = 1;
      seeds.q[0] = partner, seeds.branch[0] = bits;
      polish_extra(chain, T, kind, L, seeds, false, roots, out, o);
    }
    if (!(sigma < 0.05) || k >= count0) continue;
    // An ill-conditioned nominal solution: the nominal root of its label at its corrected target, and,
    // with a nearly straight wrist (theta_5 ~ 0, where theta_4 turns the tool axis about
    // itself), the ring theta_4 + j pi / 3.
    Vec3 p, a, z;
    corrected_target(chain, nominal, qk.data(), T, p, a, z);
    roots_of(nominal, p, z, bits & 15u);
    // ... and with the wrist point p2 near the base axis l_y (where theta_1 turns p2 about
    // itself), the ring theta_1 + j pi / 3.
    double P[16];
    nominal.fk(qk.data(), P);
    const double rho = std::hypot(P[3] - nominal.d3() * P[2], P[11] - nominal.d3() * P[10]);
    for (int joint : {3, 0}) {
      if (joint == 3 ? !(std::abs(qk[4]) < ring) : !(rho < ring * L)) continue;
      seeds.count = 0;
      for (int j = 1; j < 6; ++j) {
        seeds.q[seeds.count] = qk;
        seeds.q[seeds.count][joint] += j * numeric::pi / 3;
        seeds.branch[seeds.count++] = bits;
      }
      polish_extra(chain, T, kind, L, seeds, false, roots, out, o_ring);
    }
  }
  seeds.count = 0;
  for (int k = out.seeded; k < out.count && seeds.count < Arm5Result::max_solutions; ++k) {
    if (out.status[k] != BranchStatus::converged) continue;  // (the nominal seeds come in twins)
    std::array<double, 5> twin = out.q[k];
    twin[3] += numeric::pi, twin[4] = -twin[4];
    seeds.q[seeds.count] = twin;
    seeds.branch[seeds.count++] = out.branch[k] ^ arm5_branch::wrist_neg;
  }
  polish_extra(chain, T, kind, L, seeds, false, roots, out, o);
}

}  // namespace

void polish_line_extras(const Chain& chain, const Arm5& nominal, const Arm5& extended, const ArmTarget& T,
                        ArmKind kind, double L, double depth, int roots, FittedArm5Result& out,
                        const PolishOptions& o) noexcept {
  if (kind != ArmKind::pose) {
    line_extras(chain, nominal, extended, T, kind, L, depth, roots, out, o);
    return;
  }
  // A pose: the new solutions of its tool line (and their wrist twins), each polished on the pose.
  FittedArm5Result line = out;
  for (int k = 0; k < line.count; ++k)
    if (line.status[k] == BranchStatus::other_plane) line.status[k] = BranchStatus::converged;
  int line_roots = roots;
  line_extras(chain, nominal, extended, T, ArmKind::line, L, depth, line_roots, line, o);
  Arm5Result seeds;
  seeds.count = 0;
  for (int k = out.count; k < line.count && seeds.count < Arm5Result::max_solutions; ++k) {
    seeds.q[seeds.count] = line.q[k];
    seeds.branch[seeds.count++] = line.branch[k] & 15u;
  }
  polish_extra(chain, T, kind, L, seeds, false, roots, out, o);
}

}  // namespace cgakin::ik_detail
