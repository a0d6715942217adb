// Grasping and gripper circles (section 10.1-10.2); see grasp.hpp.
#include "cgakin/control/grasp.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "cgakin/geometry/entities.hpp"
#include "cgakin/geometry/versors.hpp"

namespace cgakin {
namespace {

// Storage indices of the grade-2 blades (bitmask order, multivector.hpp).
// e_i ^ e0 = 9, 10, 12; e_i ^ einf = 17, 18, 20; e0 ^ einf = 24 (null basis).
constexpr int k12 = 3, k13 = 5, k23 = 6, k1o = 9, k2o = 10, k3o = 12, k1i = 17, k2i = 18, k3i = 20, koi = 24;

void require_finite(const Eigen::Vector3d& v, const char* fn, const char* what) {
  if (!v.allFinite()) throw std::invalid_argument(std::string(fn) + ": " + what + " is not finite");
}

}  // namespace

CircleFrame circle_frame(const Multivector& zin, Form form) {
  if (!zin.is_finite()) throw std::invalid_argument("circle_frame: the circle is not finite");
  const Multivector z = form == Form::opns ? to_ipns(zin) : zin;
  const double scale = z.max_abs();
  if (!(scale > 0)) throw std::invalid_argument("circle_frame: the circle is zero");
  for (int k = 0; k < 32; ++k)
    if (blade_grade(k) != 2 && std::abs(z[k]) > 1e-9 * scale)
      throw std::invalid_argument("circle_frame: expected a bivector (an IPNS circle), got grade " +
                                  std::to_string(blade_grade(k)) + " parts");
  // a ^ e0 + b ^ einf: the stored e_i ^ e0 and e_i ^ einf coefficients.
  const Eigen::Vector3d a(z[k1o], z[k2o], z[k3o]);
  const Eigen::Vector3d b(z[k1i], z[k2i], z[k3i]);
  const double w = a.norm();  // s ^ pi has a = -n: |a| is the weight
  if (!(w > 1e-12 * scale))
    throw std::invalid_argument("circle_frame: the blade has no e0 part: a flat (line), not a circle");
  const double iw = 1.0 / w;
  CircleFrame f;
  f.normal = -a * iw;
  const double delta = z[koi] * iw;                                // n . c  (the e0 ^ einf part)
  const Eigen::Vector3d cxn(z[k23] * iw, -z[k13] * iw, z[k12] * iw);  // c x n from c ^ n
  f.center = f.normal.cross(cxn) + delta * f.normal;
  const Eigen::Vector3d bw = b * iw;
  const double alpha = delta * delta - f.normal.dot(bw);  // 1/2 (c^2 - rho^2)
  // The einf-part must be (n.c) c - alpha n: otherwise z is no s ^ pi (e.g. a sum of blades).
  // Tolerances relative to the sizes involved: the einf-part carries 1/2 (c^2 - rho^2).
  const double size = 1.0 + f.center.squaredNorm();
  if ((bw - (delta * f.center - alpha * f.normal)).norm() > 1e-8 * (size + bw.norm()) ||
      std::abs(f.normal.dot(cxn)) > 1e-8 * std::sqrt(size))
    throw std::invalid_argument("circle_frame: the bivector is not a circle s ^ pi");
  const double r2 = f.center.squaredNorm() - 2.0 * alpha;
  if (!(r2 > 1e-14 * size))
    throw std::invalid_argument("circle_frame: imaginary or zero-radius circle (r^2 = " + std::to_string(r2) + ")");
  f.radius = std::sqrt(r2);
  return f;
}

Multivector oriented_circle(const Eigen::Vector3d& center, const Eigen::Vector3d& normal, double radius) {
  require_finite(center, "oriented_circle", "center");
  require_finite(normal, "oriented_circle", "normal");
  if (!(normal.norm() > 0)) throw std::invalid_argument("oriented_circle: the normal is zero");
  if (!(radius > 0) || !std::isfinite(radius))
    throw std::invalid_argument("oriented_circle: radius must be > 0, got " + std::to_string(radius));
  // s ^ pi (eqs 24-25): its e0-part is -n, so circle_frame reads the axis +n.
  return sphere(center, radius) ^ plane_at(center, normal);
}

GraspingCircle grasping_circle(const Eigen::Vector3d& x1, const Eigen::Vector3d& x2, const Eigen::Vector3d& x3,
                               const Eigen::Vector3d& x4) {
  require_finite(x1, "grasping_circle", "x1");
  require_finite(x2, "grasping_circle", "x2");
  require_finite(x3, "grasping_circle", "x3");
  require_finite(x4, "grasping_circle", "x4");
  GraspingCircle g;
  g.z_b_opns = circle_through(x1, x2, x3);  // (155); throws for collinear points
  // (156) pi_b = (z_b* ^ einf) I_c, scaled to a unit normal.
  Multivector pi = to_ipns(g.z_b_opns ^ basis::einf);
  const Eigen::Vector3d n_raw(pi[1], pi[2], pi[4]);
  pi *= 1.0 / n_raw.norm();
  const Eigen::Vector3d n = n_raw.normalized();
  const double h = (pi | up(x4)).scalar();  // pi_b . x4 = n . x4 - d: signed height of x4
  const double spread = (x2 - x1).norm() + (x3 - x1).norm() + (x4 - x1).norm();
  if (!(std::abs(h) > 1e-9 * spread))
    throw std::invalid_argument("grasping_circle: x4 lies in the base plane of x1, x2, x3 (no height)");
  g.pi_b = pi;
  g.height = std::abs(h);
  // (157) corrected: 1 - 1/4 (pi_b . x4) pi_b einf = 1 - 1/2 (h/2 n) einf moves by +h/2 n
  // (pi_b einf = n einf since einf^2 = 0).  Printed "1 +" moves by -h/2 n, away from x4.
  g.translator = translator(0.5 * h * n);
  // Base circle, IPNS, unit weight, axis pointing from x4 towards the base: -sign(h) n.
  g.base = circle_frame(g.z_b_opns, Form::opns);
  const Eigen::Vector3d axis = h > 0 ? Eigen::Vector3d(-n) : n;
  g.z_b = oriented_circle(g.base.center, axis, g.base.radius);
  g.base = circle_frame(g.z_b);
  g.z_t = apply(g.translator.to_multivector(), g.z_b);  // (158)
  g.target = circle_frame(g.z_t);
  return g;
}

GripperCircle gripper_circle(const Eigen::Vector3d& p_h, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             double rho) {
  require_finite(p_h, "gripper_circle", "p_h");
  require_finite(a, "gripper_circle", "a");
  require_finite(b, "gripper_circle", "b");
  if (!(rho > 0) || !std::isfinite(rho))
    throw std::invalid_argument("gripper_circle: rho must be > 0, got " + std::to_string(rho));
  GripperCircle g;
  g.S_h = sphere(p_h, rho);                      // (159), centre p_h (the text says p_t)
  g.pi_h_opns = plane_through(p_h, a, b);        // (160) p_h ^ a ^ b ^ einf; throws if collinear
  Multivector pi = to_ipns(g.pi_h_opns);
  const Eigen::Vector3d n(pi[1], pi[2], pi[4]);
  pi *= 1.0 / n.norm();
  // Orientation of plane_through is +((a - p_h) x (b - p_h)) (entities.hpp); keep it explicit.
  if (n.dot((a - p_h).cross(b - p_h)) < 0) pi *= -1.0;
  g.pi_h = pi;
  g.z_h = g.S_h ^ g.pi_h;  // (161) with the plain plane: S_h ^ pi_h* would be zero
  g.frame = circle_frame(g.z_h);
  return g;
}

}  // namespace cgakin
