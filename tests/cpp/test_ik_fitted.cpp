// FittedArm5 / FittedPanTilt: the nominal model fitted to a perturbed chain, and its
// closed-form branches polished on the exact chain.
// Truths: the perturbed chain is a URDF written by the test (test_support_urdf.hpp)
// from the documented geometry, loaded by the kinematics layer's URDF loader; every
// converged branch is checked by that chain's own forward kinematics (tip_pose), the
// target's generating configuration q* must be among the converged branches, and the
// branch counts are compared with the nominal arm's at the nominal target (the nominal
// model's fk at q*).  Scales: metres and millimetres (the same draws: equal angles).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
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

std::string perturbed_head(double eps, unsigned seed, double scale) {
  auto j = test::pan_tilt_joints(PanTilt::default_h, PanTilt::default_d2, scale);
  std::mt19937_64 g(seed);
  test::perturb(j, eps, eps, scale, g);
  return test::urdf_text(j, "camera");
}

double rot_angle(const double* T, const double* U, bool up_to_xy_sign) {
  // angle of R_T^T R_U, optionally also against R_U with x, y negated
  double best = 10;
  for (int s = 0; s < (up_to_xy_sign ? 2 : 1); ++s) {
    Eigen::Matrix3d A, B;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) A(r, c) = T[4 * r + c], B(r, c) = U[4 * r + c] * (s && c < 2 ? -1.0 : 1.0);
    const Eigen::Matrix3d M = A.transpose() * B;
    const Vec3 v(M(2, 1) - M(1, 2), M(0, 2) - M(2, 0), M(1, 0) - M(0, 1));
    best = std::min(best, std::atan2(0.5 * v.norm(), 0.5 * (M.trace() - 1)));
  }
  return best;
}

using test::same_q;

TEST(IkFitted, NominalArmChainFitsExactlyAndGivesArm5Branches) {
  const Arm5 arm;
  const FittedArm5 fit(arm.chain());
  EXPECT_LT(fit.report().max_angle, 1e-15);
  EXPECT_LT(fit.report().max_offset, 1e-15);
  EXPECT_NEAR(fit.nominal().d0(), arm.d0(), 1e-15);
  EXPECT_NEAR(fit.nominal().h(), arm.h(), 1e-15);
  EXPECT_NEAR(fit.nominal().d1(), arm.d1(), 1e-15);
  EXPECT_NEAR(fit.nominal().d2(), arm.d2(), 1e-15);
  EXPECT_NEAR(fit.nominal().d3(), arm.d3(), 1e-15);
  for (int i = 0; i < 200; ++i) {
    double q[5], T[16];
    for (int j = 0; j < 5; ++j) q[j] = test::uniform(arm.lower()[j], arm.upper()[j]);
    arm.fk(q, T);
    Arm5Result ref;
    arm.ik_pose(T, ref, true);
    FittedArm5Result r;
    fit.ik_pose(T, r);
    ASSERT_EQ(r.converged, ref.count) << i;
    for (int k = 0, m = 0; k < r.count; ++k) {
      if (r.status[k] != BranchStatus::converged) continue;
      ASSERT_EQ(r.branch[k], ref.branch[m]);
      EXPECT_TRUE(same_q(r.q[k].data(), ref.q[m].data(), 5, 1e-12));
      ++m;
    }
    arm.ik_direction(Vec3(T[3], T[7], T[11]), Vec3(T[2], T[6], T[10]), ref, false);
    fit.ik_direction(Vec3(T[3], T[7], T[11]), Vec3(T[2], T[6], T[10]), r);
    ASSERT_EQ(r.count, ref.count);
    EXPECT_EQ(r.converged, ref.count);
    for (int k = 0; k < r.count; ++k) EXPECT_TRUE(same_q(r.q[k].data(), ref.q[k].data(), 5, 1e-12));
  }
}

TEST(IkFitted, NominalArmUrdfWrittenByTheTestFitsToRounding) {
  for (double scale : {1.0, 1000.0}) {
    const auto xml = test::urdf_text(test::arm5_joints(0.125, 0.1, 0.2, 0.15, 0.08, scale), "gripper");
    const FittedArm5 fit = FittedArm5::from_urdf_string(xml);
    EXPECT_LT(fit.report().max_angle, 1e-15);
    EXPECT_LT(fit.report().max_offset, 1e-15 * scale);
    EXPECT_NEAR(fit.nominal().d0(), 0.125 * scale, 1e-15 * scale);
    EXPECT_NEAR(fit.nominal().h(), 0.1 * scale, 1e-15 * scale);
    EXPECT_NEAR(fit.nominal().d1(), 0.2 * scale, 1e-15 * scale);
    EXPECT_NEAR(fit.nominal().d2(), 0.15 * scale, 1e-15 * scale);
    EXPECT_NEAR(fit.nominal().d3(), 0.08 * scale, 1e-15 * scale);
    ASSERT_EQ(fit.report().names.size(), 6u);
    EXPECT_EQ(fit.report().names[1], "shoulder");
    EXPECT_EQ(fit.report().names[5], "tool");
  }
}

struct Tally {
  int targets = 0, nominal = 0, converged = 0, lost = 0, duplicate = 0, other_plane = 0, missed = 0;
  int extra = 0, only_extra = 0;  // solutions from extra seeds; targets whose q* is one of them
};

// The smallest singular value of the tool-line Jacobian at q (rows: tip velocity / L and
// the tool axis' rate in two directions orthogonal to it), from the chain's frame Jacobian.
double tool_line_sigma_min(const Chain& chain, const double* q, double L) {
  ChainData data(chain);
  double J[30], T[16];
  frame_jacobian(chain, data, q, 5, J);
  tip_pose(chain, q, 5, T);
  const Vec3 z(T[2], T[6], T[10]), x(T[0], T[4], T[8]), y(T[1], T[5], T[9]);
  Eigen::Matrix<double, 5, 5> A;
  for (int j = 0; j < 5; ++j) {
    const Vec3 w(J[15 + j], J[20 + j], J[25 + j]);
    A(0, j) = J[j] / L, A(1, j) = J[5 + j] / L, A(2, j) = J[10 + j] / L;
    A(3, j) = w.dot(z.cross(x)), A(4, j) = w.dot(z.cross(y));
  }
  return cgakin::test::singular_values(A)[4];
}

// One perturbed arm, tool-line and pose targets from random q*; every converged branch is
// checked on the chain's own FK, q* must be found.
void run_perturbed_arm(const FittedArm5& fit, const Chain& chain, double scale, Tally& line, Tally& pose,
                       std::vector<std::array<double, 5>>* answers) {
  const Arm5& nom = fit.nominal();
  for (int i = 0; i < 25; ++i) {
    std::array<double, 5> qs;
    for (int j = 0; j < 5; ++j) qs[j] = test::uniform(nom.lower()[j], nom.upper()[j]);
    double T[16], N[16], F[16];
    tip_pose(chain, qs.data(), 5, T);
    nom.fk(qs.data(), N);
    const Vec3 pt(T[3], T[7], T[11]), lt(T[2], T[6], T[10]);
    Arm5Result ref;
    FittedArm5Result r;
    for (int kind = 0; kind < 2; ++kind) {
      Tally& t = kind ? pose : line;
      if (kind) {
        nom.ik_pose(N, ref, true);
        fit.ik_pose(T, r);
      } else {
        nom.ik_direction(Vec3(N[3], N[7], N[11]), Vec3(N[2], N[6], N[10]), ref, false);
        fit.ik_direction(pt, lt, r);
      }
      // extra_seeds off: the nominal (and reach-extended) seeds only, polished as with them on
      FittedArm5Result r0;
      PolishOptions off;
      off.extra_seeds = false;
      if (kind)
        fit.ik_pose(T, r0, off);
      else
        fit.ik_direction(pt, lt, r0, off);
      ASSERT_EQ(r0.count, r0.seeded);
      ASSERT_EQ(r0.seeded, r.seeded);
      for (int k = 0; k < r.seeded; ++k) {
        ASSERT_EQ(r0.status[k], r.status[k]);
        ASSERT_EQ(r0.branch[k], r.branch[k]);
        ASSERT_TRUE(same_q(r0.q[k].data(), r.q[k].data(), 5, 0.0));
      }
      ++t.targets, t.nominal += ref.count, t.converged += r.converged, t.lost += r.lost;
      t.extra += r.count - r.seeded;
      bool found = false, found_nominal = false;
      for (int k = 0; k < r.count; ++k) {
        t.duplicate += r.status[k] == BranchStatus::duplicate;
        t.other_plane += r.status[k] == BranchStatus::other_plane;
        // every entry from an extra seed is a solution, and none is another's repeat
        if (k >= r.seeded) ASSERT_EQ(r.status[k], BranchStatus::converged) << "extra entry " << k;
        if (r.status[k] != BranchStatus::converged) continue;
        for (int e = 0; e < k; ++e)
          ASSERT_FALSE(r.status[e] == BranchStatus::converged && same_q(r.q[e].data(), r.q[k].data(), 5, 1e-7))
              << "entries " << e << " and " << k << " are one solution";
        const bool is_qs = same_q(r.q[k].data(), qs.data(), 5, 1e-8);
        found = found || is_qs;
        found_nominal = found_nominal || (is_qs && k < r.seeded);
        tip_pose(chain, r.q[k].data(), 5, F);
        const double dp = std::sqrt(std::pow(F[3] - T[3], 2) + std::pow(F[7] - T[7], 2) + std::pow(F[11] - T[11], 2));
        ASSERT_LE(dp, 1e-10 * scale) << "branch " << arm5_label(r.branch[k]);
        ASSERT_LE(r.position_residual[k], 1e-10 * scale);
        ASSERT_NEAR(r.position_residual[k], dp, 1e-12 * scale);
        const Vec3 z(F[2], F[6], F[10]);
        const double ang = kind ? rot_angle(T, F, true) : std::atan2(z.cross(lt).norm(), z.dot(lt));
        ASSERT_LE(ang, 1e-10) << "branch " << arm5_label(r.branch[k]);
        ASSERT_NEAR(r.orientation_residual[k], ang, 1e-12);
        if (answers) answers->push_back(r.q[k]);
      }
      // q* must be found on every target.  Near a singular configuration (p2 near the base
      // axis, a straight elbow or wrist) the nominal seed can lie outside Gauss-Newton's basin
      // (its branch reported lost): there the extra seeds find q*.
      t.only_extra += found && !found_nominal;
      if (!found) {
        ++t.missed;
        const double sigma = tool_line_sigma_min(chain, qs.data(), fit.report().size);
        std::cout << "sigma " << sigma << " max angle " << fit.report().max_angle << " scale " << scale << " q* =";
        for (double v : qs) std::cout << " " << v;
        std::cout << "\nnominal verdict " << reach_name(ref.reach) << " count " << ref.count << "\n";
        for (int k = 0; k < r.count; ++k) {
          std::cout << arm5_label(r.branch[k]) << " " << to_string(r.status[k]) << " it " << r.iterations[k] << " res "
                    << r.position_residual[k] << " " << r.orientation_residual[k] << " q";
          for (double v : r.q[k]) std::cout << " " << v;
          std::cout << "\n";
        }
      }
      ASSERT_TRUE(found) << "q* not among the converged branches, kind " << kind << " target " << i;
      if (!found_nominal) {  // found only from an extra seed: ill-conditioned, its nominal branch lost
        EXPECT_LT(tool_line_sigma_min(chain, qs.data(), fit.report().size), 0.05) << "kind " << kind << " target " << i;
        EXPECT_GT(r.lost, 0) << "kind " << kind << " target " << i;
      }
    }
  }
}

TEST(IkFitted, PerturbedArmBranchesReachTheTargetOnTheExactChainInMetresAndMillimetres) {
  for (double eps : {1e-4, 1e-3, 1e-2}) {
    Tally line, pose;
    for (unsigned seed = 1; seed <= 3; ++seed) {
      std::vector<std::array<double, 5>> answers[2];
      std::vector<double> angles[2];
      for (int s = 0; s < 2; ++s) {
        const double scale = s ? 1000.0 : 1.0;
        const Chain chain = chain_from_urdf_string(perturbed_arm(eps, seed, scale));
        const FittedArm5 fit(chain);
        EXPECT_GT(fit.report().max_angle, 0.1 * eps);
        EXPECT_LT(fit.report().max_angle, 10 * eps);
        EXPECT_LT(fit.report().max_offset, 10 * eps * scale);
        angles[s] = fit.report().angle;
        test::rng().seed(seed);  // the same targets at both scales
        Tally l, p;
        run_perturbed_arm(fit, chain, scale, s ? l : line, s ? p : pose, &answers[s]);
        if (HasFatalFailure()) return;
      }
      // millimetres: the same angles (fit and every branch)
      ASSERT_EQ(angles[0].size(), angles[1].size());
      for (std::size_t j = 0; j < angles[0].size(); ++j) EXPECT_NEAR(angles[0][j], angles[1][j], 1e-12);
      ASSERT_EQ(answers[0].size(), answers[1].size()) << "eps " << eps << " seed " << seed;
      for (std::size_t k = 0; k < answers[0].size(); ++k)
        EXPECT_TRUE(same_q(answers[0][k].data(), answers[1][k].data(), 5, 1e-9));
    }
    std::cout << "eps " << eps << "  tool line: " << line.targets << " targets, nominal " << line.nominal
              << " branches, converged " << line.converged << ", lost " << line.lost << ", duplicate "
              << line.duplicate << ", from extra seeds " << line.extra << ", q* found only from an extra seed "
              << line.only_extra << "\n           pose: nominal " << pose.nominal << ", converged " << pose.converged
              << ", lost " << pose.lost << ", other plane " << pose.other_plane << ", from extra seeds " << pose.extra
              << ", q* only from an extra seed " << pose.only_extra << "\n";
    // The tool line (5 equations, 5 joints): the nominal branch count carries over up to the
    // branches lost near singular configurations; a pose: only q* and its exact twins.
    // Measured (10 steps): of the nominal seeds 98.7 %, 96.5 %, 92.3 % of the nominal count
    // converge at 1e-4, 1e-3, 1e-2 (the lost ones reported); the extra seeds add 4, 12, 11
    // solutions, among them q* on the 2, 2, 5 targets (ill-conditioned) whose q* no nominal
    // seed reaches.
    EXPECT_GE(line.converged, 0.9 * line.nominal);
    EXPECT_EQ(line.missed, 0);
    EXPECT_EQ(pose.missed, 0);
    EXPECT_GE(pose.converged, pose.targets);
  }
}

TEST(IkFitted, ToolLineAndPoseGeneratingConfigurationFoundOnAWiderSample) {
  // 40 more arms per perturbation (seeds 11-50; arms beyond the fit's bounds skipped), 25
  // targets each, tool line and pose: q* among the solutions (to 1e-7 rad: ill-conditioned
  // configurations determine q* only to ~1e-8 by residuals of 1e-12), every solution on the
  // chain's FK, every entry from an extra seed converged.  Measured: q* found on every target,
  // on 4, 16, 44 of them (1000, 1000, 925 at 1e-4, 1e-3, 1e-2) only from an extra seed.
  for (double eps : {1e-4, 1e-3, 1e-2}) {
    int missed[2] = {0, 0}, only_extra[2] = {0, 0};
    const int targets = test::for_each_wider_sample_target(eps, [&](const Chain& chain, const FittedArm5& fit,
                                                                    const std::array<double, 5>& qs, unsigned seed) {
      double T[16], F[16];
      tip_pose(chain, qs.data(), 5, T);
      const Vec3 pt(T[3], T[7], T[11]), lt(T[2], T[6], T[10]);
      for (int kind = 0; kind < 2; ++kind) {
        FittedArm5Result r;
        if (kind)
          fit.ik_pose(T, r);
        else
          fit.ik_direction(pt, lt, r);
        bool found = false, nominal = false;
        for (int k = 0; k < r.count; ++k) {
          if (k >= r.seeded) ASSERT_EQ(r.status[k], BranchStatus::converged);
          if (r.status[k] != BranchStatus::converged) continue;
          tip_pose(chain, r.q[k].data(), 5, F);
          ASSERT_LE(std::hypot(F[3] - T[3], F[7] - T[7], F[11] - T[11]), 1e-10);
          const Vec3 z(F[2], F[6], F[10]);
          ASSERT_LE(kind ? rot_angle(T, F, true) : std::atan2(z.cross(lt).norm(), z.dot(lt)), 1e-10);
          const bool is_qs = same_q(r.q[k].data(), qs.data(), 5, 1e-7);
          found = found || is_qs, nominal = nominal || (is_qs && k < r.seeded);
        }
        missed[kind] += !found, only_extra[kind] += found && !nominal;
        if (!found) {
          std::cout << "missed kind " << kind << " eps " << eps << " seed " << seed << " sigma "
                    << tool_line_sigma_min(chain, qs.data(), fit.report().size) << " q* =";
          for (double v : qs) std::cout << " " << v;
          std::cout << "\n";
        }
      }
    });
    std::cout << "eps " << eps << "  wider sample of " << targets << " targets: q* missed on " << missed[0]
              << " (tool line), " << missed[1] << " (pose); found only from an extra seed on " << only_extra[0]
              << ", " << only_extra[1] << "\n";
    EXPECT_GE(targets, 900);
    EXPECT_EQ(missed[0], 0) << "eps " << eps;
    EXPECT_EQ(missed[1], 0) << "eps " << eps;
  }
}

TEST(IkFitted, PerturbedHeadFixatesOnTheExactChainInMetresAndMillimetres) {
  for (double eps : {1e-4, 1e-3, 1e-2}) {
    int nominal = 0, converged = 0, lost = 0;
    for (unsigned seed = 1; seed <= 3; ++seed) {
      for (double scale : {1.0, 1000.0}) {
        const Chain chain = chain_from_urdf_string(perturbed_head(eps, seed, scale));
        const FittedPanTilt fit(chain);
        EXPECT_GT(fit.report().max_angle, 0.1 * eps);
        EXPECT_LT(fit.report().max_angle, 10 * eps);
        test::rng().seed(seed);
        for (int i = 0; i < 40; ++i) {
          // a target on the optical axis of q* at 0.5 .. 3 m
          const std::array<double, 2> qs = {test::uniform(-3, 3), test::uniform(-1.4, 1.4)};
          double T[16], F[16];
          tip_pose(chain, qs.data(), 2, T);
          const double dist = test::uniform(0.5, 3) * scale;
          const Vec3 pt(T[3] + dist * T[2], T[7] + dist * T[6], T[11] + dist * T[10]);
          PanTiltResult ref;
          fit.nominal().ik(pt, ref);
          FittedPanTiltResult r;
          fit.ik(pt, r);
          nominal += ref.count, converged += r.converged, lost += r.lost;
          bool found = false;
          for (int k = 0; k < r.count; ++k) {
            if (r.status[k] != BranchStatus::converged) continue;
            found = found || same_q(r.q[k].data(), qs.data(), 2, 1e-8);
            tip_pose(chain, r.q[k].data(), 2, F);
            const Vec3 c(F[3], F[7], F[11]), z(F[2], F[6], F[10]), d = pt - c;
            ASSERT_GT(z.dot(d), 0);
            ASSERT_LE((d - z * z.dot(d)).norm(), 1e-10 * scale);
            ASSERT_LE(std::atan2(z.cross(d).norm(), z.dot(d)), 1e-10);
          }
          ASSERT_TRUE(found) << "q* not found, eps " << eps << " target " << i;
        }
      }
    }
    std::cout << "eps " << eps << "  pan-tilt: nominal " << nominal << " branches, converged " << converged << ", lost "
              << lost << "\n";
    EXPECT_EQ(converged + lost, nominal);
    if (eps <= 1e-3) {
      EXPECT_EQ(lost, 0);
    }
  }
}

TEST(IkFitted, NominalHeadChainFitsExactly) {
  const PanTilt head;
  const FittedPanTilt fit(head.chain());
  EXPECT_LT(fit.report().max_angle, 1e-15);
  EXPECT_LT(fit.report().max_offset, 1e-15);
  EXPECT_NEAR(fit.nominal().h(), head.h(), 1e-15);
  EXPECT_NEAR(fit.nominal().d2(), head.d2(), 1e-15);
  const FittedPanTilt fu = FittedPanTilt::from_urdf_string(test::urdf_text(test::pan_tilt_joints(0.3, 0.05), "camera"));
  EXPECT_LT(fu.report().max_angle, 1e-15);
  EXPECT_NEAR(fu.nominal().d2(), 0.05, 1e-15);
  for (int i = 0; i < 100; ++i) {
    const Vec3 pt(test::uniform(-3, 3), test::uniform(-3, 3), test::uniform(-3, 3));
    PanTiltResult ref;
    head.ik(pt, ref);
    FittedPanTiltResult r;
    fit.ik(pt, r);
    ASSERT_EQ(r.count, ref.count);
    for (int k = 0; k < r.count; ++k) {
      EXPECT_EQ(r.status[k], BranchStatus::converged);
      EXPECT_TRUE(same_q(r.q[k].data(), ref.q[k].data(), 2, 1e-12));
    }
  }
}

void expect_refused(const std::function<void()>& f, const std::vector<std::string>& words) {
  try {
    f();
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    for (const auto& w : words) EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what();
  }
}

TEST(IkFitted, OtherArmFamiliesAreRefusedWithTheDeviationAndTheBound) {
  // A 5-revolute arm whose shoulder turns about x (a different family).
  auto j = test::arm5_joints(0.125, 0.1, 0.2, 0.15, 0.08);
  j[1].axis = {1, 0, 0};
  expect_refused([&] { (void)FittedArm5::from_urdf_string(test::urdf_text(j, "gripper")); },
                 {"shoulder", "1.5708", "max_angle = 0.05", "not of the Arm5 family"});
  // six joints
  auto j6 = test::arm5_joints(0.125, 0.1, 0.2, 0.15, 0.08);
  j6.insert(j6.begin() + 5, test::UrdfJoint{"extra", "revolute", {0, 0.01, 0}, {0, 0, 0}, {0, 1, 0}});
  expect_refused([&] { (void)FittedArm5::from_urdf_string(test::urdf_text(j6, "gripper")); },
                 {"expected a chain of 5 revolute joints, got 6"});
  // the arm is not a head, the head not an arm
  expect_refused([&] { (void)FittedPanTilt(Arm5().chain()); }, {"expected a chain of 2 revolute joints, got 5"});
  expect_refused([&] { (void)FittedArm5(PanTilt().chain()); }, {"expected a chain of 5 revolute joints, got 2"});
  // an elbow point 3 cm off the shoulder plane: offsets beyond a tight bound
  // the elbow 3 cm out of the arm plane (along its own axis): the roll axis through p1 moves
  auto jo = test::arm5_joints(0.125, 0.1, 0.2, 0.15, 0.08);
  jo[2].xyz[2] = 0.03;
  expect_refused([&] { (void)FittedArm5::from_urdf_string(test::urdf_text(jo, "gripper")); },
                 {"roll", "offset 0.03", "max_offset_rel * size = 0.05 * 0.555 = 0.02775"});
  EXPECT_NO_THROW((void)FittedArm5::from_urdf_string(test::urdf_text(jo, "gripper"), "", "", {0.05, 0.06}));
  // a tilted camera mount beyond the angle bound; a tight bound refuses a 1e-2 perturbation
  auto jh = test::pan_tilt_joints(0.3, 0.05);
  jh[2].rpy[0] = 0.2;
  expect_refused([&] { (void)FittedPanTilt::from_urdf_string(test::urdf_text(jh, "camera")); },
                 {"camera frame", "0.2 rad", "max_angle = 0.05"});
  expect_refused([&] { (void)FittedArm5::from_urdf_string(perturbed_arm(1e-2, 1, 1.0), "", "", {1e-3, 0.05}); },
                 {"max_angle = 0.001"});
  expect_refused([&] { (void)FittedArm5(Arm5().chain(), {-1.0, 0.05}); }, {"max_angle and max_offset_rel"});
}

TEST(IkFitted, BadTargetsAndOptionsAreRefused) {
  const FittedArm5 fit(Arm5().chain());
  FittedArm5Result r;
  double T[16] = {2, 0, 0, 0.1, 0, 2, 0, 0.3, 0, 0, 2, 0.1, 0, 0, 0, 1};
  expect_refused([&] { fit.ik_pose(T, r); }, {"not orthonormal", "tolerance 1e-6"});
  T[0] = NAN;
  expect_refused([&] { fit.ik_pose(T, r); }, {"NaN"});
  expect_refused([&] { fit.ik_direction(Vec3(0.1, 0.3, 0.1), Vec3(0, 0, 0), r); }, {"non-zero"});
  PolishOptions o;
  o.tol_rel = 0;
  expect_refused([&] { fit.ik_direction(Vec3(0.1, 0.3, 0.1), Vec3(0, 1, 0), r, o); }, {"tol_rel > 0"});
  FittedPanTiltResult h;
  expect_refused([&] { FittedPanTilt(PanTilt().chain()).ik(Vec3(NAN, 0, 1), h); }, {"NaN"});
}

}  // namespace
