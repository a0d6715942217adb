// Kinematics: forward kinematics against closed forms, the line Jacobian
// (eq 71-73) against central finite differences, DH and URDF import, bad
// input, numerical IK.
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "cgakin/kinematics/chain.hpp"
#include "cgakin/kinematics/dh.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "cgakin/kinematics/jacobian.hpp"
#include "cgakin/kinematics/numerical_ik.hpp"
#include "cgakin/kinematics/urdf.hpp"
#include "test_support.hpp"

using namespace cgakin;
using cgakin::test::uniform;

namespace {

const std::string kData = std::string(test::source_dir()) + "/tests/data/";

/// A random chain of revolute and prismatic joints (arbitrary axis lines).
Chain random_chain(int n, bool with_prismatic) {
  std::vector<Joint> joints(n);
  for (int j = 0; j < n; ++j) {
    double d[3] = {uniform(), uniform(), uniform() + 0.2}, p[3] = {uniform(), uniform(), uniform()};
    const bool prism = with_prismatic && j % 3 == 1;
    joints[j].type = prism ? JointType::prismatic : JointType::revolute;
    joints[j].axis = prism ? kin::line_at_infinity(test::v3(d)) : kin::line_bivector(test::v3(p), test::v3(d));
    joints[j].name = "j" + std::to_string(j);
  }
  return Chain(joints, test::random_motor());
}

std::vector<double> random_q(std::size_t n, double r = 3.0) {
  std::vector<double> q(n);
  for (auto& v : q) v = uniform(-r, r);
  return q;
}

void pose(const Chain& c, const std::vector<double>& q, double T[16]) { tip_pose(c, q.data(), q.size(), T); }

/// Central-difference frame Jacobian: linear rows d p / dq, angular rows
/// vee(dR/dq R^T) (world-frame angular velocity).
std::vector<double> fd_jacobian(const Chain& c, std::vector<double> q, double h = 1e-5) {
  const std::size_t n = c.dof();
  std::vector<double> J(6 * n);
  double T0[16];
  pose(c, q, T0);
  for (std::size_t j = 0; j < n; ++j) {
    double Tp[16], Tm[16];
    const double qj = q[j];
    q[j] = qj + h, pose(c, q, Tp);
    q[j] = qj - h, pose(c, q, Tm);
    q[j] = qj;
    double dR[9];
    for (int r = 0; r < 3; ++r) {
      J[r * n + j] = (Tp[4 * r + 3] - Tm[4 * r + 3]) / (2 * h);
      for (int k = 0; k < 3; ++k) dR[3 * r + k] = (Tp[4 * r + k] - Tm[4 * r + k]) / (2 * h);
    }
    double W[9] = {};  // dR R^T
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k)
        for (int m = 0; m < 3; ++m) W[3 * r + k] += dR[3 * r + m] * T0[4 * k + m];
    J[3 * n + j] = W[7], J[4 * n + j] = W[2], J[5 * n + j] = W[3];
  }
  return J;
}

template <class F>
void expect_invalid(F f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "expected std::invalid_argument containing '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Kinematics, JacobianMatchesFiniteDifferencesRevoluteAndPrismatic) {
  for (int trial = 0; trial < 40; ++trial) {
    const Chain c = random_chain(3 + trial % 6, trial % 2 == 0);
    ChainData data(c);
    const auto q = random_q(c.dof());
    std::vector<double> J(6 * c.dof());
    frame_jacobian(c, data, q.data(), q.size(), J.data());
    const auto Jfd = fd_jacobian(c, q);
    for (std::size_t k = 0; k < J.size(); ++k) EXPECT_NEAR(J[k], Jfd[k], 1e-7) << "entry " << k;
  }
}

TEST(Kinematics, PointJacobianMatchesFiniteDifferences) {
  for (int trial = 0; trial < 30; ++trial) {
    const Chain c = random_chain(6, true);
    ChainData data(c);
    auto q = random_q(6);
    const double x_tip[3] = {uniform(), uniform(), uniform()};
    std::vector<double> J(18);
    point_jacobian(c, data, q.data(), 6, test::v3(x_tip), J.data());
    const double h = 1e-5;
    for (int j = 0; j < 6; ++j) {
      Eigen::Vector3d xp, xm;
      const double qj = q[j];
      q[j] = qj + h, xp = apply_point(tip_motor(c, q.data(), 6), test::v3(x_tip));
      q[j] = qj - h, xm = apply_point(tip_motor(c, q.data(), 6), test::v3(x_tip));
      q[j] = qj;
      for (int r = 0; r < 3; ++r) EXPECT_NEAR(J[r * 6 + j], (xp[r] - xm[r]) / (2 * h), 1e-7);
    }
  }
}

TEST(Kinematics, ForwardFillsLinesOfEq71AndJointPlacements) {
  const Chain c = chain_from_urdf_file(kData + "tree_rpr.urdf");
  ChainData data(c);
  const auto q = random_q(c.dof(), 0.4);
  forward(c, data, q.data(), q.size());
  // eq 71 by the generic sandwich of the accumulated motors.
  Motor A;
  for (std::size_t j = 0; j < c.dof(); ++j) {
    const Bivector want = apply(A, c.axes()[j].to_bivector());
    for (int k = 0; k < 10; ++k) EXPECT_NEAR(data.lines[j].to_bivector().c[k], want.c[k], 1e-12);
    A = A * motor_exp(c.axes()[j], q[j]);
  }
  // The placement of the last joint times the fixed flange offset is the tip.
  std::vector<Motor> oMj(c.dof());
  joint_placements(c, data, oMj.data());
  const double rpy[3] = {0.1, 0.2, 0.3}, xyz[3] = {0.05, 0.02, 0.15};
  const Motor tip = oMj.back() * kin::motor_from_rpy_xyz(test::v3(rpy), test::v3(xyz));
  for (int k = 0; k < 8; ++k) EXPECT_NEAR(tip.c[k], data.tip.c[k], 1e-12);
  // Image of an entity (a sphere) = sphere at the image of its centre, same radius.
  const Multivector s = up(0.1, 0.2, 0.3) - 0.5 * 0.25 * basis::einf;
  const Multivector s2 = transform_entity(data, s);
  const double cx[3] = {0.1, 0.2, 0.3};
  const Eigen::Vector3d cimg = apply_point(data.tip, test::v3(cx));
  test::expect_close(s2, up(cimg) - 0.5 * 0.25 * basis::einf, 1e-12);
}

TEST(Kinematics, TwoLinkArmClosedFormDHStandardModifiedAndUrdf) {
  const double l1 = 0.7, l2 = 0.4;
  const Chain std_dh = chain_from_dh({{l1, 0, 0, 0}, {l2, 0, 0, 0}}, DHConvention::standard);
  const Chain mod_dh = chain_from_dh({{0, 0, 0, 0}, {l1, 0, 0, 0}}, DHConvention::modified);
  const Chain urdf = chain_from_urdf_file(kData + "two_link.urdf");
  ASSERT_EQ(urdf.dof(), 2u);
  EXPECT_EQ(urdf.tip_name(), "tool");
  EXPECT_EQ(urdf.joint(1).name, "elbow");
  for (int trial = 0; trial < 100; ++trial) {
    const auto q = random_q(2);
    const double a = q[0] + q[1];
    // Hand-derived: tip at (l1 c1 + l2 c12, l1 s1 + l2 s12, 0), rotated by q1+q2 about z.
    const double want[16] = {std::cos(a), -std::sin(a), 0, l1 * std::cos(q[0]) + l2 * std::cos(a),
                             std::sin(a), std::cos(a),  0, l1 * std::sin(q[0]) + l2 * std::sin(a),
                             0, 0, 1, 0, 0, 0, 0, 1};
    double Ts[16], Tu[16], Tm[16];
    pose(std_dh, q, Ts);
    pose(urdf, q, Tu);
    pose(mod_dh, q, Tm);
    for (int k = 0; k < 16; ++k) { EXPECT_NEAR(Ts[k], want[k], 1e-13); EXPECT_NEAR(Tu[k], want[k], 1e-13); }
    // Modified DH frame 2 sits on the elbow axis: (l1 c1, l1 s1, 0), angle q1+q2.
    EXPECT_NEAR(Tm[3], l1 * std::cos(q[0]), 1e-13);
    EXPECT_NEAR(Tm[7], l1 * std::sin(q[0]), 1e-13);
    EXPECT_NEAR(Tm[0], std::cos(a), 1e-13);
    EXPECT_NEAR(Tm[4], std::sin(a), 1e-13);
  }
}

TEST(Kinematics, DHStandardAndModifiedDescribeTheSameSpatialArm) {
  // A spatial 3-DOF arm (RPR) written in both conventions by hand:
  // standard rows (a, alpha, d, theta) and the equivalent modified rows.
  const double a1 = 0.3, al1 = 1.1, d1 = 0.2, a2 = 0.25, al2 = -0.7, d3 = 0.15;
  std::vector<DHRow> s = {{a1, al1, d1, 0}, {a2, al2, 0.1, 0.4, JointType::prismatic}, {0, 0, d3, 0.2}};
  std::vector<DHRow> m = {{0, 0, d1, 0}, {a1, al1, 0.1, 0.4, JointType::prismatic}, {a2, al2, d3, 0.2}};
  const Chain cs = chain_from_dh(s, DHConvention::standard), cm = chain_from_dh(m, DHConvention::modified);
  EXPECT_EQ(cs.joint(1).type, JointType::prismatic);
  for (int trial = 0; trial < 50; ++trial) {
    const auto q = random_q(3, 1.0);
    // Standard frame 3 = modified frame 3 followed by nothing (the last
    // standard row has a = alpha = 0), so the poses agree.
    double Ts[16], Tm[16];
    pose(cs, q, Ts);
    pose(cm, q, Tm);
    for (int k = 0; k < 16; ++k) EXPECT_NEAR(Ts[k], Tm[k], 1e-12);
    // and the Jacobian of each matches finite differences
    ChainData data(cs);
    std::vector<double> J(18);
    frame_jacobian(cs, data, q.data(), 3, J.data());
    const auto Jfd = fd_jacobian(cs, q);
    for (int k = 0; k < 18; ++k) EXPECT_NEAR(J[k], Jfd[k], 1e-7);
  }
}

TEST(Kinematics, UrdfPrismaticContinuousAndTipSelection) {
  const Chain c = chain_from_urdf_file(kData + "tree_rpr.urdf");
  ASSERT_EQ(c.dof(), 4u);
  EXPECT_EQ(c.tip_name(), "tool");
  EXPECT_EQ(c.base_name(), "base");
  EXPECT_EQ(c.joint(1).type, JointType::prismatic);
  EXPECT_DOUBLE_EQ(c.joint(1).lower, -0.5);
  EXPECT_TRUE(std::isinf(c.joint(2).upper));  // continuous
  const Chain side = chain_from_urdf_file(kData + "tree_rpr.urdf", "side");
  ASSERT_EQ(side.dof(), 2u);
  EXPECT_EQ(side.joint(1).name, "side_joint");
  const Chain sub = chain_from_urdf_file(kData + "tree_rpr.urdf", "tool", "l2");
  ASSERT_EQ(sub.dof(), 2u);
  EXPECT_EQ(sub.joint(0).name, "j3");
  // Prismatic joint j2: q moves the tip by q along the unit axis (1,2,2)/3
  // rotated into the world, whatever the other joints do; check by
  // composing URDF frames by hand at q = (q1, q2, 0, 0).
  for (int trial = 0; trial < 20; ++trial) {
    const double q1 = uniform(-2, 2), q2 = uniform(-0.5, 0.5);
    const double o1r[3] = {0.3, -0.2, 0.5}, o1t[3] = {0.1, 0.2, 0.3}, o2r[3] = {-0.4, 0.7, 0.1}, o2t[3] = {0.25, -0.1, 0.05};
    const double z[3] = {0, 0, 1}, ax[3] = {1.0 / 3, 2.0 / 3, 2.0 / 3}, tq[3] = {q2 * ax[0], q2 * ax[1], q2 * ax[2]};
    const Motor W2 = kin::motor_from_rpy_xyz(test::v3(o1r), test::v3(o1t)) * kin::rotor_axis_angle(test::v3(z), q1) *
                     kin::motor_from_rpy_xyz(test::v3(o2r), test::v3(o2t)) * translator(test::v3(tq));
    // link l2 at (q1, q2) is the placement of joint j2
    ChainData data(c);
    const double q[4] = {q1, q2, 0, 0};
    forward(c, data, q, 4);
    std::vector<Motor> oMj(4);
    joint_placements(c, data, oMj.data());
    const double sgn = oMj[1].c[0] * W2.c[0] + oMj[1].c[1] * W2.c[1] + oMj[1].c[2] * W2.c[2] + oMj[1].c[3] * W2.c[3] < 0 ? -1 : 1;
    for (int k = 0; k < 8; ++k) EXPECT_NEAR(sgn * oMj[1].c[k], W2.c[k], 1e-12);
  }
}

TEST(Kinematics, UrdfErrorsAreClear) {
  expect_invalid([] { (void)chain_from_urdf_file(kData + "does_not_exist.urdf"); }, "not found");
  expect_invalid([] { (void)chain_from_urdf_string("<robot name='x'><link name='a'></robot>"); }, "not well-formed");
  expect_invalid([] { (void)chain_from_urdf_string("<notrobot/>"); }, "<robot>");
  const std::string head = "<robot name='r'><link name='a'/><link name='b'/><link name='c'/>";
  const std::string head2 = "<robot name='r'><link name='a'/><link name='b'/>";
  auto joint = [](const std::string& name, const std::string& type, const std::string& p, const std::string& c,
                  const std::string& extra = "") {
    return "<joint name='" + name + "' type='" + type + "'><parent link='" + p + "'/><child link='" + c + "'/>" +
           extra + "</joint>";
  };
  // a link with two parents
  expect_invalid([&] { (void)chain_from_urdf_string(head + joint("j1", "fixed", "a", "b") + joint("j2", "fixed", "c", "b") + "</robot>"); },
                 "loop");
  // a cycle a -> b -> c -> a
  expect_invalid([&] {
    (void)chain_from_urdf_string(head + joint("j1", "fixed", "a", "b") + joint("j2", "fixed", "b", "c") +
                                 joint("j3", "fixed", "c", "a") + "</robot>");
  }, "loop");
  // no path: c is a sibling, not below b
  const std::string tree = head + joint("j1", "revolute", "a", "b") + joint("j2", "revolute", "a", "c") + "</robot>";
  expect_invalid([&] { (void)chain_from_urdf_string(tree, "c", "b"); }, "no path from base link 'b' to tip link 'c'");
  expect_invalid([&] { (void)chain_from_urdf_string(tree, "nowhere"); }, "tip link 'nowhere' does not exist");
  expect_invalid([&] { (void)chain_from_urdf_string(head2 + joint("j1", "spherical", "a", "b") + "</robot>"); },
                 "unknown joint type 'spherical'");
  expect_invalid([&] { (void)chain_from_urdf_string(head2 + joint("j1", "floating", "a", "b") + "</robot>"); },
                 "'floating' is not supported");
  expect_invalid([&] { (void)chain_from_urdf_string(head2 + joint("j1", "planar", "a", "b") + "</robot>"); },
                 "'planar' is not supported");
  expect_invalid([&] {
    (void)chain_from_urdf_string(head + joint("j1", "revolute", "a", "b") + joint("j1", "revolute", "b", "c") + "</robot>");
  }, "joint 'j1' is declared twice");
  expect_invalid([&] {
    (void)chain_from_urdf_string(head + joint("j1", "revolute", "a", "b") + joint("j2", "revolute", "b", "c", "<mimic joint='j9'/>") + "</robot>");
  }, "mimics joint 'j9', which the URDF does not declare");
  expect_invalid([&] {
    (void)chain_from_urdf_string(head + joint("j1", "revolute", "a", "b") + joint("j2", "prismatic", "b", "c", "<mimic joint='j1'/>") + "</robot>");
  }, "of another type");
  expect_invalid([&] {
    (void)chain_from_urdf_string(head + joint("j1", "revolute", "a", "b") + joint("j2", "revolute", "b", "c", "<mimic joint='j1' multiplier='inf'/>") + "</robot>");
  }, "mimic multiplier and offset must be finite");
  expect_invalid([&] { (void)chain_from_urdf_string(head2 + joint("j1", "revolute", "a", "b", "<origin xyz='1 two 3'/>") + "</robot>"); },
                 "xyz=\"1 two 3\"");
  expect_invalid([&] { (void)chain_from_urdf_string(head2 + joint("j1", "revolute", "a", "zz") + "</robot>"); },
                 "undeclared link 'zz'");
  expect_invalid([&] { (void)chain_from_urdf_string(head2 + joint("j1", "revolute", "a", "b", "<axis xyz='0 0 0'/>") + "</robot>"); },
                 "axis is zero");
  // a mimic or floating joint off the path is fine
  const Chain ok = chain_from_urdf_string(head + joint("j1", "revolute", "a", "b") +
                                          joint("j2", "floating", "a", "c", "<mimic joint='j1'/>") + "</robot>", "b");
  EXPECT_EQ(ok.dof(), 1u);
}

TEST(Kinematics, BadJointVectorsAndAxes) {
  const Chain c = random_chain(4, true);
  ChainData data(c);
  std::vector<double> q(3, 0.0), J(24);
  expect_invalid([&] { (void)tip_motor(c, q.data(), q.size()); }, "expected q of length dof = 4, got 3");
  q = {0.0, NAN, 0.0, 0.0};
  expect_invalid([&] { forward(c, data, q.data(), q.size()); }, "NaN");
  expect_invalid([&] { frame_jacobian(c, data, q.data(), q.size(), J.data()); }, "entry 1");
  std::vector<Joint> bad(1);
  const double d[3] = {0, 0, 1}, p[3] = {1, 0, 0};
  bad[0].type = JointType::revolute;
  bad[0].axis = kin::line_at_infinity(test::v3(d));
  expect_invalid([&] { Chain x(bad, Motor{}); }, "line at infinity");
  bad[0].type = JointType::prismatic;
  bad[0].axis = kin::line_bivector(test::v3(p), test::v3(d));
  expect_invalid([&] { Chain x(bad, Motor{}); }, "prismatic");
  bad[0].type = JointType::revolute;
  bad[0].axis.c[5] += 0.3;  // moment not perpendicular to n: a screw
  expect_invalid([&] { Chain x(bad, Motor{}); }, "not a line");
  expect_invalid([&] { (void)chain_from_dh({{0, NAN, 0, 0}}); }, "DH row 0");
}

TEST(Kinematics, NumericalIkReachesRandomReachablePoses) {
  const Chain c = chain_from_urdf_file(kData + "six_r.urdf");
  ASSERT_EQ(c.dof(), 6u);
  int ok = 0;
  const int n_poses = 100;
  for (int trial = 0; trial < n_poses; ++trial) {
    std::vector<double> q(6);
    for (std::size_t j = 0; j < 6; ++j) q[j] = uniform(c.joint(j).lower, c.joint(j).upper);
    const Motor target = tip_motor(c, q.data(), 6);
    IkOptions opt;
    opt.seed = trial;
    const IkResult r = solve_ik(c, target, nullptr, 6, opt);
    if (!r.converged) continue;
    ++ok;
    // Independent check: the pose of the returned q equals the target's.
    double T[16], Tt[16];
    tip_pose(c, r.q.data(), 6, T);
    kin::motor_to_matrix(target, Tt);
    for (int k = 0; k < 12; ++k) EXPECT_NEAR(T[k], Tt[k], 1e-5);
    for (std::size_t j = 0; j < 6; ++j) {
      EXPECT_GE(r.q[j], c.joint(j).lower);
      EXPECT_LE(r.q[j], c.joint(j).upper);
    }
  }
  EXPECT_GE(ok, 97) << "IK success " << ok << "/" << n_poses;
  // Position-only on an unreachable point: not converged, honest residual.
  const double far[3] = {5, 0, 0};
  IkOptions opt;
  opt.position_only = true;
  opt.max_attempts = 3;
  const IkResult r = solve_ik(c, translator(test::v3(far)), nullptr, 6, opt);
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.position_error, 3.0);
  Motor bad;
  bad.c[0] = 2.0;
  expect_invalid([&] { (void)solve_ik(c, bad, nullptr, 6); }, "not a unit rigid motor");
}
