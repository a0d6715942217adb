// Arm5::entities: the paper's steps 1-4 (74-90) built with the generic algebra of the
// geometry layer (entities.hpp, decompose.hpp), for plotting and for checking the closed
// forms of the hot path.
#include "arm5_detail.hpp"
#include "cgakin/geometry/entities.hpp"
#include "pair_points.hpp"

namespace cgakin {

using namespace ik_detail;

Arm5Entities Arm5::entities(const Eigen::Vector3d& pt, const Eigen::Vector3d& lt, unsigned bits) const {
  using basis::e2;
  using basis::einf;
  require_finite(pt.data(), 3, "target position");
  double tv[3];
  require_unit(lt, "tool direction", tv);
  const Eigen::Vector3d t(tv[0], tv[1], tv[2]);
  Arm5Entities E;
  const Multivector Pt = up(pt);
  // Step 1 (74), (76)
  E.S_t = sphere(pt, d3_);
  E.l_t = line(pt, t);
  E.P_n2 = E.l_t ^ E.S_t;
  Eigen::Vector3d a, b;
  if (!pair_points(E.P_n2, a, b) || a == b) throw std::domain_error("Arm5::entities: P_n2 is not a real point pair");
  // near: the point from which l_t points to p_t
  const bool a_near = (pt - a).dot(t) > 0;
  const bool want_near = !(bits & arm5_branch::wrist_far);
  E.p2 = (a_near == want_near) ? a : b;
  const Multivector P2 = up(E.p2);
  // Step 2 (77)-(82)
  const Multivector ly_star = e2 * basis::E;  // (77)
  E.S_0 = sphere(Eigen::Vector3d::Zero(), d0_);  // (78) e0 - d0^2/2 einf
  E.pi_0 = plane(Eigen::Vector3d::UnitY(), h_);  // (79) e2 + h einf
  E.z_0 = E.S_0 ^ E.pi_0;                      // (80)
  const Multivector pi1_star = ly_star ^ P2;   // (81), OPNS
  if (pi1_star.max_abs() <= ik_tol::entity_flat_rel * (d0_ + d1_ + d2_))
    throw std::domain_error("Arm5::entities: p2 on the base axis, pi_1 undefined");
  // (82) prints z_0 ^ pi_1 with the OPNS pi_1* of (81); the meet of IPNS entities
  // is the outer product, so pi_1 is first turned into its IPNS vector (docs/paper-errata.md).
  E.pi_1 = to_ipns(pi1_star);
  E.P_p0 = E.z_0 ^ E.pi_1;
  if (!pair_points(E.P_p0, a, b)) throw std::domain_error("Arm5::entities: P_p0 imaginary");
  const bool a_front = a[0] * E.p2[0] + a[2] * E.p2[2] >= b[0] * E.p2[0] + b[2] * E.p2[2];
  const bool want_front = !(bits & arm5_branch::back);
  E.p0 = (a_front == want_front) ? a : b;
  // Step 3 (83)-(85); (83) prints p1 as the centre of S_1, which is p0 (docs/paper-errata.md).
  E.S_1 = sphere(E.p0, d1_);
  E.S_2 = sphere(E.p2, d2_);
  E.P_n1 = E.S_1 ^ E.S_2 ^ E.pi_1;
  if (!pair_points(E.P_n1, a, b, ClassifyTolerance{ClassifyTolerance{}.flat, ik_tol::entity_elbow_radius}))
    throw std::domain_error("Arm5::entities: P_n1 imaginary (this branch does not exist)");
  const double ra = norm2d(a[0], a[2]), rb = norm2d(b[0], b[2]);
  const bool a_up = a[1] > b[1] || (a[1] == b[1] && ra >= rb);
  const bool want_up = !(bits & arm5_branch::elbow_down);
  E.p1 = (a_up == want_up) ? a : b;
  // Step 4 (86)-(90)
  const Multivector P0 = up(E.p0), P1 = up(E.p1);
  E.pi_3s = P1 ^ P2 ^ Pt ^ einf;
  E.l_1s = P0 ^ P1 ^ einf;
  E.l_2s = P1 ^ P2 ^ einf;
  E.l_3s = P2 ^ Pt ^ einf;
  return E;
}

}  // namespace cgakin
