// FittedArm5's other target kinds: position + gripper plane (eqs 96-101), tool line with a
// gripper plane, position only -- the nominal branches polished on the exact chain.
// Truths: the perturbed chain is a URDF written by the test from the documented geometry
// (test_support_urdf.hpp); every converged branch is checked by that chain's own forward
// kinematics (tip_pose) on the target's constraints; the generating configuration q* must be
// among the converged branches (position + plane: on every target; tool line with a plane
// and position only as before); on the exact nominal chain the result is Arm5's own branches.
// Scales: metres and millimetres (the same draws: equal angles).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <iostream>
#include <memory>
#include <random>

#include "cgakin/ik/fitted_arm.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/jacobian.hpp"
#include "cgakin/kinematics/urdf.hpp"
#include "cgakin/numeric/angles.hpp"
#include "test_support.hpp"
#include "test_support_urdf.hpp"
#include "test_oracles.hpp"

namespace {

using namespace cgakin;
using Vec3 = Eigen::Vector3d;

std::string perturbed_arm(double eps, unsigned seed, double scale) { return test::perturbed_arm5_urdf(eps, seed, scale); }

bool same_q(const double* a, const double* b, double tol) { return test::same_q(a, b, 5, tol); }

Vec3 col(const double* T, int c) { return Vec3(T[c], T[4 + c], T[8 + c]); }

// The smallest singular value of the position + plane Jacobian at q (rows: tip velocity / L,
// the rates of z . n and y . n), from the chain's frame Jacobian.
double plane_sigma_min(const Chain& chain, const double* q, const Vec3& n, double L) {
  ChainData data(chain);
  double J[30], T[16];
  frame_jacobian(chain, data, q, 5, J);
  tip_pose(chain, q, 5, T);
  const Vec3 y = col(T, 1), z = col(T, 2);
  Eigen::Matrix<double, 5, 5> A;
  for (int j = 0; j < 5; ++j) {
    const Vec3 w(J[15 + j], J[20 + j], J[25 + j]);
    A(0, j) = J[j] / L, A(1, j) = J[5 + j] / L, A(2, j) = J[10 + j] / L;
    A(3, j) = w.dot(z.cross(n)), A(4, j) = w.dot(y.cross(n));
  }
  return cgakin::test::singular_values(A)[4];
}

TEST(IkFittedPlane, NominalArmChainGivesArm5PlaneAndPositionBranches) {
  const Arm5 arm;
  const FittedArm5 fit(arm.chain());
  test::rng().seed(7);
  for (int i = 0; i < 60; ++i) {
    double q[5], T[16];
    for (int j = 0; j < 5; ++j) q[j] = test::uniform(arm.lower()[j], arm.upper()[j]);
    arm.fk(q, T);
    const Vec3 pt = col(T, 3), n = col(T, 0), lt = col(T, 2);
    Arm5Result ref;
    FittedArm5Result r;
    arm.ik_position_plane(pt, n, ref);
    fit.ik_position_plane(pt, n, r);
    ASSERT_EQ(r.count, ref.count) << i;
    EXPECT_EQ(r.converged, ref.count) << i;
    for (int k = 0; k < r.count; ++k) {
      EXPECT_EQ(r.branch[k] & 15u, ref.branch[k] & 15u);  // the root number (bits 4..) may differ at 1e-16
      EXPECT_TRUE(same_q(r.q[k].data(), ref.q[k].data(), 1e-9)) << i << " " << arm5_label(ref.branch[k]);
    }
    arm.ik_position(pt, ref);
    fit.ik_position(pt, r);
    ASSERT_EQ(r.count, ref.count);
    EXPECT_EQ(r.converged, ref.count);
    for (int k = 0; k < r.count; ++k) EXPECT_TRUE(same_q(r.q[k].data(), ref.q[k].data(), 1e-12));
    arm.ik_direction_plane(pt, lt, n, ref);
    fit.ik_direction_plane(pt, lt, n, r);
    EXPECT_EQ(r.converged, ref.count);
  }
}

struct Tally {
  int targets = 0, nominal = 0, converged = 0, lost = 0, missed = 0, extra = 0, extra_solutions = 0;
};

// Position + plane targets of random q* on one perturbed arm: every converged branch on the
// chain's FK (tool point, x along +-n), no solution twice, the extra seeds' entries all
// solutions, and q* found on every target (near folds of the nominal (96-101) condition,
// where the nominal arm at the real target has fewer roots, through the extra seeds).
void run_plane(const FittedArm5& fit, const Chain& chain, double scale, Tally& t, std::vector<std::array<double, 5>>& ans) {
  const Arm5& nom = fit.nominal();
  for (int i = 0; i < 25; ++i) {
    std::array<double, 5> qs;
    for (int j = 0; j < 5; ++j) qs[j] = test::uniform(nom.lower()[j], nom.upper()[j]);
    double T[16], N[16], F[16];
    tip_pose(chain, qs.data(), 5, T);
    nom.fk(qs.data(), N);
    const Vec3 pt = col(T, 3), n = col(T, 0);
    Arm5Result ref;
    nom.ik_position_plane(col(N, 3), col(N, 0), ref);
    FittedArm5Result r;
    fit.ik_position_plane(pt, n, r);
    ++t.targets, t.nominal += ref.count, t.converged += r.converged, t.lost += r.lost;
    bool found = false;
    for (int k = 0; k < r.count; ++k) {
      if (r.status[k] != BranchStatus::converged) continue;
      found = found || same_q(r.q[k].data(), qs.data(), 1e-8);
      tip_pose(chain, r.q[k].data(), 5, F);
      const double dp = (col(F, 3) - pt).norm();
      ASSERT_LE(dp, 1e-10 * scale) << arm5_label(r.branch[k]);
      ASSERT_NEAR(r.position_residual[k], dp, 1e-12 * scale);
      const Vec3 x = col(F, 0);
      const double ang = std::atan2(x.cross(n).norm(), std::abs(x.dot(n)));
      ASSERT_LE(ang, 1e-10) << arm5_label(r.branch[k]);
      ASSERT_NEAR(r.orientation_residual[k], ang, 1e-12);
      ASSERT_LE(std::abs(col(F, 2).dot(n)), 1e-10);  // the tool direction lies in the plane
      ans.push_back(r.q[k]);
    }
    for (int k = r.seeded; k < r.count; ++k) ASSERT_EQ(r.status[k], BranchStatus::converged);  // extras: solutions only
    for (int k = 0; k < r.count; ++k)  // duplicates merged: no solution twice
      for (int e = 0; e < k && r.status[k] == BranchStatus::converged; ++e)
        ASSERT_FALSE(r.status[e] == BranchStatus::converged && same_q(r.q[k].data(), r.q[e].data(), 1e-7)) << i << " " << k << " " << e;
    t.missed += !found;
    bool seeded = false;  // q* the polish of a nominal seed, or found only from an extra seed
    for (int k = 0; k < r.seeded; ++k) seeded = seeded || (r.status[k] == BranchStatus::converged && same_q(r.q[k].data(), qs.data(), 1e-8));
    t.extra += found && !seeded;
    t.extra_solutions += r.count - r.seeded;
    if (!found) {
      std::cout << "sigma " << plane_sigma_min(chain, qs.data(), n, fit.report().size) << " q*";
      for (double v : qs) std::cout << " " << v;
      std::cout << "\nnominal at the nominal target " << ref.count << ", verdict " << reach_name(r.reach) << "\n";
      for (int k = 0; k < r.count; ++k) {
        std::cout << arm5_label(r.branch[k]) << " " << to_string(r.status[k]) << " it " << r.iterations[k] << " res "
                  << r.position_residual[k] << " " << r.orientation_residual[k] << " q";
        for (double v : r.q[k]) std::cout << " " << v;
        std::cout << "\n";
      }
    }
    ASSERT_TRUE(found) << "q* not among the converged branches, target " << i << " nominal " << ref.count;
  }
}

// Position-only targets: every converged branch reaches p_t on the chain's FK.
void run_position(const FittedArm5& fit, const Chain& chain, double scale, Tally& t, std::vector<std::array<double, 5>>& ans) {
  const Arm5& nom = fit.nominal();
  for (int i = 0; i < 25; ++i) {
    std::array<double, 5> qs;
    for (int j = 0; j < 5; ++j) qs[j] = test::uniform(nom.lower()[j], nom.upper()[j]);
    double T[16], F[16];
    tip_pose(chain, qs.data(), 5, T);
    Arm5Result ref;
    nom.ik_position(col(T, 3), ref);
    FittedArm5Result r;
    fit.ik_position(col(T, 3), r);
    ASSERT_EQ(r.count, ref.count);
    ++t.targets, t.nominal += ref.count, t.converged += r.converged, t.lost += r.lost;
    for (int k = 0; k < r.count; ++k) {
      if (r.status[k] != BranchStatus::converged) continue;
      tip_pose(chain, r.q[k].data(), 5, F);
      ASSERT_LE((col(F, 3) - col(T, 3)).norm(), 1e-10 * scale);
      ASSERT_EQ(r.orientation_residual[k], 0.0);
      ans.push_back(r.q[k]);
    }
  }
}

TEST(IkFittedPlane, PerturbedArmPlaneAndPositionTargetsOnTheExactChainInMetresAndMillimetres) {
  for (double eps : {1e-4, 1e-3, 1e-2}) {
    Tally plane, position;
    for (unsigned seed = 1; seed <= 3; ++seed) {
      std::vector<std::array<double, 5>> answers[2];
      for (int s = 0; s < 2; ++s) {
        const double scale = s ? 1000.0 : 1.0;
        const Chain chain = chain_from_urdf_string(perturbed_arm(eps, seed, scale));
        const FittedArm5 fit(chain);
        Tally a, b;
        test::rng().seed(seed);  // the same targets at both scales
        run_plane(fit, chain, scale, s ? a : plane, answers[s]);
        if (HasFatalFailure()) return;
        run_position(fit, chain, scale, s ? b : position, answers[s]);
        if (HasFatalFailure()) return;
      }
      ASSERT_EQ(answers[0].size(), answers[1].size()) << "eps " << eps << " seed " << seed;
      for (std::size_t k = 0; k < answers[0].size(); ++k) EXPECT_TRUE(same_q(answers[0][k].data(), answers[1][k].data(), 1e-9));
    }
    std::cout << "eps " << eps << "  position + plane: " << plane.targets << " targets, nominal " << plane.nominal
              << " branches, converged " << plane.converged << " (of which from extra seeds " << plane.extra_solutions
              << "), lost " << plane.lost << ", q* missed " << plane.missed << ", q* found from an extra seed only "
              << plane.extra << "\n           position: nominal " << position.nominal << ", converged " << position.converged
              << ", lost " << position.lost << "\n";
    EXPECT_GE(plane.converged, 0.9 * plane.nominal);
    EXPECT_EQ(plane.missed, 0);  // ASSERTed per target in run_plane
    EXPECT_GE(position.converged, 0.95 * position.nominal);
  }
}

TEST(IkFittedPlane, GeneratingConfigurationFoundOnAWiderSample) {
  // 40 more arms per perturbation (seeds 11-50; arms beyond the fit's bounds skipped), 25
  // targets each: q* among the solutions (to 1e-7 rad: near a straight elbow or a double root
  // the chain's q* is only determined to ~1e-8 by residuals of 1e-12), each solution checked
  // on the chain's FK.  Measured: 0, 0, 2 missed at 1e-4, 1e-3, 1e-2 (of 1000, 1000, 925).
  for (double eps : {1e-4, 1e-3, 1e-2}) {
    int missed = 0;
    const int targets = test::for_each_wider_sample_target(eps, [&](const Chain& chain, const FittedArm5& fit,
                                                                    const std::array<double, 5>& qs, unsigned) {
      double T[16], F[16];
      tip_pose(chain, qs.data(), 5, T);
      FittedArm5Result r;
      fit.ik_position_plane(col(T, 3), col(T, 0), r);
      bool found = false;
      for (int k = 0; k < r.count; ++k) {
        if (r.status[k] != BranchStatus::converged) continue;
        tip_pose(chain, r.q[k].data(), 5, F);
        ASSERT_LE((col(F, 3) - col(T, 3)).norm(), 1e-10);
        found = found || same_q(r.q[k].data(), qs.data(), 1e-7);
      }
      missed += !found;
    });
    std::cout << "eps " << eps << "  wider sample: q* missed on " << missed << " of " << targets << " targets\n";
    EXPECT_GE(targets, 900);
    EXPECT_LE(missed, 3) << "eps " << eps;
  }
}

TEST(IkFittedPlane, ZUpUrdfFitsAfterItsBaseTransform) {
  // The URDF turns the first joint frame by roll pi/2 (e2 -> e3): the base axis is the URDF's z.
  const double B[16] = {1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1};  // columns e1, e3, -e2
  for (double scale : {1.0, 1000.0}) {
    auto j = test::arm5_joints(0.125, 0.1, 0.2, 0.15, 0.08, scale);
    j[0].rpy = {M_PI / 2, 0, 0};
    const Chain zup = chain_from_urdf_string(test::urdf_text(j, "gripper"));
    EXPECT_THROW((void)FittedArm5(zup), std::invalid_argument);  // the z axis is not the nominal y
    const FittedArm5 fit(chain_in_nominal_frame(zup, B));
    EXPECT_LT(fit.report().max_angle, 1e-15);
    EXPECT_LT(fit.report().max_offset, 1e-15 * scale);
    EXPECT_NEAR(fit.nominal().d1(), 0.2 * scale, 1e-15 * scale);
    const Arm5 arm(0.125 * scale, 0.1 * scale, 0.2 * scale, 0.15 * scale, 0.08 * scale);
    for (int i = 0; i < 20; ++i) {
      double q[5], T[16], Z[16], F[16];
      for (int k = 0; k < 5; ++k) q[k] = test::uniform(-1.5, 1.5);
      arm.fk(q, T);
      fit.fk(q, F);
      tip_pose(zup, q, 5, Z);  // the URDF's own frame: Z = B T
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
          double bt = 0;
          for (int k = 0; k < 4; ++k) bt += B[4 * r + k] * T[4 * k + c];
          EXPECT_NEAR(Z[4 * r + c], bt, 1e-12 * scale);
          EXPECT_NEAR(F[4 * r + c], T[4 * r + c], 1e-12 * scale);
        }
      FittedArm5Result res;
      fit.ik_pose(T, res);
      bool found = false;
      for (int k = 0; k < res.count; ++k) found = found || (res.status[k] == BranchStatus::converged && same_q(res.q[k].data(), q, 1e-8));
      EXPECT_TRUE(found);
    }
  }
  const double bad[16] = {2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  EXPECT_THROW((void)chain_in_nominal_frame(Arm5().chain(), bad), std::invalid_argument);
}

TEST(IkFittedPlane, BadPlaneTargetsAreRefused) {
  const FittedArm5 fit(Arm5().chain());
  FittedArm5Result r;
  EXPECT_THROW(fit.ik_position_plane(Vec3(0.1, 0.3, 0.1), Vec3(0, 0, 0), r), std::invalid_argument);
  EXPECT_THROW(fit.ik_position_plane(Vec3(NAN, 0.3, 0.1), Vec3(1, 0, 0), r), std::invalid_argument);
  EXPECT_THROW(fit.ik_position(Vec3(0.1, INFINITY, 0.1), r), std::invalid_argument);
  EXPECT_THROW(fit.ik_direction_plane(Vec3(0.1, 0.3, 0.1), Vec3(0, 1, 0), Vec3(0, 1, 0), r), std::invalid_argument);
  PolishOptions o;
  o.max_iterations = -1;
  EXPECT_THROW(fit.ik_position(Vec3(0.1, 0.3, 0.1), r, o), std::invalid_argument);
}

}  // namespace
