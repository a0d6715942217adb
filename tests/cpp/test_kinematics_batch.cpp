// The SIMD batch kernels (kinematics/batch.hpp) against the single-configuration
// functions tip_pose and frame_jacobian, on random revolute + prismatic chains.
#include <cmath>
#include <string>
#include <vector>

#include "cgakin/algebra/constants.hpp"
#include "cgakin/kinematics/batch.hpp"
#include "cgakin/kinematics/chain.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "cgakin/kinematics/jacobian.hpp"
#include "test_support.hpp"

using namespace cgakin;
using cgakin::test::uniform;

namespace {

/// A random chain: joint types drawn at random (about a third prismatic),
/// arbitrary axis lines, random home tip motor.
Chain random_mixed_chain(int n) {
  std::vector<Joint> joints(n);
  for (int j = 0; j < n; ++j) {
    double d[3] = {uniform(), uniform(), uniform() + 0.2}, p[3] = {uniform(-2, 2), uniform(-2, 2), uniform(-2, 2)};
    const bool prism = uniform() < -0.33;
    joints[j].type = prism ? JointType::prismatic : JointType::revolute;
    joints[j].axis = prism ? kin::line_at_infinity(test::v3(d)) : kin::line_bivector(test::v3(p), test::v3(d));
    joints[j].name = "j" + std::to_string(j);
  }
  return Chain(joints, test::random_motor());
}

std::vector<double> random_rows(const Chain& c, std::size_t rows, double r) {
  std::vector<double> Q(rows * c.dof());
  for (auto& v : Q) v = uniform(-r, r);
  return Q;
}

void check_rows(const Chain& c, const std::vector<double>& Q, std::size_t rows, std::size_t begin, std::size_t end) {
  const std::size_t n = c.dof();
  std::vector<double> T(16 * rows, -7.0), J(6 * n * rows, -7.0);
  tip_poses_rows(c, Q.data(), begin, end, T.data());
  frame_jacobians_rows(c, Q.data(), begin, end, J.data());
  ChainData data(c);
  std::vector<double> Jr(6 * n);
  for (std::size_t i = 0; i < rows; ++i) {
    const bool in = i >= begin && i < end;
    double Tr[16];
    tip_pose(c, Q.data() + i * n, n, Tr);
    for (int k = 0; k < 16; ++k) {
      if (in)
        ASSERT_NEAR(T[16 * i + k], Tr[k], 1e-13) << "dof " << n << " row " << i << " entry " << k;
      else
        ASSERT_EQ(T[16 * i + k], -7.0) << "row " << i << " outside [" << begin << ", " << end << ") written";
    }
    frame_jacobian(c, data, Q.data() + i * n, n, Jr.data());
    for (std::size_t k = 0; k < 6 * n; ++k) {
      if (in)
        ASSERT_NEAR(J[6 * n * i + k], Jr[k], 1e-13) << "dof " << n << " row " << i << " entry " << k;
      else
        ASSERT_EQ(J[6 * n * i + k], -7.0) << "row " << i << " outside [" << begin << ", " << end << ") written";
    }
  }
}

}  // namespace

TEST(KinematicsBatch, LanesAreFourOrEight) {
  const std::size_t w = batch_lanes();
  EXPECT_TRUE(w == 4 || w == 8) << w;
}

TEST(KinematicsBatch, MatchesSingleCallsOnRandomChains) {
  const std::size_t W = batch_lanes();
  for (int n = 1; n <= 12; ++n) {
    for (int trial = 0; trial < 3; ++trial) {
      const Chain c = random_mixed_chain(n);
      // Row counts around and between multiples of the lane width.
      for (std::size_t rows : {std::size_t(1), W - 1, W, W + 1, 2 * W + 3, 5 * W - 1, std::size_t(37)}) {
        const auto Q = random_rows(c, rows, 3.5);
        check_rows(c, Q, rows, 0, rows);
      }
    }
  }
}

TEST(KinematicsBatch, SubrangesWriteOnlyTheirRows) {
  const std::size_t W = batch_lanes();
  const Chain c = random_mixed_chain(7);
  const std::size_t rows = 4 * W + 5;
  const auto Q = random_rows(c, rows, 3.0);
  check_rows(c, Q, rows, 3, rows - 2);
  check_rows(c, Q, rows, W, 3 * W);
  check_rows(c, Q, rows, 5, 5);  // empty
}

TEST(KinematicsBatch, AllPrismaticAndAllRevolute) {
  for (bool prism : {false, true}) {
    std::vector<Joint> joints(6);
    for (int j = 0; j < 6; ++j) {
      double d[3] = {uniform(), uniform(), uniform() + 0.2}, p[3] = {uniform(), uniform(), uniform()};
      joints[j].type = prism ? JointType::prismatic : JointType::revolute;
      joints[j].axis = prism ? kin::line_at_infinity(test::v3(d)) : kin::line_bivector(test::v3(p), test::v3(d));
      joints[j].name = "j" + std::to_string(j);
    }
    const Chain c(joints, test::random_motor());
    const std::size_t rows = 3 * batch_lanes() + 1;
    const auto Q = random_rows(c, rows, 3.0);
    check_rows(c, Q, rows, 0, rows);
  }
}

TEST(KinematicsBatch, LargeAnglesAndHalfTurns) {
  // Angles at quadrant boundaries of the half-angle reduction, large angles
  // and angles beyond the polynomial's range (library fallback in some lanes).
  const Chain c = random_mixed_chain(5);
  const std::size_t n = c.dof(), rows = 4 * batch_lanes() + 3;
  auto Q = random_rows(c, rows, 3.0);
  const double special[] = {pi, -pi, 2 * pi, 3 * pi, 0.5 * pi, 1e3 + 0.1, -4e4, 3e5, -1e7, 0.0};
  for (std::size_t k = 0; k < rows * n; k += 3) Q[k] = special[(k / 3) % 10];
  // A prismatic joint moved far scales the tolerance: keep the test to revolute
  // lanes for huge values by clamping prismatic entries.
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < n; ++j)
      if (c.is_prismatic(j) && std::fabs(Q[i * n + j]) > 10) Q[i * n + j] = 1.0;
  check_rows(c, Q, rows, 0, rows);
}

TEST(KinematicsBatch, LongChainScalarPath) {
  // Longer than the SIMD Jacobian's stack buffer: must still be right.
  const Chain c = random_mixed_chain(40);
  const std::size_t rows = 2 * batch_lanes() + 1;
  std::vector<double> Q(rows * c.dof());
  for (auto& v : Q) v = uniform(-0.3, 0.3);
  const std::size_t n = c.dof();
  std::vector<double> T(16 * rows), J(6 * n * rows);
  tip_poses_rows(c, Q.data(), 0, rows, T.data());
  frame_jacobians_rows(c, Q.data(), 0, rows, J.data());
  ChainData data(c);
  std::vector<double> Jr(6 * n);
  for (std::size_t i = 0; i < rows; ++i) {
    double Tr[16];
    tip_pose(c, Q.data() + i * n, n, Tr);
    for (int k = 0; k < 16; ++k) ASSERT_NEAR(T[16 * i + k], Tr[k], 1e-11 * (1 + std::fabs(Tr[k])));
    frame_jacobian(c, data, Q.data() + i * n, n, Jr.data());
    for (std::size_t k = 0; k < 6 * n; ++k) ASSERT_NEAR(J[6 * n * i + k], Jr[k], 1e-11 * (1 + std::fabs(Jr[k])));
  }
}
