// Mimic joints (URDF <mimic joint multiplier offset>): a chain with mimic joints
// against the same chain with every joint independent at the expanded values
// q_axis = multiplier * q_master + offset, the frame and point Jacobians against
// central finite differences in the independent variables, the batch kernels
// against the single calls, and numerical IK checked by the FK of its answer.
#include <cmath>
#include <string>
#include <vector>

#include "cgakin/kinematics/batch.hpp"
#include "cgakin/kinematics/chain.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "cgakin/kinematics/jacobian.hpp"
#include "cgakin/kinematics/numerical_ik.hpp"
#include "cgakin/kinematics/urdf.hpp"
#include "test_support.hpp"

using namespace cgakin;
using cgakin::test::uniform;

namespace {

/// A joint with limits [-2, 2] (rad, or lengths of `scale` for a prismatic joint).
std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child, const std::string& xyz, const std::string& rpy, const std::string& axis,
                  const std::string& extra = "", double scale = 1.0) {
  const std::string l = std::to_string(2.0 * (type == "prismatic" ? scale : 1.0));
  return "<joint name='" + name + "' type='" + type + "'><parent link='" + parent + "'/><child link='" + child +
         "'/><origin xyz='" + xyz + "' rpy='" + rpy + "'/><axis xyz='" + axis + "'/>" +
         "<limit lower='-" + l + "' upper='" + l + "'/>" + extra + "</joint>";
}

/// A 6-axis tree: a1 (revolute), a2 mimics a1 (x -1.5, +0.3), p3 (prismatic),
/// a4 mimics the off-path joint side (x 0.7, -0.2), p5 mimics p3 (x 2, +0.05),
/// a6 (revolute); side hangs off link b.  The variables: a1, p3, side, a6.
std::string mimic_urdf(bool mimic, double scale) {
  auto s = [scale](double a, double b, double c) {
    return std::to_string(a * scale) + " " + std::to_string(b * scale) + " " + std::to_string(c * scale);
  };
  auto m = [mimic](const std::string& master, double k, double o) {
    return mimic ? "<mimic joint='" + master + "' multiplier='" + std::to_string(k) + "' offset='" +
                       std::to_string(o) + "'/>"
                 : std::string();
  };
  std::string x = "<robot name='m'>";
  for (const char* l : {"a", "b", "c", "d", "e", "f", "g", "h"}) x += std::string("<link name='") + l + "'/>";
  x += joint("a1", "revolute", "a", "b", s(0.1, 0, 0.3), "0.1 0.2 0.3", "0 0 1");
  x += joint("side", "revolute", "b", "h", s(0, 0.2, 0), "0 0 0", "1 0 0");
  x += joint("a2", "revolute", "b", "c", s(0.2, 0.1, 0), "0.4 -0.2 0.1", "0 1 0", m("a1", -1.5, 0.3));
  x += joint("p3", "prismatic", "c", "d", s(0, 0, 0.25), "0 0.3 0", "0.6 0 0.8", "", scale);
  x += joint("a4", "revolute", "d", "e", s(0.3, 0, 0), "0 0 0.5", "1 0 0", m("side", 0.7, -0.2));
  x += joint("p5", "prismatic", "e", "f", s(0, 0.1, 0.1), "0.2 0 0", "0 0 1", m("p3", 2.0, 0.05 * scale), scale);
  x += joint("a6", "revolute", "f", "g", s(0.1, 0.1, 0.1), "0 0 0", "0 1 0");
  return x + "</robot>";
}

/// q of the independent chain (a1, a2, p3, a4, p5, a6) from the variables (a1, p3, side, a6).
std::vector<double> expand(const std::vector<double>& v, double scale) {
  return {v[0], -1.5 * v[0] + 0.3, v[1], 0.7 * v[2] - 0.2, 2.0 * v[1] + 0.05 * scale, v[3]};
}

void pose(const Chain& c, const std::vector<double>& q, double T[16]) { tip_pose(c, q.data(), q.size(), T); }

}  // namespace

TEST(KinematicsMimic, VariablesAndLimits) {
  const Chain c = chain_from_urdf_string(mimic_urdf(true, 1.0), "g");
  ASSERT_EQ(c.n_axes(), 6u);
  ASSERT_EQ(c.dof(), 4u);
  const char* names[] = {"a1", "p3", "side", "a6"};
  for (std::size_t j = 0; j < 4; ++j) EXPECT_EQ(c.joint(j).name, names[j]);
  // side is off the path: its limits keep its mimic a4 = 0.7 side - 0.2 inside [-2, 2].
  EXPECT_NEAR(c.joint(2).lower, (-2 + 0.2) / 0.7, 1e-12);
  EXPECT_NEAR(c.joint(2).upper, (2 + 0.2) / 0.7, 1e-12);
  EXPECT_EQ(c.joint(1).type, JointType::prismatic);
  EXPECT_TRUE(c.has_mimic());
  EXPECT_FALSE(chain_from_urdf_string(mimic_urdf(false, 1.0), "g").has_mimic());
}

TEST(KinematicsMimic, ForwardJacobianBatchAndIkAgreeAtTwoScales) {
  for (double scale : {1.0, 1000.0}) {
    const Chain c = chain_from_urdf_string(mimic_urdf(true, scale), "g");
    const Chain free = chain_from_urdf_string(mimic_urdf(false, scale), "g");
    ASSERT_EQ(free.dof(), 6u);
    const double lin = 1e-9 * scale;
    for (int trial = 0; trial < 40; ++trial) {
      std::vector<double> v = {uniform(-2, 2), uniform(-0.5, 0.5) * scale, uniform(-2, 2), uniform(-2, 2)};
      // forward: the same pose as the independent chain at the expanded q
      double T[16], Tf[16];
      pose(c, v, T);
      pose(free, expand(v, scale), Tf);
      for (int k = 0; k < 16; ++k) EXPECT_NEAR(T[k], Tf[k], k % 4 == 3 ? lin : 1e-12);
      // frame Jacobian against central differences in the variables
      ChainData data(c);
      std::vector<double> J(6 * 4), Jp(3 * 4);
      frame_jacobian(c, data, v.data(), v.size(), J.data());
      const Eigen::Vector3d x_tip(0.1 * scale, -0.2 * scale, 0.05 * scale);
      point_jacobian(c, data, v.data(), v.size(), x_tip, Jp.data());
      for (std::size_t j = 0; j < 4; ++j) {
        const double h = 1e-6 * (j == 1 ? scale : 1.0);
        std::vector<double> vp = v, vm = v;
        vp[j] += h, vm[j] -= h;
        double Tp[16], Tm[16];
        pose(c, vp, Tp), pose(c, vm, Tm);
        const double col_scale = j == 1 ? 1.0 : scale;  // linear rows: m/rad or m/m
        for (int r = 0; r < 3; ++r) EXPECT_NEAR(J[r * 4 + j], (Tp[4 * r + 3] - Tm[4 * r + 3]) / (2 * h), 1e-6 * col_scale);
        // angular: vee(dR/dq R^T)
        double W[9] = {};
        for (int r = 0; r < 3; ++r)
          for (int k = 0; k < 3; ++k)
            for (int m = 0; m < 3; ++m) W[3 * r + k] += (Tp[4 * r + m] - Tm[4 * r + m]) / (2 * h) * T[4 * k + m];
        const double ang_tol = j == 1 ? 1e-6 / scale : 1e-6;
        EXPECT_NEAR(J[3 * 4 + j], W[7], ang_tol);
        EXPECT_NEAR(J[4 * 4 + j], W[2], ang_tol);
        EXPECT_NEAR(J[5 * 4 + j], W[3], ang_tol);
        // point Jacobian: the finite difference of the moved point
        for (int r = 0; r < 3; ++r) {
          auto at = [&](const double* Tq) {
            return Tq[4 * r] * x_tip[0] + Tq[4 * r + 1] * x_tip[1] + Tq[4 * r + 2] * x_tip[2] + Tq[4 * r + 3];
          };
          EXPECT_NEAR(Jp[r * 4 + j], (at(Tp) - at(Tm)) / (2 * h), 1e-6 * col_scale);
        }
      }
    }
    // batch kernels: the same as the single calls (rows beyond a SIMD block too)
    const std::size_t N = 11;
    std::vector<double> Q(4 * N), TB(16 * N), JB(24 * N);
    for (std::size_t i = 0; i < N; ++i)
      for (std::size_t j = 0; j < 4; ++j) Q[4 * i + j] = uniform(-1.5, 1.5) * (j == 1 ? 0.3 * scale : 1.0);
    tip_poses_rows(c, Q.data(), 0, N, TB.data());
    frame_jacobians_rows(c, Q.data(), 0, N, JB.data());
    ChainData data(c);
    for (std::size_t i = 0; i < N; ++i) {
      double T[16];
      std::vector<double> J(24);
      tip_pose(c, &Q[4 * i], 4, T);
      frame_jacobian(c, data, &Q[4 * i], 4, J.data());
      for (int k = 0; k < 16; ++k) EXPECT_NEAR(TB[16 * i + k], T[k], 1e-12 * scale);
      for (int k = 0; k < 24; ++k) EXPECT_NEAR(JB[24 * i + k], J[k], 1e-12 * scale);
    }
    // numerical IK: the FK of the answer is the target pose
    for (int trial = 0; trial < 5; ++trial) {
      std::vector<double> v = {uniform(-1.5, 1.5), uniform(-0.3, 0.3) * scale, uniform(-1, 1), uniform(-1.5, 1.5)};
      const Motor target = tip_motor(c, v.data(), v.size());
      IkOptions opt;
      opt.tol_position = 1e-9 * scale;
      opt.max_attempts = 20;
      const IkResult r = solve_ik(c, target, nullptr, 0, opt);
      ASSERT_TRUE(r.converged) << "scale " << scale << " trial " << trial;
      ASSERT_EQ(r.q.size(), 4u);
      const Motor got = tip_motor(c, r.q.data(), r.q.size());
      EXPECT_LT((motor_translation(got) - motor_translation(target)).norm(), 1e-8 * scale);
    }
  }
}

TEST(KinematicsMimic, BadMimicJoints) {
  std::vector<Joint> js(3);
  for (int j = 0; j < 3; ++j) {
    js[j].name = "j" + std::to_string(j);
    js[j].axis = kin::line_bivector(Eigen::Vector3d(0.1 * j, 0, 0), Eigen::Vector3d(0, 0, 1));
  }
  auto expect_invalid = [&](std::vector<Joint> j, const std::string& fragment) {
    try {
      (void)Chain(std::move(j), Motor{});
      ADD_FAILURE() << "expected std::invalid_argument containing '" << fragment << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  auto a = js;
  a[1].mimic = "j1";
  expect_invalid(a, "cannot mimic itself");
  a = js;
  a[1].mimic = "j0", a[2].mimic = "j1";
  expect_invalid(a, "is itself a mimic joint");
  a = js;
  a[1].mimic = "j0", a[1].offset = NAN;
  expect_invalid(a, "must be finite");
  // fuzz finding (tests/fuzz/regressions/urdf/crash-e023...): two independent joints
  // of one name were one variable, and FK read past q; each is its own variable now
  a = js;
  a[2].name = "j0";
  EXPECT_EQ(Chain(a, Motor{}).dof(), 3u);
  a[1].mimic = "j0";
  expect_invalid(a, "ambiguous");
  std::vector<Joint> many(Chain::max_mimic_axes + 1, js[0]);
  many[1].mimic = "j0", many[1].name = "m1";
  for (std::size_t j = 2; j < many.size(); ++j) many[j].name = "k" + std::to_string(j);
  expect_invalid(many, "at most");
}
