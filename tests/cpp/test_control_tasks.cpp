// Manipulation tasks of section 8: touching a point, the weld line of two planes,
// following a sphere.
// Truths: the intersection line of two planes by cross products and a linear
// solve; the circumsphere of four points by a linear solve; the workspace of the
// wrist point (its distance from the shoulder circle against d1 + d2); forward
// kinematics of every waypoint's joints.  Metres and millimetres.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "cgakin/control/tasks.hpp"
#include "cgakin/geometry/decompose.hpp"
#include "cgakin/geometry/entities.hpp"
#include "cgakin/geometry/versors.hpp"
#include "test_support.hpp"
#include "test_oracles.hpp"

namespace {

using namespace cgakin;
using V = Eigen::Vector3d;
using Q = std::array<double, 5>;
using cgakin::test::uniform;

// Rounding of conformal wedges grows with the squared coordinates (the einf parts carry
// 1/2 x^2): lengths to about eps s^3, directions to eps s^2.
double tol_len(double s) { return 1e-12 * s + 1e-17 * s * s * s; }
double tol_dir(double s) { return 1e-12 + 1e-16 * s * s; }

Arm5 arm_at(double s) { return Arm5(0.125 * s, 0.10 * s, 0.20 * s, 0.15 * s, 0.08 * s); }

struct Fk {
  V p, z;
};
Fk fk(const Arm5& arm, const Q& q) {
  double T[16];
  arm.fk(q.data(), T);
  return {V(T[3], T[7], T[11]), V(T[2], T[6], T[10])};
}

// Distance of the wrist point p2 from the circle of shoulder points (centre (0, h, 0),
// horizontal, radius r0): p2 is reachable by the upper arm and forearm iff it lies in
// [|d1 - d2|, d1 + d2] of some shoulder point.
double shoulder_circle_distance(const Arm5& arm, const V& p2) {
  const double rho = std::hypot(p2.x(), p2.z());
  return std::hypot(rho - arm.r0(), p2.y() - arm.h());
}

void expect_waypoints_hit(const Arm5& arm, const TaskPath& P, double s, const Q& q_current) {
  Q prev = q_current;
  for (int k = 0; k < P.size(); ++k) {
    if (P.reachable[k]) {  // joint_step: the largest joint motion from the previous reachable waypoint
      double jump = 0;
      for (int i = 0; i < 5; ++i) jump = std::max(jump, std::abs(P.q[k][i] - prev[i]));
      EXPECT_NEAR(P.joint_step[k], jump, 1e-15) << "waypoint " << k;
      prev = P.q[k];
    }
    if (!P.reachable[k]) {
      EXPECT_TRUE(std::isnan(P.q[k][0]));
      continue;
    }
    const Fk f = fk(arm, P.q[k]);
    EXPECT_LT((f.p - P.p_t[k]).norm(), 1e-9 * s) << "waypoint " << k;
    EXPECT_LT((f.z - (P.p_t[k] - P.p_2[k]).normalized()).norm(), 1e-9) << "waypoint " << k;
    for (int i = 0; i < 5; ++i) {
      EXPECT_GE(P.q[k][i], arm.lower()[i]);
      EXPECT_LE(P.q[k][i], arm.upper()[i]);
    }
  }
}

void expect_stretches_match(const TaskPath& P) {
  std::vector<char> covered(P.size(), 0);
  for (const auto& [a, b] : P.unreachable_stretches) {
    ASSERT_LE(a, b);
    if (a > 0) EXPECT_TRUE(P.reachable[a - 1]);  // maximal stretches
    if (b + 1 < P.size()) EXPECT_TRUE(P.reachable[b + 1]);
    for (int k = a; k <= b; ++k) covered[k] = 1;
  }
  for (int k = 0; k < P.size(); ++k) EXPECT_EQ(covered[k], !P.reachable[k]) << "waypoint " << k;
}

class ControlTasksScale : public ::testing::TestWithParam<double> {};

TEST_P(ControlTasksScale, TouchPointNearestBranchAndInterpolatedPath) {
  const double s = GetParam();
  const Arm5 arm = arm_at(s);
  const Q q0{0.1, 0.2, 0.5, 0.0, 0.3};
  for (int it = 0; it < 50; ++it) {
    const V p = V(uniform(0.1, 0.35), uniform(-0.05, 0.3), uniform(-0.25, 0.25)) * s;
    const TouchTask t = touch_point(arm, p, q0, 10);
    EXPECT_EQ(t.reach, arm.reachability(p));
    if (t.chosen < 0) {
      EXPECT_EQ(t.path.size(), 0);
      continue;
    }
    EXPECT_LT((fk(arm, t.q_goal).p - p).norm(), 1e-9 * s);  // FK of the chosen branch hits p_t
    for (int k = 0; k < t.branches.count; ++k) {                 // every branch hits it
      Q q;
      for (int i = 0; i < 5; ++i) q[i] = t.branches.q[k][i];
      EXPECT_LT((fk(arm, q).p - p).norm(), 1e-9 * s);
      double d = 0, dc = 0;
      for (int i = 0; i < 5; ++i) d += std::pow(q[i] - q0[i], 2), dc += std::pow(t.q_goal[i] - q0[i], 2);
      if (t.branches.within_limits[k]) EXPECT_GE(d, dc);          // the chosen one is nearest
    }
    ASSERT_EQ(t.path.size(), 11);
    for (int i = 0; i < 5; ++i) {
      EXPECT_EQ(t.path.q.front()[i], q0[i]);
      EXPECT_NEAR(t.path.q.back()[i], t.q_goal[i], 1e-15);
      EXPECT_NEAR(t.path.q[5][i], 0.5 * (q0[i] + t.q_goal[i]), 1e-15);
    }
    EXPECT_LT((t.path.p_t.back() - p).norm(), 1e-9 * s);
    double jump = 0;
    for (int i = 0; i < 5; ++i) jump = std::max(jump, std::abs(t.q_goal[i] - q0[i]) / 10);
    EXPECT_NEAR(t.path.joint_step[3], jump, 1e-15);
    EXPECT_LT((t.path.p_t.front() - fk(arm, q0).p).norm(), 1e-9 * s);
    EXPECT_LT((decompose(t.S_t).center - p).norm(), 1e-9 * s);
    EXPECT_NEAR(decompose(t.S_e).radius, arm.d1() + arm.d2(), 1e-9 * s);
  }
  const TouchTask far = touch_point(arm, V(0.8, 0.2, 0.0) * s, q0);
  EXPECT_EQ(far.reach, Reach::unreachable);
  EXPECT_EQ(far.chosen, -1);
  EXPECT_EQ(far.path.size(), 0);
  EXPECT_TRUE(std::isnan(far.q_goal[0]));
  EXPECT_THROW((void)touch_point(arm, V(NAN, 0, 0), q0), std::invalid_argument);
  EXPECT_THROW((void)touch_point(arm, V(0.2, 0, 0), q0, 0), std::invalid_argument);
}

// Plane through p with normal n: three points on it.
std::array<V, 3> plane_points(const V& p, const V& n, double s) {
  const V e = n.unitOrthogonal(), f = n.cross(e).normalized();
  return {p + 0.1 * s * e, p - 0.07 * s * e + 0.05 * s * f, p + 0.03 * s * e - 0.12 * s * f};
}

TEST_P(ControlTasksScale, WeldPathLiesOnTheTrueIntersectionLine) {
  const double s = GetParam();
  const Arm5 arm = arm_at(s);
  const Q q0{0.0, 0.3, 1.0, 0.0, 0.8};
  for (int it = 0; it < 20; ++it) {
    // A table-like plane and a wall-like plane, tilted at random; the line near (0.25, 0, 0) s.
    const V na = (V(0, 1, 0) + 0.3 * V(uniform(), 0, uniform())).normalized();
    const V nb = (V(1, 0, 0) + 0.3 * V(0, uniform(), uniform())).normalized();
    const V x0 = V(0.25, uniform(-0.02, 0.02), 0.0) * s;
    const std::array<V, 3> A = plane_points(x0, na, s), B = plane_points(x0, nb, s);
    // Truth: the normals by cross products of the triangles, the line by a linear solve.
    const V ua = (A[1] - A[0]).cross(A[2] - A[0]).normalized(), ub = (B[1] - B[0]).cross(B[2] - B[0]).normalized();
    V u = ua.cross(ub).normalized();
    Eigen::Matrix3d M;
    M.row(0) = ua.transpose();
    M.row(1) = ub.transpose();
    M.row(2) = u.transpose();
    const V x_true = cgakin::test::lu_solve(M, V(ua.dot(A[0]), ub.dot(B[0]), 0.0));
    WeldOptions o;
    o.gamma = 0.03 * s;
    o.from = x0 - 0.12 * s * V::UnitZ();
    o.to = x0 + 0.12 * s * V::UnitZ();
    o.steps = 12;
    const WeldTask w = weld_path(arm, A, B, o, q0);
    ASSERT_TRUE(w.status == TaskStatus::ok || w.status == TaskStatus::partly_unreachable) << task_status_name(w.status);
    if (u.dot(o.to - o.from) < 0) u = -u;
    EXPECT_LT((w.direction - u).norm(), tol_dir(s));
    ASSERT_EQ(w.path.size(), 13);
    const V up = V::UnitY();
    const double step = (o.to - o.from).dot(u) / o.steps;
    for (int k = 0; k < w.path.size(); ++k) {
      const V on_l = w.path.p_t[k] - o.gamma * up;  // p_t lies on l' = l + gamma e2
      EXPECT_LT((on_l - x_true).cross(u).norm(), tol_len(s)) << "waypoint " << k;
      EXPECT_LT((w.path.p_2[k] - (w.path.p_t[k] + arm.d3() * up)).norm(), tol_len(s));  // on l''
      if (k > 0) EXPECT_LT((w.path.p_t[k] - w.path.p_t[k - 1] - step * u).norm(), tol_len(s));  // T_L steps
    }
    EXPECT_NEAR((w.path.p_t.front() - o.gamma * up - o.from).dot(u), 0.0, tol_len(s));  // from the foot of `from`
    EXPECT_NEAR((w.path.p_t.back() - o.gamma * up - o.to).dot(u), 0.0, tol_len(s));
    // The lines of the construction: l, l', l'' by decompose (the geometry layer).
    EXPECT_LT((decompose(w.l1).location - (decompose(w.l).location + o.gamma * up)).cross(u).norm(), tol_len(s));
    EXPECT_LT((decompose(w.l2).location - (decompose(w.l).location + (o.gamma + arm.d3()) * up)).cross(u).norm(), tol_len(s));
    expect_waypoints_hit(arm, w.path, s, q0);
    expect_stretches_match(w.path);
    int reached = 0;
    for (char r : w.path.reachable) reached += r;
    EXPECT_GE(reached, 10);  // the scene is chosen inside the workspace
  }
}

TEST_P(ControlTasksScale, WeldPathReportsUnreachableStretches) {
  const double s = GetParam();
  const Arm5 arm = arm_at(s);
  const std::array<V, 3> table{V(0, 0, 0) * s, V(1, 0, 0) * s, V(0, 0, 1) * s};
  const std::array<V, 3> wall{V(0.25, 0, 0) * s, V(0.25, 1, 0) * s, V(0.25, 0, 1) * s};
  WeldOptions o;
  o.gamma = 0.03 * s;
  o.from = V(0.25, 0, -0.6) * s;  // far beyond the reach at both ends
  o.to = V(0.25, 0, 0.6) * s;
  o.steps = 24;
  const Q q0{0.0, 0.3, 1.0, 0.0, 0.8};
  const WeldTask w = weld_path(arm, table, wall, o, q0);
  EXPECT_EQ(w.status, TaskStatus::partly_unreachable);
  expect_stretches_match(w.path);
  ASSERT_GE(w.path.unreachable_stretches.size(), 2u);
  EXPECT_EQ(w.path.unreachable_stretches.front().first, 0);
  EXPECT_EQ(w.path.unreachable_stretches.back().second, 24);
  expect_waypoints_hit(arm, w.path, s, q0);
  for (int k = 0; k < w.path.size(); ++k) {
    // Independent workspace test of the wrist point: beyond d1 + d2 of every shoulder point
    // it is unreachable.
    const double dist = shoulder_circle_distance(arm, w.path.p_2[k]);
    if (dist > (arm.d1() + arm.d2()) * 1.0001) {
      EXPECT_FALSE(w.path.reachable[k]) << k;
      EXPECT_EQ(w.path.reach[k], Reach::unreachable) << k;
    }
  }
}

// The joint path is the branch sequence of least total squared joint motion: against a
// brute-force search over every sequence of the branches Arm5 itself returns.
TEST(ControlTasks, JointPathIsTheLeastMotionBranchSequence) {
  const Arm5 arm;
  const Q q0{0.0, 0.3, 1.0, 0.0, 0.8};
  const std::array<V, 4> X{V(0.27, 0.05, 0), V(0.22, 0.1, 0), V(0.22, 0.05, 0.05), V(0.17, 0.05, 0)};
  for (double az0 : {0.0, 2.0, 4.0}) {
    std::vector<std::array<double, 2>> angles;
    for (int k = 0; k < 4; ++k) angles.push_back({az0 + 0.35 * k, 0.6});
    const SphereTask t = sphere_path(arm, X, 0.02, angles, q0);
    ASSERT_EQ(t.status, TaskStatus::ok);
    std::vector<std::vector<Q>> cand(4);
    for (int k = 0; k < 4; ++k) {
      const V d = t.path.p_t[k] - t.path.p_2[k];
      Arm5Result r;
      arm.ik_direction(t.path.p_t[k], d, r, false);
      for (int b = 0; b < r.count; ++b)
        if (r.within_limits[b]) cand[k].push_back({r.q[b][0], r.q[b][1], r.q[b][2], r.q[b][3], r.q[b][4]});
      ASSERT_FALSE(cand[k].empty());
    }
    auto d2 = [](const Q& a, const Q& b) {
      double s = 0;
      for (int i = 0; i < 5; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
      return s;
    };
    double best = std::numeric_limits<double>::infinity();
    for (const Q& a : cand[0])
      for (const Q& b : cand[1])
        for (const Q& c : cand[2])
          for (const Q& e : cand[3]) best = std::min(best, d2(q0, a) + d2(a, b) + d2(b, c) + d2(c, e));
    double got = d2(q0, t.path.q[0]);
    for (int k = 1; k < 4; ++k) got += d2(t.path.q[k - 1], t.path.q[k]);
    EXPECT_NEAR(got, best, 1e-12 * (1 + best)) << "azimuth " << az0;
  }
}

TEST(ControlTasks, WeldPrintedTranslatorsMoveTheWrongWay) {
  const double gamma = 0.05;
  const V p(0.3, 0.1, -0.2);
  using basis::e2;
  using basis::einf;
  const Multivector T1 = 1.0 + gamma * (e2 * einf);  // as printed in 8.2
  EXPECT_LT((down(apply(T1, up(p))) - (p - 2 * gamma * V::UnitY())).norm(), 1e-15);  // by -2 gamma e2
  const Motor T1c = translator(gamma * V::UnitY());                                 // used
  EXPECT_LT((down(apply(T1c.to_multivector(), up(p))) - (p + gamma * V::UnitY())).norm(), 1e-15);
  // T_L = 1 - Delta_L l einf with the line l is no translator: the image of a point is no point.
  const Multivector l = line(V(0.1, 0.2, 0.3), V(1, 2, -1));
  const Multivector TL = 1.0 - 0.05 * (l * einf);
  EXPECT_THROW((void)apply(TL, up(p)), std::domain_error);  // a scalar plus a trivector: no versor
  const Multivector X = TL * up(p) * TL.reverse();
  EXPECT_GT((X - X.grade(1)).max_abs(), 1e-3);  // the sandwich leaves the vectors
}

TEST(ControlTasks, WeldDegenerateInput) {
  const Arm5 arm;
  const Q q0{0, 0.3, 1.0, 0, 0.8};
  const std::array<V, 3> table{V(0, 0, 0), V(1, 0, 0), V(0, 0, 1)};
  const std::array<V, 3> table_up{V(0, 0.1, 0), V(1, 0.1, 0), V(0, 0.1, 1)};
  const std::array<V, 3> table_again{V(0.3, 0, 0.2), V(-1, 0, 0.5), V(0.2, 0, -1)};
  const std::array<V, 3> collinear{V(0, 0, 0), V(1, 0, 0), V(2, 0, 0)};
  const std::array<V, 3> wall_x{V(0.25, 0, 0), V(0.25, 0, 1), V(0.25, 1, 0)};
  const std::array<V, 3> wall_z{V(0, 0, 0.1), V(1, 0, 0.1), V(0, 1, 0.1)};
  WeldOptions o;
  o.from = V(0.25, 0, -0.1);
  o.to = V(0.25, 0, 0.1);
  EXPECT_EQ(weld_path(arm, table, table_up, o, q0).status, TaskStatus::parallel_planes);
  EXPECT_EQ(weld_path(arm, table, table_again, o, q0).status, TaskStatus::coincident_planes);
  EXPECT_EQ(weld_path(arm, table, collinear, o, q0).status, TaskStatus::collinear_points);
  EXPECT_EQ(weld_path(arm, wall_x, wall_z, o, q0).status, TaskStatus::vertical_line);  // the line x = .25, z = .1 is vertical
  EXPECT_EQ(weld_path(arm, table, table_up, o, q0).path.size(), 0);
  o.steps = 0;
  EXPECT_THROW((void)weld_path(arm, table, wall_x, o, q0), std::invalid_argument);
  o.steps = 5;
  o.gamma = -1;
  EXPECT_THROW((void)weld_path(arm, table, wall_x, o, q0), std::invalid_argument);
}

// Circumsphere of four points by a linear solve: 2 (x_i - x_0) . c = |x_i|^2 - |x_0|^2.
void circumsphere(const std::array<V, 4>& X, V& c, double& r) {
  Eigen::Matrix3d A;
  V b;
  for (int i = 0; i < 3; ++i) {
    A.row(i) = 2.0 * (X[i + 1] - X[0]).transpose();
    b[i] = X[i + 1].squaredNorm() - X[0].squaredNorm();
  }
  c = cgakin::test::lu_solve(A, b);
  r = (X[0] - c).norm();
}

TEST_P(ControlTasksScale, SpherePathKeepsTheSetDistance) {
  const double s = GetParam();
  const Arm5 arm = arm_at(s);
  const Q q0{0.0, 0.3, 1.0, 0.0, 0.8};
  for (int it = 0; it < 10; ++it) {
    const V c0 = V(uniform(0.2, 0.26), uniform(0.0, 0.06), uniform(-0.05, 0.05)) * s;
    const double rho0 = uniform(0.03, 0.06) * s;
    std::array<V, 4> X;
    for (auto& x : X) x = c0 + rho0 * V(uniform(), uniform(), uniform()).normalized();
    V c;
    double rho;
    circumsphere(X, c, rho);
    const double gamma = 0.02 * s;
    std::vector<std::array<double, 2>> angles;
    for (int k = 0; k <= 12; ++k) angles.push_back({2 * M_PI * k / 12, 0.7});
    for (int k = 0; k <= 6; ++k) angles.push_back({0.0, 0.7 * k / 6});
    const SphereTask t = sphere_path(arm, X, gamma, angles, q0);
    ASSERT_NE(t.status, TaskStatus::coplanar_points);
    EXPECT_LT((t.center - c).norm(), 1e-9 * s);
    EXPECT_NEAR(t.radius, rho, 1e-9 * s);
    const Decomposition s1 = decompose(t.S_1), s2 = decompose(t.S_2);
    EXPECT_LT((s1.center - c).norm(), 1e-9 * s);  // dilated about the centre: it stays
    EXPECT_NEAR(s1.radius, rho + gamma, 1e-9 * s);
    EXPECT_LT((s2.center - c).norm(), 1e-9 * s);
    EXPECT_NEAR(s2.radius, rho + gamma + arm.d3(), 1e-9 * s);
    ASSERT_EQ(t.path.size(), static_cast<int>(angles.size()));
    for (int k = 0; k < t.path.size(); ++k) {
      EXPECT_NEAR((t.path.p_t[k] - c).norm() - rho, gamma, 1e-9 * s);           // the set distance
      EXPECT_NEAR((t.path.p_2[k] - c).norm() - rho, gamma + arm.d3(), 1e-9 * s);
      EXPECT_LT((t.path.p_2[k] - c).normalized().cross((t.path.p_t[k] - c).normalized()).norm(), 1e-10 + 1e-15 * s * s);  // points at c
      const double polar = angles[k][1];
      EXPECT_NEAR((t.path.p_t[k] - c).normalized().dot(V::UnitY()), std::cos(polar), 1e-10 + 1e-15 * s * s);  // elevation
    }
    EXPECT_LT((t.path.p_t[13] - (c + (rho + gamma) * V::UnitY())).norm(), 1e-9 * s);  // polar 0: the upper point
    expect_waypoints_hit(arm, t.path, s, q0);
    expect_stretches_match(t.path);
    int reached = 0;
    for (char r : t.path.reachable) reached += r;
    EXPECT_GE(reached, 10);
  }
}

TEST(ControlTasks, SphereDilatorsAsPrintedMoveTheCentre) {
  const V c(0.2, 0.05, 0.1);
  const double rho = 0.05, gamma = 0.02, f = (rho + gamma) / rho;
  const Decomposition printed = decompose(apply(dilator(f), sphere(c, rho)));  // (121) about the origin
  EXPECT_LT((printed.center - f * c).norm(), 1e-12);
  EXPECT_NEAR(printed.radius, f * rho, 1e-12);
  const Decomposition used = decompose(apply(dilator(c, f), sphere(c, rho)));
  EXPECT_LT((used.center - c).norm(), 1e-12);
  EXPECT_NEAR(used.radius, rho + gamma, 1e-12);
}

TEST(ControlTasks, SphereDegenerateInput) {
  const Arm5 arm;
  const std::array<V, 4> coplanar{V(0, 0, 0), V(1, 0, 0), V(0, 0, 1), V(1, 0, 1)};
  const SphereTask t = sphere_path(arm, coplanar, 0.02, {{0.0, 0.0}}, {0, 0.3, 1.0, 0, 0.8});
  EXPECT_EQ(t.status, TaskStatus::coplanar_points);
  EXPECT_EQ(t.path.size(), 0);
  const std::array<V, 4> far{V(2, 0, 0), V(2.1, 0, 0), V(2, 0.1, 0), V(2, 0, 0.1)};
  EXPECT_EQ(sphere_path(arm, far, 0.02, {{0.0, 0.0}, {1.0, 0.3}}, {0, 0.3, 1.0, 0, 0.8}).status, TaskStatus::unreachable);
  EXPECT_THROW((void)sphere_path(arm, far, -0.1, {{0.0, 0.0}}, {0, 0, 0, 0, 0}), std::invalid_argument);
  EXPECT_THROW((void)sphere_path(arm, far, 0.1, {{NAN, 0.0}}, {0, 0, 0, 0, 0}), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Scales, ControlTasksScale, ::testing::Values(1.0, 1000.0),
                         [](const auto& info) { return info.param == 1.0 ? "metres" : "millimetres"; });

}  // namespace
