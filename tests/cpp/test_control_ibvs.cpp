// The IBVS baseline: ViSP's point interaction matrix against finite differences of a
// moving camera, the stacked law against Eigen's pseudo-inverse, and its closed loop.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "cgakin/control/ibvs.hpp"
#include "test_support.hpp"
#include "test_oracles.hpp"

namespace cgakin {
namespace {

using test::uniform;

TEST(ControlIbvs, InteractionMatrixMatchesAMovingCamera) {
  // A camera moving with twist (v, w) (camera axes) sees the fixed point P (camera coords)
  // move as Pdot = -v - w x P; d/dt (X/Z, Y/Z) by central differences of that motion.
  for (int it = 0; it < 100; ++it) {
    const Eigen::Vector3d P(uniform(-1, 1), uniform(-1, 1), uniform(0.5, 3));
    Eigen::Matrix<double, 6, 1> tw;
    for (int i = 0; i < 6; ++i) tw[i] = uniform(-1, 1);
    const Eigen::Vector3d v = tw.head<3>(), w = tw.tail<3>();
    auto at = [&](double t) {
      // the camera frame after time t: rotation exp(t [w]x), translation t v (first order is all we need
      // for the derivative at 0, and the exact motion is used: P(t) = R(t)^T (P - c(t)))
      const double a = w.norm() * t;
      const Eigen::Matrix3d R = Eigen::AngleAxisd(a, w.normalized()).toRotationMatrix();
      const Eigen::Vector3d c = v * t;  // derivative at 0 is v whatever the coupling
      const Eigen::Vector3d Pt = R.transpose() * (P - c);
      return Eigen::Vector2d(Pt[0] / Pt[2], Pt[1] / Pt[2]);
    };
    const double h = 1e-6;
    const Eigen::Vector2d fd = (at(h) - at(-h)) / (2 * h);
    double L[12];
    point_interaction_matrix(P[0] / P[2], P[1] / P[2], P[2], L);
    const Eigen::Map<const Eigen::Matrix<double, 2, 6, Eigen::RowMajor>> Lm(L);
    EXPECT_LT((Lm * tw - fd).norm(), 1e-8 * (1 + fd.norm()));
  }
}

TEST(ControlIbvs, FeatureJacobianEqualsTheVisualJacobianAtTheTrueDepth) {
  for (double s : {1.0, 1000.0}) {
    const StereoHead head(PanTilt(0.3 * s, 0.05 * s), 0.12 * s);
    const IbvsController ctl(head);
    for (int it = 0; it < 100; ++it) {
      const double q[2] = {uniform(-3, 3), uniform(-1.4, 1.4)};
      const Eigen::Vector3d x =
          head.fixation_point(q, uniform(0.5, 3) * s) + s * Eigen::Vector3d(uniform(-.1, .1), uniform(-.1, .1), uniform(-.1, .1));
      const Eigen::Matrix<double, 4, 2> J = head.visual_jacobian(q, x);
      const StereoRig rig = head.rig(q);
      for (int k = 0; k < 2; ++k) {
        const Camera& c = k ? rig.right() : rig.left();
        double uv[2];
        c.project(x.data(), 1, uv);
        const Eigen::Vector3d xc = matx_mul(c.R(), x) + c.t();
        double LJ[4];
        ctl.feature_jacobian(q, k, uv, xc[2], LJ);
        const double mx = J.block<2, 2>(2 * k, 0).cwiseAbs().maxCoeff();
        EXPECT_NEAR(LJ[0], J(2 * k, 0), 1e-11 * mx);
        EXPECT_NEAR(LJ[1], J(2 * k, 1), 1e-11 * mx);
        EXPECT_NEAR(LJ[2], J(2 * k + 1, 0), 1e-11 * mx);
        EXPECT_NEAR(LJ[3], J(2 * k + 1, 1), 1e-11 * mx);
      }
    }
  }
}

TEST(ControlIbvs, StepEqualsEigenPseudoInverse) {
  const StereoHead head;
  IbvsOptions o;
  o.gain = 0.8;
  o.max_rate = {1e9, 1e9};
  const IbvsController ctl(head, o);
  int compared = 0;
  for (int it = 0; it < 200; ++it) {
    const double q[2] = {uniform(-3, 3), uniform(-1.2, 1.2)};
    const double uvl[2] = {uniform(200, 440), uniform(150, 330)}, uvr[2] = {uniform(200, 440), uniform(150, 330)};
    const double dl[2] = {355.5, 239.5}, dr[2] = {283.5, 239.5}, depth[2] = {uniform(0.5, 2), uniform(0.5, 2)};
    for (int mask = 1; mask < 4; ++mask) {
      const IbvsResult r = ctl.step(q, mask & 1 ? uvl : nullptr, mask & 2 ? uvr : nullptr, dl, dr, depth, 1e-9);
      if (r.status != ControlStatus::tracking) continue;
      ++compared;
      Eigen::MatrixXd LJ(0, 2);
      Eigen::VectorXd e(0);
      for (int k = 0; k < 2; ++k) {
        if (!(mask >> k & 1)) continue;
        double m[4];
        ctl.feature_jacobian(q, k, k ? uvr : uvl, depth[k], m);
        LJ.conservativeResize(LJ.rows() + 2, 2);
        LJ.bottomRows(2) << m[0], m[1], m[2], m[3];
        e.conservativeResize(e.size() + 2);
        e.tail(2) << (k ? uvr : uvl)[0] - (k ? dr : dl)[0], (k ? uvr : uvl)[1] - (k ? dr : dl)[1];
      }
      const Eigen::Vector2d ref = -0.8 * cgakin::test::pinv(LJ) * e;
      EXPECT_LT((r.rates - ref).norm(), 1e-12 * ref.norm());
      EXPECT_EQ(r.cameras, mask == 3 ? 2 : 1);
    }
  }
  EXPECT_GT(compared, 500);
}

TEST(ControlIbvs, ConvergesOnPerfectMeasurements) {
  // Projections of a fixed point as the head moves by Euler steps: the stacked error falls
  // below 1 px within 300 steps of 0.02 s (gain 1) from 30 starts; the desired features are
  // the fixation point's pixels at the point's depth.
  const StereoHead head;
  IbvsOptions o;
  o.gain = 1.0;
  const IbvsController ctl(head, o);
  for (int it = 0; it < 30; ++it) {
    double q[2] = {uniform(-1, 1), uniform(-0.5, 0.5)};
    const Eigen::Vector3d x = head.fixation_point(q, uniform(0.8, 2)) +
                              Eigen::Vector3d(uniform(-.15, .15), uniform(-.15, .15), uniform(-.1, .1));
    double err = 1e9;
    int steps = 0;
    for (; steps < 300 && err > 1.0; ++steps) {
      const StereoRig rig = head.rig(q);
      double uvl[2], uvr[2];
      rig.left().project(x.data(), 1, uvl);
      rig.right().project(x.data(), 1, uvr);
      const Eigen::Vector3d xc = matx_mul(rig.left().R(), x) + rig.left().t();
      const double depth[2] = {xc[2], xc[2]};
      // desired: the point on the optical axis at this depth
      const Eigen::Vector3d f = head.fixation_point(q, xc[2]);
      double dl[2], dr[2];
      rig.left().project(f.data(), 1, dl);
      rig.right().project(f.data(), 1, dr);
      const IbvsResult r = ctl.step(q, uvl, uvr, dl, dr, depth, 0.02);
      err = r.error.norm();
      q[0] += 0.02 * r.rates[0];
      q[1] += 0.02 * r.rates[1];
    }
    EXPECT_LE(err, 1.0) << "start " << it << " after " << steps << " steps";
  }
}

TEST(ControlIbvs, NoTargetAndBadInput) {
  const IbvsController ctl{StereoHead()};
  const double q[2] = {0, 0}, d[2] = {320, 240}, depth[2] = {1, 1}, uv[2] = {300, 200};
  const IbvsResult r = ctl.step(q, nullptr, nullptr, d, d, depth, 0.01);
  EXPECT_EQ(r.status, ControlStatus::no_target);
  EXPECT_EQ(r.rates, Eigen::Vector2d::Zero());
  const double nan2[2] = {NAN, 1}, zero[2] = {0, 1};
  EXPECT_THROW((void)ctl.step(q, nan2, uv, d, d, depth, 0.01), std::invalid_argument);
  EXPECT_THROW((void)ctl.step(q, uv, uv, d, d, zero, 0.01), std::invalid_argument);
  EXPECT_THROW((void)ctl.step(q, uv, uv, d, d, depth, -1), std::invalid_argument);
}

}  // namespace
}  // namespace cgakin
