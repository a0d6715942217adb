// Steps 2-5 of the 5-DOF IK from a known wrist point p2 (section 6.1, eqs 77-95).
//
// The hot path follows the paper's steps with the meets evaluated in closed form
// inside the plane pi_1, where every entity reduces to 2-D: writing u for the unit
// horizontal direction of pi_1, a point of pi_1 has meridian coordinates
// (s, y) = (x.u, x.e2).
//   step 2  pi_1* = l_y* ^ p2 (81); P_p0 = z_0 ^ pi_1 (82) = {r0 u + h e2, -r0 u + h e2}
//           (z_0 is the horizontal circle about l_y, pi_1 contains l_y);
//   step 3  P_n1 = S_1 ^ S_2 ^ pi_1 (85): the two circles |x - p0| = d1, |x - p2| = d2 in
//           pi_1 (geometry's point_pair_of_spheres_in_plane);
//   step 4  l_1, l_2, l_3, pi_3 (86-90): directions p1 - p0, p2 - p1, p_t - p2 and the
//           wrist axis w = normal of pi_3;
//   step 5  signed angles (91-95): every arccos(a.b) becomes atan2(|a x b| signed, a.b),
//           the sign taken about the joint's own axis, so that fk(ik(x)) = x
//           (docs/paper-errata.md, "(91)-(95)").
#include "arm5_detail.hpp"
#include "cgakin/geometry/typed_meets.hpp"

namespace cgakin {

using namespace ik_detail;

namespace {

// Up to 4 arm-plane directions u = (u_x, u_z) for p2 on l_y (pi_1 = l_y ^ p2 undefined).
struct ArmPlanes {
  double u[4][2];
  int count = 0;
};

// p2 on l_y, tool t tilted, gripper plane n given.  In the arm plane pi_1 (horizontal
// direction u_b of the branch's shoulder) p2 = (0, y2) in meridian coordinates, so the
// triangle p0 p1 p2 -- and with it l_2 = fs u_b + fy e2 -- does not depend on theta_1.
// The wrist axis (normal of pi_3 = plane(l_2, l_t)) lies in the gripper plane pi_t iff
// it is +-(l_t x n) =: +-w, i.e. iff l_2 . w = 0 (the normal n lies in pi_3):
//   fs (u_b . w_h) + fy w_y = 0,  w_h = (w_x, w_z) = R (cos psi, sin psi),
// so u_b . w_h / R = c0 = -fy w_y / (fs R) and u_b = c0 w_h/R +- sqrt(1 - c0^2) w_h_perp/R:
// two arm planes per elbow (none if |c0| > 1).  If fs = 0 or R = 0 the condition does
// not involve theta_1 (it holds for all or none): the caller keeps the plane through l_t.
void on_axis_plane_directions(const Arm5& arm, double y2, const double t[3], const double n[3], ArmPlanes& A) noexcept {
  const double r0 = arm.r0(), h = arm.h(), d1 = arm.d1(), d2 = arm.d2();
  double w[3];
  cross3(t, n, w);
  const double R = norm2d(w[0], w[2]);
  if (!(R > ik_tol::vertical_unit)) return;
  const PlanarPointPair P = point_pair_of_spheres_in_plane(r0, h, d1, 0.0, y2, d2, ik_tol::tangent_rel * d1 * d1);
  if (P.count == 0) return;
  const double hx = w[0] / R, hz = w[2] / R;
  for (int side = 0; side < P.count; ++side) {
    const double fs = -(side ? P.bs() : P.as()), fy = y2 - (side ? P.by() : P.ay());  // |.| = d2
    if (!(std::abs(fs) > ik_tol::straight_forearm * d2)) continue;
    double c0 = -fy * w[1] / (fs * R);
    if (std::abs(c0) > 1.0 + ik_tol::cosine_slack) continue;
    c0 = std::max(-1.0, std::min(1.0, c0));
    const double s0 = std::sqrt(std::max(0.0, 1.0 - c0 * c0));
    for (int pm = 0; pm < (s0 > 0.0 ? 2 : 1) && A.count < 4; ++pm) {
      const double sp = pm ? -s0 : s0;
      A.u[A.count][0] = c0 * hx - sp * hz;
      A.u[A.count][1] = c0 * hz + sp * hx;
      ++A.count;
    }
  }
}

// One branch of steps 3-5: its shoulder, elbow, the index of its triangle angles alpha,
// beta, gamma and of its theta_4, theta_5 in the atan2 batch, and the side of its elbow.
struct WristBranch {
  int shoulder, elbow, i_angles, sign, i45;
};

// Step 5 (91-95, signed) of branch B from the batch of angles A: appends the joint vector
// and its wrist twin (theta_4 + pi, -theta_5).  False if out is full.
bool emit_branch(const WristBranch& B, const double* A, unsigned far_bit, Arm5Result& out) noexcept {
  if (out.count + 2 > Arm5Result::max_solutions) return false;
  const double theta1_front = A[0];
  const double alpha = A[B.i_angles], beta = A[B.i_angles + 1], gamma = A[B.i_angles + 2];
  const double theta1 = B.shoulder ? wrap_angle(theta1_front + pi) : theta1_front;
  const double theta2 = wrap_angle(alpha - B.sign * beta);
  const double theta3 = wrap_angle(B.sign * (beta + gamma));
  const double theta4 = A[B.i45], theta5 = A[B.i45 + 1];
  const unsigned bits = far_bit | (B.shoulder ? arm5_branch::back : 0u) | (B.elbow ? arm5_branch::elbow_down : 0u);
  out.q[out.count] = {theta1, theta2, theta3, theta4, theta5};
  out.branch[out.count++] = bits;
  out.q[out.count] = {theta1, theta2, theta3, wrap_angle(theta4 + pi), wrap_angle(-theta5)};
  out.branch[out.count++] = bits | arm5_branch::wrist_neg;
  return true;
}

// Steps 3-5 for the arm plane with horizontal direction (ux, uz) and p2 at horizontal
// distance rho along it: appends every branch (and its wrist twin) to out.
void branches_in_plane(const Arm5& arm, const double p2[3], const double t[3], double ux, double uz, double rho,
                       unsigned far_bit, const double* plane_normal, double plane_sin_tol, Arm5Result& out,
                       int& rejected) noexcept {
  const double r0 = arm.r0(), h = arm.h(), d1 = arm.d1(), d2 = arm.d2();
  // The angles of step 5 are collected as (y, x) pairs and evaluated together by
  // atan2_batch: Y/X[0] theta_1; per shoulder alpha, beta, gamma; per branch theta_4, theta_5.
  double Y[16], X[16], A[16];
  int np = 0;
  Y[np] = -uz;  // u = R_y(theta1) e1 = (cos, 0, -sin)
  X[np++] = ux;
  WristBranch br[4];
  int nb = 0;
  const double inv_d2 = 1.0 / d2;
  for (int shoulder = 0; shoulder < 2; ++shoulder) {
    // The two points of P_p0 = z_0 ^ pi_1 (82): p0 = +-r0 u + h e2.  In the branch's
    // own meridian frame u_b = sigma u, p0 = (r0, h) and p2 = (sigma rho, y2).
    const double sigma = shoulder ? -1.0 : 1.0;
    const double ubx = sigma * ux, ubz = sigma * uz;
    const double s2 = sigma * rho, y2 = p2[1];
    // Step 3: P_n1 = S_1 ^ S_2 ^ pi_1 (85), S_1 around p0 (83 prints p1: errata), S_2 around p2 (84).
    const PlanarPointPair P = point_pair_of_spheres_in_plane(r0, h, d1, s2, y2, d2, ik_tol::tangent_rel * d1 * d1);
    if (P.count == 0) continue;
    // Triangle p0 p1 p2: alpha = direction p0 -> p2 from +y towards +u_b, beta the angle
    // at p0, gamma the angle at p2.  Point a = m + h (-ey, ex) has theta_2 = alpha - beta,
    // forearm angle alpha + gamma, theta_3 = beta + gamma; point b the mirror image.
    const int i_angles = np;
    Y[np] = P.ex, X[np++] = P.ey;
    Y[np] = P.h, X[np++] = P.a;
    Y[np] = P.h, X[np++] = P.D - P.a;
    const double pa[2] = {P.as(), P.ay()}, pb[2] = {P.bs(), P.by()};
    // elbow up = the higher point (ties: farther from the base axis, larger s)
    const bool a_up = !(pb[1] > pa[1] || (pb[1] == pa[1] && pb[0] > pa[0]));
    // wrist axis at theta4 = 0: the shoulder axis, R_y(theta1)(-e3) = e2 x u_b
    const double w0[3] = {ubz, 0.0, -ubx};
    for (int k = 0; k < P.count; ++k) {  // k = 0: elbow up
      const bool use_a = (k == 0) == a_up;
      const double* p1 = use_a ? pa : pb;
      const double fs = (s2 - p1[0]) * inv_d2, fy = (y2 - p1[1]) * inv_d2;  // l_2 direction
      const double f[3] = {fs * ubx, fy, fs * ubz};
      // (94)-(95) signed: pi_3 = plane(l_2, l_3); its normal n = f x t is the wrist axis.
      double nrm[3], c[3];
      cross3(f, t, nrm);
      const double s5 = std::sqrt(dot3(nrm, nrm)), c5 = dot3(f, t);
      if (s5 > ik_tol::straight_wrist) {
        if (plane_normal && std::abs(dot3(nrm, plane_normal)) > plane_sin_tol * s5) {
          ++rejected;
          continue;
        }
        cross3(w0, nrm, c);  // theta_4 from w0 to n about f: atan2 needs no normalization
        Y[np] = dot3(f, c), X[np++] = dot3(w0, nrm);
        Y[np] = s5, X[np++] = c5;
      } else {  // tool along the forearm: theta4 free; keep pi_3 = pi_1 or fit the gripper plane
        double w[3] = {w0[0], w0[1], w0[2]};
        if (plane_normal) {
          cross3(t, plane_normal, w);
          const double wn = 1.0 / std::sqrt(dot3(w, w));
          for (double& v : w) v *= wn;
        }
        cross3(w0, w, c);
        Y[np] = dot3(f, c), X[np++] = dot3(w0, w);
        Y[np] = 0.0, X[np++] = c5;  // theta_5 = 0 or pi
      }
      br[nb++] = {shoulder, k, i_angles, use_a ? 1 : -1, np - 2};
    }
  }
  numeric::atan2_batch(Y, X, A, np);
  for (int b = 0; b < nb; ++b)
    if (!emit_branch(br[b], A, far_bit, out)) return;
}

}  // namespace

void Arm5::solve_from_wrist(const double p2[3], const double pt[3], unsigned far_bit, const double* plane_normal,
                            double plane_sin_tol, Arm5Result& out, bool& singular, int& rejected) const noexcept {
  // Step 4's l_3 direction: the tool, from p2 to p_t (unit: |p_t - p2| = d3 from P_n2).
  const double inv_d3 = 1.0 / d3_;
  const double t[3] = {(pt[0] - p2[0]) * inv_d3, (pt[1] - p2[1]) * inv_d3, (pt[2] - p2[2]) * inv_d3};
  // Step 2: pi_1 = l_y ^ p2 (81); u is its horizontal unit direction towards p2.
  const double rho = norm2d(p2[0], p2[2]);
  if (rho > ik_tol::on_axis_rel * size()) {
    branches_in_plane(*this, p2, t, p2[0] / rho, p2[2] / rho, rho, far_bit, plane_normal, plane_sin_tol, out, rejected);
    return;
  }
  // p2 on l_y: pi_1 undefined; take the plane that contains l_t (or, with l_t on l_y too,
  // the plane normal), or with a gripper plane and a tilted tool the planes solved for.
  singular = true;
  const double th = norm2d(t[0], t[2]);
  const double nh = plane_normal ? norm2d(plane_normal[0], plane_normal[2]) : 0.0;
  ArmPlanes planes;
  if (plane_normal && th > ik_tol::vertical_unit) on_axis_plane_directions(*this, p2[1], t, plane_normal, planes);
  if (planes.count == 0) {
    double ux = 1.0, uz = 0.0;
    if (th > ik_tol::vertical_unit) {
      ux = t[0] / th;
      uz = t[2] / th;
    } else if (nh > ik_tol::vertical_unit) {
      // l_t along l_y too: l_2 lies in pi_1, so the wrist axis l_2 x l_t is the horizontal
      // normal of pi_1 (or undefined); it lies in pi_t iff pi_1 contains the (then
      // horizontal) gripper-plane normal: u = n_h / |n_h| (the shoulder loop adds -u).
      ux = plane_normal[0] / nh;
      uz = plane_normal[2] / nh;
    }
    planes.u[0][0] = ux;
    planes.u[0][1] = uz;
    planes.count = 1;
  }
  const int count0 = out.count;
  for (int ic = 0; ic < planes.count; ++ic)
    branches_in_plane(*this, p2, t, planes.u[ic][0], planes.u[ic][1], 0.0, far_bit, plane_normal, plane_sin_tol, out,
                      rejected);
  // arm planes of different elbows may give the same joint vector twice
  if (planes.count > 1) remove_duplicates(out, count0);
}

}  // namespace cgakin
