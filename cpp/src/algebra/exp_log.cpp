// exp and log: the screw closed form for rigid motors, the invariant
// decomposition for any bivector of G(4,1).
#include <cmath>
#include <stdexcept>
#include <string>

#include "cgakin/algebra/constants.hpp"
#include "cgakin/algebra/motor.hpp"
#include "cgakin/algebra/multivector.hpp"

namespace cgakin {
namespace {

// sin(t)/t, stable at 0.
double sinc(double t) {
  if (std::abs(t) < 1e-4) {
    const double t2 = t * t;
    return 1.0 - t2 / 6.0 * (1.0 - t2 / 20.0);
  }
  return std::sin(t) / t;
}

// (sinc(t) - cos(t)) / t^2, stable at 0 (Taylor: 1/3 - t^2/30 + t^4/840 - t^6/45360).
double screw_f(double t) {
  if (std::abs(t) < 2e-2) {
    const double t2 = t * t;
    return 1.0 / 3.0 - t2 / 30.0 + t2 * t2 / 840.0 - t2 * t2 * t2 / 45360.0;
  }
  return (std::sin(t) / t - std::cos(t)) / (t * t);
}

// exp of a simple bivector with square lambda: cos/cosh part c, and s with exp(B) = c + s B.
void simple_exp_coeffs(double lambda, double& c, double& s) {
  if (lambda < 0) {
    const double t = std::sqrt(-lambda);
    c = std::cos(t);
    s = sinc(t);
  } else {
    const double t = std::sqrt(lambda);
    c = std::cosh(t);
    s = t < 1e-4 ? 1.0 + lambda / 6.0 * (1.0 + lambda / 20.0) : std::sinh(t) / t;
  }
}

// Scaling and squaring with a Taylor series: used only where the invariant
// decomposition is ill-conditioned (the two squares nearly coincide).
Multivector exp_series(const Multivector& B) {
  const double n = B.max_abs() * 8.0;  // a bound on the product growth of G(4,1) entries
  int k = 0;
  double scale = 1.0;
  while (n * scale > 0.125) {
    scale *= 0.5;
    ++k;
  }
  const Multivector X = B * scale;
  Multivector term(1.0), sum(1.0);
  for (int i = 1; i <= 20; ++i) {
    term = term * X * (1.0 / i);
    sum += term;
  }
  for (int i = 0; i < k; ++i) sum = sum * sum;
  return sum;
}

bool is_rigid_bivector(const Multivector& B, double tol) {
  // span{e12, e13, e23, e_i ^ einf}: no e_i ^ e0 part and no e0 ^ einf (E) part.
  const int i_zero[3] = {9, 10, 12};
  for (int k : i_zero)
    if (std::abs(B[k]) > tol) return false;
  return std::abs(B[24]) <= tol;
}

}  // namespace

// ------------------------------------------------------------ typed pieces
Multivector Motor::to_multivector() const noexcept {
  Multivector X;
  X[0] = c[0];
  X[3] = c[1];
  X[5] = c[2];
  X[6] = c[3];
  // e_i ^ einf and e123 ^ einf are stored blades 17, 18, 20, 23
  X[17] = c[4];
  X[18] = c[5];
  X[20] = c[6];
  X[23] = c[7];
  return X;
}

bool exact_motor(const Multivector& X, Motor& m) noexcept {
  static constexpr int others[] = {1,  2,  4,  7,  8,  9,  10, 11, 12, 13, 14, 15,
                                   16, 19, 21, 22, 24, 25, 26, 27, 28, 29, 30, 31};
  for (int k : others)
    if (X[k] != 0.0) return false;
  m.c = {X[0], X[3], X[5], X[6], X[17], X[18], X[20], X[23]};
  return true;
}

Motor Motor::from_multivector(const Multivector& X) {
  if (!X.is_finite()) throw std::invalid_argument("motor: non-finite coefficients: " + X.str());
  Motor m;
  m.c = {X[0], X[3], X[5], X[6], X[17], X[18], X[20], X[23]};
  const Multivector back = m.to_multivector();
  const double tol = 1e-9 * std::max(1.0, X.max_abs());
  if ((X - back).max_abs() > tol)
    throw std::invalid_argument("not a motor: components outside span{1, e12, e13, e23, e_i^einf, e123^einf}: " +
                                X.str());
  return m;
}

Multivector Vector::to_multivector() const noexcept {
  Multivector X;
  for (int i = 0; i < 5; ++i) X[1 << i] = c[i];
  return X;
}

Vector Vector::from_multivector(const Multivector& X) {
  if (!X.is_finite()) throw std::invalid_argument("vector: non-finite coefficients: " + X.str());
  if ((X.grades(1e-9 * std::max(1.0, X.max_abs())) & ~2u) != 0)
    throw std::invalid_argument("not a vector (grade 1): " + X.str());
  Vector v;
  for (int i = 0; i < 5; ++i) v.c[i] = X[1 << i];
  return v;
}

Multivector Bivector::to_multivector() const noexcept {
  Multivector X;
  for (int i = 0; i < 10; ++i) X[bivector_blades[i]] = c[i];
  return X;
}

Bivector Bivector::from_multivector(const Multivector& X) {
  if (!X.is_finite()) throw std::invalid_argument("bivector: non-finite coefficients: " + X.str());
  if ((X.grades(1e-9 * std::max(1.0, X.max_abs())) & ~4u) != 0)
    throw std::invalid_argument("not a bivector (grade 2): " + X.str());
  Bivector b;
  for (int i = 0; i < 10; ++i) b.c[i] = X[bivector_blades[i]];
  return b;
}

// Bivector order: e12, e13, e23, e1o, e2o, e3o, e1i, e2i, e3i, eoi (o = e0, i = einf)
LineBivector LineBivector::from_bivector(const Bivector& b) {
  double scale = 0;
  for (double v : b.c) scale = std::max(scale, std::abs(v));
  const double tol = 1e-9 * std::max(1.0, scale);
  for (int i = 0; i < 3; ++i)
    if (std::abs(b.c[3 + i]) > tol) throw std::invalid_argument("not a line/motion bivector: it has an e_i ^ e0 part");
  if (std::abs(b.c[9]) > tol) throw std::invalid_argument("not a line/motion bivector: it has an E = e0 ^ einf part");
  LineBivector L;
  L.c = {b.c[0], b.c[1], b.c[2], b.c[6], b.c[7], b.c[8]};
  return L;
}

Bivector LineBivector::to_bivector() const noexcept {
  Bivector b;
  b.c = {c[0], c[1], c[2], 0.0, 0.0, 0.0, c[3], c[4], c[5], 0.0};
  return b;
}

Motor exp(const LineBivector& B) noexcept {
  const double b12 = B.c[0], b13 = B.c[1], b23 = B.c[2];
  const double t1 = B.c[3], t2 = B.c[4], t3 = B.c[5];
  const double theta = std::hypot(b12, b13, b23);  // (hypot: no overflow of the squares)
  // P = B_rot ^ B_trans = p e123inf (the e123inf part of the motor product B_rot B_trans).
  const double p = b12 * t3 - b13 * t2 + b23 * t1;
  const double s = sinc(theta), f = screw_f(theta);
  // P B_rot = p (-b23 e1inf + b13 e2inf - b12 e3inf)
  return Motor{{std::cos(theta), s * b12, s * b13, s * b23, s * t1 - f * p * b23, s * t2 + f * p * b13,
                s * t3 - f * p * b12, s * p}};
}

LineBivector log(const Motor& M) {
  const auto& m = M.c;
  // M ~M = 1 means |rotor part| = 1 and the e123inf part of M~M vanishes.
  if (!M.is_unit(1e-9))
    throw std::domain_error("log: not a unit rigid motor (|R|^2 = " + std::to_string(M.rotor_norm2()) +
                            ", <M ~M>_4 / 2 = " + std::to_string(M.rigidity_defect()) + ")");
  // Principal log of the motor with non-negative scalar part: rotation half-angle in [0, pi/2].
  const double sg = m[0] < 0 ? -1.0 : 1.0;
  double w = sg * m[0], v12 = sg * m[1], v13 = sg * m[2], v23 = sg * m[3];
  const double u1 = sg * m[4], u2 = sg * m[5], u3 = sg * m[6], pq = sg * m[7];
  const double vn = std::sqrt(v12 * v12 + v13 * v13 + v23 * v23);
  const double theta = std::atan2(vn, w);
  const double s = sinc(theta), f = screw_f(theta);
  const double b12 = v12 / s, b13 = v13 / s, b23 = v23 / s;
  const double p = pq / s;
  LineBivector B;
  B.c = {b12, b13, b23, (u1 + f * p * b23) / s, (u2 - f * p * b13) / s, (u3 + f * p * b12) / s};
  if (sg > 0) return B;
  // M = -exp(B): add a half turn (pi to the half-angle) about B's own axis,
  // exp(B + (pi/theta) B_rotation) = -exp(B) with B_rotation = B + P B_rot / theta^2.
  if (theta > 1e-12) {
    const double k = pi / theta, g = p / (theta * theta);
    B.c[0] += k * b12;
    B.c[1] += k * b13;
    B.c[2] += k * b23;
    B.c[3] += k * (B.c[3] - g * b23);
    B.c[4] += k * (B.c[4] + g * b13);
    B.c[5] += k * (B.c[5] - g * b12);
    return B;
  }
  // -M is a pure translation (or the identity): turn by 2pi about the
  // translation's own direction through the origin (it commutes with it).
  double d1 = B.c[3], d2 = B.c[4], d3 = B.c[5];
  double dn = std::sqrt(d1 * d1 + d2 * d2 + d3 * d3);
  if (dn == 0.0) {
    d3 = 1.0;
    dn = 1.0;
  }
  // A rotation by angle phi about the unit direction d through the origin has
  // half-angle bivector -(phi/2) d I3 with d I3 = d1 e23 - d2 e13 + d3 e12 (e123 d = dual of d).
  B.c[0] += pi * d3 / dn;
  B.c[1] += -pi * d2 / dn;
  B.c[2] += pi * d1 / dn;
  return B;
}

Motor normalized(const Motor& M) {
  const double n2 = M.rotor_norm2();
  if (!(n2 > 0) || !std::isfinite(n2)) throw std::domain_error("normalized: motor has a zero rotor part");
  const double inv = 1.0 / std::sqrt(n2);
  Motor r;
  for (int i = 0; i < 8; ++i) r.c[i] = M.c[i] * inv;
  // Remove the e123inf part of M ~M: project the translation part onto
  // rigidity_defect() = 0 (dual-quaternion orthogonality); the defect is
  // linear in c[4..7] with unit gradient (-r3, r2, -r1, r0), so one step is exact.
  const double q = r.rigidity_defect();
  r.c[4] += q * r.c[3];
  r.c[5] -= q * r.c[2];
  r.c[6] += q * r.c[1];
  r.c[7] -= q * r.c[0];
  return r;
}

// ------------------------------------------------------------ generic exp
namespace {
Multivector exp_unchecked(const Multivector& B);
}  // namespace

Multivector exp(const Multivector& B) {
  const Multivector E = exp_unchecked(B);
  // A bivector so large that exp overflows (a boost beyond cosh's range, or a rotation
  // whose squared angle or screw product exceeds the doubles): an error, never NaN.
  if (!E.is_finite())
    throw std::domain_error("exp: the bivector is too large, exp(B) overflows (max |B_k| = " +
                            std::to_string(B.max_abs()) + ")");
  return E;
}

namespace {
Multivector exp_unchecked(const Multivector& B) {
  const double scale = B.max_abs();
  if (!B.is_finite()) throw std::domain_error("exp: non-finite bivector " + B.str());
  if ((B.grades(1e-12 * std::max(1.0, scale)) & ~4u) != 0)
    throw std::domain_error("exp: expected a bivector (grade 2), got " + B.str());
  if (scale == 0.0) return Multivector(1.0);
  const Multivector Bb = B.grade(2);
  if (is_rigid_bivector(Bb, 1e-15 * scale)) {
    Bivector b;
    for (int i = 0; i < 10; ++i) b.c[i] = Bb[bivector_blades[i]];
    return exp(LineBivector::from_bivector(b)).to_multivector();
  }
  const Multivector B2 = Bb * Bb;
  const double alpha = B2.scalar();
  const Multivector beta = B2.grade(4);       // = 2 B1 B2
  const double beta2 = scalar_product(beta, beta);  // 4 lambda1 lambda2 (a scalar in 5D)
  double disc = alpha * alpha - beta2;
  const double mag = alpha * alpha + std::abs(beta2);
  if (disc < 0) {
    if (disc < -1e-10 * mag) return exp_series(Bb);
    disc = 0;
  }
  const double root = std::sqrt(disc);
  const double l1 = 0.5 * (alpha + root), l2 = 0.5 * (alpha - root);
  if (beta.max_abs() <= 1e-14 * scale * scale) {
    // Simple bivector: exp(B) = c + s B.
    double c, s;
    simple_exp_coeffs(alpha, c, s);
    return Multivector(c) + s * Bb;
  }
  if (root <= 1e-6 * std::max(std::abs(alpha), std::sqrt(std::abs(beta2)))) return exp_series(Bb);
  // B1 = (l1 B - 1/2 beta B) / (l1 - l2), B2 = (l2 B - 1/2 beta B) / (l2 - l1)
  const Multivector hbB = (0.5 * beta * Bb).grade(2);
  const Multivector Bi = (l1 * Bb - hbB) * (1.0 / (l1 - l2));
  const Multivector Bj = (l2 * Bb - hbB) * (1.0 / (l2 - l1));
  double c1, s1, c2, s2;
  simple_exp_coeffs(l1, c1, s1);
  simple_exp_coeffs(l2, c2, s2);
  return Multivector(c1 * c2) + (c2 * s1) * Bi + (c1 * s2) * Bj + (s1 * s2 * 0.5) * beta;
}
}  // namespace

Multivector log_motor(const Multivector& M) {
  Motor m;
  try {
    m = Motor::from_multivector(M);
  } catch (const std::invalid_argument& e) {
    throw std::domain_error(std::string("log_motor: ") + e.what());
  }
  return log(m).to_bivector().to_multivector();
}

}  // namespace cgakin
