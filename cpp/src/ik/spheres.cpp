// Entity helpers of the IK layer (see cgakin/ik/spheres.hpp).
#include "cgakin/ik/spheres.hpp"

#include <cmath>

namespace cgakin::ik_entities {

using basis::einf;

Multivector sphere(const double c[3], double r) { return up(c[0], c[1], c[2]) - (0.5 * r * r) * einf; }

Multivector plane(const double n[3], double d) {
  Multivector p;
  p[blade::e1] = n[0];
  p[blade::e2] = n[1];
  p[blade::e3] = n[2];
  return p + d * einf;
}

Multivector line(const double p[3], const double dir[3]) {
  const Multivector star = up(p[0], p[1], p[2]) ^ up(p[0] + dir[0], p[1] + dir[1], p[2] + dir[2]) ^ einf;
  return star.undual();
}

PairKind point_pair_points(const Multivector& P, double a[3], double b[3], double tol) {
  const Multivector B = P.dual();  // OPNS 2-blade X ^ Y
  const double BB = scalar_product(B, B);
  const Multivector w = einf | B;  // einf _| (X ^ Y) = (einf.X) Y - (einf.Y) X
  const double ww = scalar_product(w, w);
  const double scale = ww > 0 ? ww : 1.0;
  if (BB < -tol * scale) return PairKind::imaginary;
  if (BB <= tol * scale) {
    // Tangent (a round of zero radius): the touching point is its centre
    // B einf B, as for any round, normalized by down.
    const Multivector X = B * einf * B;
    down(X.grade(1), a);
    for (int i = 0; i < 3; ++i) b[i] = a[i];
    return PairKind::tangent;
  }
  const double s = std::sqrt(BB);
  const Multivector winv = w * (1.0 / ww);
  down(((B + s) * winv).grade(1), a);
  down(((B - s) * winv).grade(1), b);
  return PairKind::real;
}

double circle_centre_radius2(const Multivector& C, double centre[3]) {
  down((C * einf * C).grade(1), centre);
  const Multivector Ci = einf ^ C;
  return -scalar_product(C, C) / scalar_product(Ci, Ci);
}

LineBivector joint_line(const double p[3], const double dir[3]) {
  // n I_E with I_E = e123: e1 I_E = e23, e2 I_E = -e13, e3 I_E = e12.
  const double n = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
  LineBivector L0;
  L0.c = {dir[2] / n, -dir[1] / n, dir[0] / n, 0, 0, 0};
  LineBivector half_t;  // translator exp(-1/2 t ^ einf) moves by +t
  half_t.c = {0, 0, 0, -0.5 * p[0], -0.5 * p[1], -0.5 * p[2]};
  const Motor T = exp(half_t);
  return LineBivector::from_bivector(apply(T, L0.to_bivector()));
}

void rotate(const Motor& m, const double v[3], double out[3]) noexcept {
  // Same quaternion form as apply_point (motor.hpp), without the translation.
  const double w = m.c[0], q1 = -m.c[3], q2 = m.c[2], q3 = -m.c[1];
  const double c1 = q2 * v[2] - q3 * v[1], c2 = q3 * v[0] - q1 * v[2], c3 = q1 * v[1] - q2 * v[0];
  out[0] = v[0] + 2.0 * (w * c1 + q2 * c3 - q3 * c2);
  out[1] = v[1] + 2.0 * (w * c2 + q3 * c1 - q1 * c3);
  out[2] = v[2] + 2.0 * (w * c3 + q1 * c2 - q2 * c1);
}

void pose_of(const Motor& m, const double o[3], const double x[3], const double y[3], const double z[3],
             double pose[16]) noexcept {
  double p[3], ax[3], ay[3], az[3];
  apply_point(m, o, p);
  rotate(m, x, ax);
  rotate(m, y, ay);
  rotate(m, z, az);
  for (int r = 0; r < 3; ++r) {
    pose[4 * r + 0] = ax[r];
    pose[4 * r + 1] = ay[r];
    pose[4 * r + 2] = az[r];
    pose[4 * r + 3] = p[r];
  }
  pose[12] = pose[13] = pose[14] = 0.0;
  pose[15] = 1.0;
}

}  // namespace cgakin::ik_entities
