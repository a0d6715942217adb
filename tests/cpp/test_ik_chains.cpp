// Arm5::chain() and PanTilt::chain(): the kinematics-layer Chain of each model.
// Truths: the model's own fk, i.e. its joint motors by motor_exp of each line on its home
// frame (fk_motor(q) * home_frame(), a different code path from the Chain's blocked
// half-angle joint motors; fk itself is checked against Rodrigues rotations in
// test_ik_arm5_pose.cpp), and central finite differences of fk for the Chain's frame Jacobian
// (linear rows: the tip position; angular rows: the axial vector of dR R^T).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "cgakin/ik/arm5.hpp"
#include "cgakin/ik/pan_tilt.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "cgakin/kinematics/jacobian.hpp"
#include "test_support.hpp"

namespace {

using namespace cgakin;

template <class Model, int Dof>
void expect_chain_is_the_model(const Model& model, const Chain& chain, const std::vector<std::string>& names,
                               double scale) {
  ASSERT_EQ(chain.dof(), static_cast<std::size_t>(Dof));
  for (int j = 0; j < Dof; ++j) {
    EXPECT_EQ(chain.joint(j).name, names[j]);
    EXPECT_EQ(chain.joint(j).lower, model.lower()[j]);
    EXPECT_EQ(chain.joint(j).upper, model.upper()[j]);
  }
  ChainData data(chain);
  for (int i = 0; i < 300; ++i) {
    double q[Dof], T[16], F[16];
    for (int j = 0; j < Dof; ++j) q[j] = test::uniform(-3, 3);
    kin::motor_to_matrix(model.fk_motor(q) * model.home_frame(), T);  // motor_exp path
    tip_pose(chain, q, Dof, F);
    double G[16];
    model.fk(q, G);
    for (int k = 0; k < 16; ++k) ASSERT_NEAR(G[k], F[k], 1e-12 * (k % 4 == 3 ? scale : 1.0)) << "fk, the chain's tip";
    for (int k = 0; k < 16; ++k) ASSERT_NEAR(F[k], T[k], 1e-12 * (k % 4 == 3 ? scale : 1.0)) << k;
    // frame Jacobian against central differences of the model's fk
    double J[6 * Dof];
    frame_jacobian(chain, data, q, Dof, J);
    constexpr double h = 1e-6;
    for (int j = 0; j < Dof; ++j) {
      double qp[Dof], qm[Dof], Tp[16], Tm[16];
      for (int c = 0; c < Dof; ++c) qp[c] = qm[c] = q[c];
      qp[j] += h, qm[j] -= h;
      model.fk(qp, Tp);
      model.fk(qm, Tm);
      for (int r = 0; r < 3; ++r) EXPECT_NEAR(J[r * Dof + j], (Tp[4 * r + 3] - Tm[4 * r + 3]) / (2 * h), 1e-8 * scale);
      // dR/dq R^T = [w]_x
      double W[9] = {0};
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          for (int c = 0; c < 3; ++c) W[3 * a + b] += (Tp[4 * a + c] - Tm[4 * a + c]) / (2 * h) * T[4 * b + c];
      EXPECT_NEAR(J[3 * Dof + j], W[7], 1e-8);
      EXPECT_NEAR(J[4 * Dof + j], W[2], 1e-8);
      EXPECT_NEAR(J[5 * Dof + j], W[3], 1e-8);
    }
    if (::testing::Test::HasFailure()) return;
  }
}

TEST(IkChains, Arm5ChainIsTheArmInMetresAndMillimetres) {
  expect_chain_is_the_model<Arm5, 5>(Arm5(), Arm5().chain(), {"base", "shoulder", "elbow", "roll", "wrist"}, 1.0);
  const Arm5 mm(125, 100, 200, 150, 80);
  expect_chain_is_the_model<Arm5, 5>(mm, mm.chain(), {"base", "shoulder", "elbow", "roll", "wrist"}, 1000.0);
}

TEST(IkChains, PanTiltChainIsTheHeadInMetresAndMillimetres) {
  expect_chain_is_the_model<PanTilt, 2>(PanTilt(), PanTilt().chain(), {"pan", "tilt"}, 1.0);
  const PanTilt mm(300, 50);
  expect_chain_is_the_model<PanTilt, 2>(mm, mm.chain(), {"pan", "tilt"}, 1000.0);
}

TEST(IkChains, ChainFromLinesChecksItsArguments) {
  const std::vector<LineBivector> lines(2, Arm5().joint_lines()[0]);
  EXPECT_THROW((void)chain_from_lines(lines, Motor{}, {JointType::revolute}), std::invalid_argument);
  EXPECT_THROW((void)chain_from_lines(lines, Motor{}, {}, {"a"}), std::invalid_argument);
  const Chain c = chain_from_lines(lines, Motor{});
  EXPECT_EQ(c.joint(1).name, "joint2");
  EXPECT_TRUE(std::isinf(c.joint(0).lower));
}

}  // namespace
