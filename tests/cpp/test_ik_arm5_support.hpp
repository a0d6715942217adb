// Shared helpers of the 5-DOF arm tests (test_ik_arm5_pose.cpp,
// test_ik_arm5_reachability.cpp, test_ik_arm5_axis.cpp): an independent
// Rodrigues implementation of the documented joint conventions and the FK check
// of an IK answer.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <stdexcept>

#include "cgakin/ik/arm5.hpp"
#include "cgakin/numeric/angles.hpp"
#include "test_support.hpp"

namespace {

using namespace cgakin;
using V3 = std::array<double, 3>;
constexpr double kPi = 3.14159265358979323846;

template <class T>
inline Eigen::Vector3d v3(const T& p) { return Eigen::Vector3d(p[0], p[1], p[2]); }

/// Arm5::joint_points into plain arrays.
inline void joint_points_of(const Arm5& arm, const double* q, double p0[3], double p1[3], double p2[3], double pt[3]) {
  const Arm5Points P = arm.joint_points(q);
  for (int i = 0; i < 3; ++i) p0[i] = P.p0[i], p1[i] = P.p1[i], p2[i] = P.p2[i], pt[i] = P.pt[i];
}

inline V3 cross(const V3& a, const V3& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
inline double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline V3 add(const V3& a, const V3& b, double s = 1.0) { return {a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]}; }
inline V3 rodrigues(const V3& v, const V3& k, double th) {  // rotate v about the unit axis k by th
  const V3 kv = cross(k, v);
  const double kd = dot(k, v);
  V3 r;
  for (int i = 0; i < 3; ++i) r[i] = v[i] * std::cos(th) + kv[i] * std::sin(th) + k[i] * kd * (1 - std::cos(th));
  return r;
}

/// The documented conventions of arm5.hpp, written out with plain rotations.
inline void reference_fk(const Arm5& arm, const double q[5], double pose[16]) {
  const V3 e2{0, 1, 0};
  const V3 u{std::cos(q[0]), 0, -std::sin(q[0])}, w0{-std::sin(q[0]), 0, -std::cos(q[0])};
  const V3 p0 = add(V3{0, arm.h(), 0}, u, arm.r0());
  const V3 a1 = add(V3{0, 0, 0}, add(V3{0, std::cos(q[1]), 0}, u, std::sin(q[1])));
  const V3 p1 = add(p0, a1, arm.d1());
  const V3 f = add(V3{0, std::cos(q[1] + q[2]), 0}, u, std::sin(q[1] + q[2]));
  const V3 p2 = add(p1, f, arm.d2());
  const V3 w = rodrigues(w0, f, q[3]);
  const V3 t = add(V3{f[0] * std::cos(q[4]), f[1] * std::cos(q[4]), f[2] * std::cos(q[4])}, cross(w, f), std::sin(q[4]));
  const V3 pt = add(p2, t, arm.d3());
  const V3 x = cross(w, t);
  (void)e2;
  for (int r = 0; r < 3; ++r) {
    pose[4 * r] = x[r];
    pose[4 * r + 1] = w[r];
    pose[4 * r + 2] = t[r];
    pose[4 * r + 3] = pt[r];
  }
  pose[12] = pose[13] = pose[14] = 0;
  pose[15] = 1;
}

inline std::array<double, 5> random_q(const Arm5& arm) {
  std::array<double, 5> q;
  for (int j = 0; j < 5; ++j) q[j] = test::uniform(arm.lower()[j], arm.upper()[j]);
  return q;
}

inline bool same_angles(const std::array<double, 5>& a, const std::array<double, 5>& b, double tol) {
  for (int j = 0; j < 5; ++j)
    if (std::abs(numeric::wrap_angle(a[j] - b[j])) > tol) return false;
  return true;
}

/// FK of q reaches p_t, its tool axis is +-l_t (sign), and optionally the gripper plane.
inline void expect_reaches(const Arm5& arm, const std::array<double, 5>& q, const double pt[3], const double lt[3], double lt_sign,
                    const double* normal, double tol) {
  double T[16];
  arm.fk(q.data(), T);
  for (int r = 0; r < 3; ++r) {
    ASSERT_NEAR(T[4 * r + 3], pt[r], tol);
    if (lt) ASSERT_NEAR(T[4 * r + 2], lt_sign * lt[r], tol);
  }
  if (normal) {  // gripper plane: x column = +- normal
    const double c = T[0] * normal[0] + T[4] * normal[1] + T[8] * normal[2];
    ASSERT_NEAR(std::abs(c), 1.0, tol);
  }
}

}  // namespace
