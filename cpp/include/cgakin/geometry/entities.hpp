// The paper's geometric entities (Table I) in both forms.
//
// Paper: sections 2.2-2.3, eqs (9), (15), (21)-(28), Table I.
//
// Two forms (docs/design.md section 2):
//   * IPNS, the inner-product null space: the paper's plain symbols s, pi, z,
//     L, PP.  A point x lies on X iff x . X = 0 (left contraction).  Spheres and
//     planes are vectors, circles and lines bivectors, point pairs trivectors
//     (Table I prints grade 2 for PP = s ^ L; it is grade 3, docs/paper-errata.md).
//   * OPNS, the outer-product null space: the paper's starred symbols s*, pi*,
//     z*, L*, PP*.  x lies on X* iff x ^ X* = 0.  Built by wedging points.
//
// Sign convention (tested against Table I and eqs 22, 27, 28):
//   X* = to_opns(X) = dual(X) = X I^-1,   X = to_ipns(X*) = undual(X*) = X* I.
// With it the parameter constructors and the point constructors agree up to a
// positive factor for the oriented entities:
//   dual(line(p, u))       == line_through(p, p + u)      (eq 27, 28: direction b - a)
//   dual(plane(n, d))      ~  +plane_through(a, b, c) with n along (b-a) x (c-a)
//   dual(circle(c, n, r))  ~  +circle_through(a, b, c), a b c counter-clockwise about n
// Spheres and point pairs carry an orientation too; their decomposition
// (decompose.hpp) does not depend on it.
//
// Euclidean vectors are Eigen::Vector3d.  Every constructor throws
// std::invalid_argument for non-finite input and for input that does not
// define the entity (a zero normal, coincident or collinear points, ...),
// naming the bad value.
#pragma once

#include <Eigen/Core>

#include "cgakin/algebra/multivector.hpp"
#include "cgakin/algebra/layer.hpp"

CGAKIN_LAYER(2, geometry);

namespace cgakin {

// up(x) and down(X) of Eigen vectors (eq 9) are the algebra's (multivector.hpp).
/// Euclidean part x1 e1 + x2 e2 + x3 e3 of a vector.
[[nodiscard]] Multivector euclidean_vector(const Eigen::Vector3d& x);

// ------------------------------------------------------------ the two forms
/// OPNS (starred) form of an IPNS entity: X* = X I^-1 = dual(X) (eqs 18-19).
[[nodiscard]] inline Multivector to_opns(const Multivector& X) noexcept { return X.dual(); }
/// IPNS (plain) form of an OPNS entity: X = X* I = undual(X*).
[[nodiscard]] inline Multivector to_ipns(const Multivector& Xs) noexcept { return Xs.undual(); }

// ------------------------------------------------------------ IPNS (plain symbols)
/// Conformal point x + 1/2 x^2 einf + e0 (eq 9, Table I); a sphere of radius 0.
[[nodiscard]] Multivector point(const Eigen::Vector3d& x);
/// Sphere s = c - 1/2 r^2 einf = c + 1/2 (c^2 - r^2) einf + e0 (eq 15), with
/// s . einf = -1 and s^2 = r^2 (eqs 16-17).  Throws for r < 0 (use
/// imaginary_sphere for s^2 < 0).
[[nodiscard]] Multivector sphere(const Eigen::Vector3d& center, double radius);
/// Sphere with squared radius r2 of either sign: c - 1/2 r2 einf (r2 < 0 is an
/// imaginary sphere, r2 = 0 a point).
[[nodiscard]] Multivector sphere_r2(const Eigen::Vector3d& center, double radius2);
/// Plane pi = n + d einf for the unit normal n = normal/|normal|: the points x
/// with n . x = d (x . pi = n . x - d), so d is the signed distance of the
/// plane from the origin along n (eq 79: pi0 = e2 + h einf is y = h).  Table
/// I prints the plane through a, b, c as "pi = n I_E - d einf" with
/// n = (a - b) ^ (a - c), d = (a ^ b ^ c) I_E; that is the plane through -a,
/// -b, -c: the plane through a, b, c is n I_E + d einf (docs/paper-errata.md,
/// tested in TableIPlaneNeedsThePlusSign).  Throws if normal is zero.
[[nodiscard]] Multivector plane(const Eigen::Vector3d& normal, double distance);
/// The plane through the point p with normal n (unit-normalized).
[[nodiscard]] Multivector plane_at(const Eigen::Vector3d& p, const Eigen::Vector3d& normal);
/// Line through p along u (unit-normalized): L = T (u I_E) ~T with T the
/// translator to p, i.e. L = u I_E - einf (p . (u I_E)) (Table I:
/// L = n I_E - einf m I_E with m = p ^ u).  In motor coordinates
/// (LineBivector) the direction part is (e12, e13, e23) = (u3, -u2, u1) and
/// the e_i ^ einf part is the Plucker moment p x u, so that
/// exp(-theta/2 L) (eq 57) turns by +theta, right-handed about u.
/// Throws if direction is zero.
[[nodiscard]] Multivector line(const Eigen::Vector3d& p, const Eigen::Vector3d& direction);
/// Circle of centre c, unit normal n and radius r as the meet of its sphere and
/// carrier plane: z = s ^ pi (eqs 24-25, 75).  Throws for r < 0 or a zero normal.
[[nodiscard]] Multivector circle(const Eigen::Vector3d& center, const Eigen::Vector3d& normal, double radius);
/// Circle with squared radius r2 of either sign (r2 < 0: imaginary circle).
[[nodiscard]] Multivector circle_r2(const Eigen::Vector3d& center, const Eigen::Vector3d& normal, double radius2);
/// Point pair {a, b} in IPNS form: the trivector to_ipns(up(a) ^ up(b))
/// (Table I: PP = s1 ^ s2 ^ s3 = s ^ L, grade 3).  Throws if a == b.
[[nodiscard]] Multivector point_pair(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

// ------------------------------------------------------------ OPNS (starred symbols)
/// s* = a ^ b ^ c ^ d (eq 21), the sphere through four points.  Throws
/// std::invalid_argument if the points are coplanar (tetrahedron volume below
/// 1e-10 of the cube of their spread): they span a plane or less, no sphere.
[[nodiscard]] Multivector sphere_through(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                         const Eigen::Vector3d& c, const Eigen::Vector3d& d);
/// pi* = a ^ b ^ c ^ einf (eq 22; Table I writes einf ^ a ^ b ^ c = -pi*).
/// Throws if the points are collinear (triangle area below 1e-10 spread^2).
[[nodiscard]] Multivector plane_through(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);
/// z* = a ^ b ^ c (eq 26).  Throws if the points are collinear (no circle).
[[nodiscard]] Multivector circle_through(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);
/// L* = a ^ b ^ einf (eq 27), direction b - a (eq 28).  Throws if a == b
/// (distance below 1e-12 of their size).
[[nodiscard]] Multivector line_through(const Eigen::Vector3d& a, const Eigen::Vector3d& b);
/// PP* = a ^ b (Table I).  Throws if a == b.
[[nodiscard]] Multivector point_pair_through(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace cgakin
