// cgakin's VisualServo on a chain against ViSP 3.5's vpServo in the joint space: a UR5 (its
// standard DH table; eJe written out with the classical cross products, not cgakin's
// motors) with the camera on the tool (EYEINHAND_L_cVe_eJe) and watched by a fixed camera
// (EYETOHAND_L_cVf_fVe_eJe), 150 iterations of 40 ms, fed the same state and as two
// independent loops (each integrates q += qdot dt and computes its own features).
#include <gtest/gtest.h>

#include <algorithm>

#include <visp3/core/vpPoint.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeaturePoint.h>
#include <visp3/vs/vpServo.h>

#include "cgakin/control/visual_servo.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "visp/visp_support.hpp"

namespace {

using namespace cgakin;
using namespace visptest;

constexpr int kIterations = 150;
constexpr double kDt = 0.04, kGain = 0.5, kTol = 1e-9;

// A generic, non-singular UR5 configuration to servo to, and the start: every joint off by
// a different amount.
const double kQd[6] = {0.3, -1.2, 1.5, -1.9, -1.5, 0.2};
void start(double q[6]) {
  const double dq[6] = {0.08, -0.06, 0.07, 0.1, -0.09, 0.12};
  for (int i = 0; i < 6; ++i) q[i] = kQd[i] + dq[i];
}

// The camera on the tool: 5 cm up and 8 cm forward, looking along the tool's z, turned a
// little (cMe: tool coordinates -> camera coordinates).
vpHomogeneousMatrix camera_in_tip() {
  return vpHomogeneousMatrix(0.0, 0.05, 0.08, vpMath::rad(5), vpMath::rad(-3), vpMath::rad(20)).inverse();
}

vpHomogeneousMatrix fMe(const double* q) { return to_vp(ur5_fk(q)); }

VisualServoOptions options(InteractionChoice c) {
  VisualServoOptions o;
  o.gain = kGain;
  o.interaction = c;
  return o;
}

vpServo::vpServoIteractionMatrixType visp_choice(InteractionChoice c) {
  return c == InteractionChoice::current ? vpServo::CURRENT
         : c == InteractionChoice::desired ? vpServo::DESIRED
                                           : vpServo::MEAN;
}

// Normalized coordinates and depths of points P (in the frame that cMp maps to the camera).
void project(const vpHomogeneousMatrix& cMp, const std::vector<Eigen::Vector3d>& P, double* xy, double* Z) {
  const Eigen::Matrix4d T = to_eigen(cMp);
  for (std::size_t i = 0; i < P.size(); ++i) {
    const Eigen::Vector3d x = T.topLeftCorner<3, 3>() * P[i] + T.topRightCorner<3, 1>();
    xy[2 * i] = x[0] / x[2], xy[2 * i + 1] = x[1] / x[2], Z[i] = x[2];
  }
}
void project(const Motor& M, const std::vector<Eigen::Vector3d>& P, double* xy, double* Z) {
  for (std::size_t i = 0; i < P.size(); ++i) {
    const Eigen::Vector3d x = apply_point(M, P[i]);
    xy[2 * i] = x[0] / x[2], xy[2 * i + 1] = x[1] / x[2], Z[i] = x[2];
  }
}

// ViSP's four point features tracking the points P of a frame p, seen through cMp.
struct VispPoints {
  vpPoint point[4];
  vpFeaturePoint p[4], pd[4];
  vpServo task;
  VispPoints(vpServo::vpServoType type, InteractionChoice c, const std::vector<Eigen::Vector3d>& P,
             const vpHomogeneousMatrix& cdMp, const vpHomogeneousMatrix& cMp) {
    task.setServo(type);
    task.setInteractionMatrixType(visp_choice(c));
    task.setLambda(kGain);
    for (int i = 0; i < 4; ++i) {
      point[i].setWorldCoordinates(P[std::size_t(i)][0], P[std::size_t(i)][1], P[std::size_t(i)][2]);
      point[i].track(cdMp);
      vpFeatureBuilder::create(pd[i], point[i]);
      point[i].track(cMp);
      vpFeatureBuilder::create(p[i], point[i]);
      task.addFeature(p[i], pd[i]);
    }
  }
  void update(const vpHomogeneousMatrix& cMp) {
    for (int i = 0; i < 4; ++i) {
      point[i].track(cMp);
      vpFeatureBuilder::create(p[i], point[i]);
    }
  }
};

// The target of the eye-in-hand task: a 0.2 m square 0.5 m in front of the camera at qd,
// tilted, in world coordinates.
std::vector<Eigen::Vector3d> world_target() {
  const vpHomogeneousMatrix wMc = fMe(kQd) * camera_in_tip().inverse();
  const vpHomogeneousMatrix cMt(0.02, -0.01, 0.5, vpMath::rad(8), vpMath::rad(-6), vpMath::rad(15));
  const Eigen::Matrix4d T = to_eigen(wMc * cMt);
  std::vector<Eigen::Vector3d> P;
  for (const auto& p : square(0.1)) P.push_back(T.topLeftCorner<3, 3>() * p + T.topRightCorner<3, 1>());
  return P;
}

TEST(VispServoArm, ChainAndCameraPoseAreTheDhTables) {
  // Preconditions of the joint-space comparisons: cgakin's chain from the DH table has the
  // written-out forward kinematics, and the servo's camera pose is cMe fMe^-1.
  const Chain chain = ur5_chain();
  const VisualServo servo = VisualServo::eye_in_hand(chain, to_motor(camera_in_tip()));
  double q[6];
  start(q);
  double T[16];
  tip_pose(chain, q, 6, T);
  EXPECT_LT((Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(T) - ur5_fk(q)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(pose_diff(to_vp(servo.camera_pose(q, 6)), camera_in_tip() * fMe(q).inverse()), 1e-12);
  // W (6 x dof) is ViSP's cVe eJe
  VisualServoData data = servo.make_data(4);
  servo.twist_jacobian(q, 6, data);
  const Eigen::MatrixXd want = to_eigen(vpMatrix(vpVelocityTwistMatrix(camera_in_tip())) * ur5_eJe(q));
  EXPECT_LT((data.twist_jacobian - want).cwiseAbs().maxCoeff(), 1e-12);
}

class VispServoEyeInHand : public ::testing::TestWithParam<InteractionChoice> {};

TEST_P(VispServoEyeInHand, JointRatesEqualVispsOverARun) {
  const InteractionChoice c = GetParam();
  const auto P = world_target();
  const vpHomogeneousMatrix cMe = camera_in_tip();
  double q[6], qc[6];  // ViSP's loop and cgakin's independent one
  start(q);
  start(qc);
  VispPoints v(vpServo::EYEINHAND_L_cVe_eJe, c, P, cMe * fMe(kQd).inverse(), cMe * fMe(q).inverse());
  v.task.set_cVe(vpVelocityTwistMatrix(cMe));
  const VisualServo servo = VisualServo::eye_in_hand(ur5_chain(), to_motor(cMe), options(c));
  VisualServoData same = servo.make_data(4), own = servo.make_data(4);
  double xyd[8], Zd[4];
  project(cMe * fMe(kQd).inverse(), P, xyd, Zd);
  double e0 = 0, e1 = 0, worst = 0;
  for (int k = 0; k < kIterations; ++k) {
    const vpHomogeneousMatrix cMw = cMe * fMe(q).inverse();
    v.update(cMw);
    v.task.set_eJe(ur5_eJe(q));
    const vpColVector qdot = v.task.computeControlLaw();
    // (a) the same state
    double xy[8], Z[4];
    project(cMw, P, xy, Z);
    servo.ibvs(q, 6, xy, Z, xyd, Zd, 4, nullptr, nullptr, kDt, same);
    // (b) cgakin's own loop: its camera pose at its own q
    double xyc[8], Zc[4];
    project(servo.camera_pose(qc, 6), P, xyc, Zc);
    servo.ibvs(qc, 6, xyc, Zc, xyd, Zd, 4, nullptr, nullptr, kDt, own);
    for (unsigned i = 0; i < 6; ++i) {
      worst = std::max({worst, std::abs(same.rates[i] - qdot[i]), std::abs(own.rates[i] - qdot[i])});
      ASSERT_NEAR(same.rates[i], qdot[i], kTol) << to_string(c) << " same state, iteration " << k << " joint " << i;
      ASSERT_NEAR(own.rates[i], qdot[i], kTol) << to_string(c) << " own loop, iteration " << k << " joint " << i;
      ASSERT_NEAR(qc[i], q[i], kTol) << to_string(c) << " own loop's q, iteration " << k << " joint " << i;
    }
    if (k == 0) e0 = v.task.getError().frobeniusNorm();
    e1 = v.task.getError().frobeniusNorm();
    for (unsigned i = 0; i < 6; ++i) q[i] += qdot[i] * kDt, qc[i] += own.rates[i] * kDt;
  }
  EXPECT_LT(e1, 0.2 * e0) << to_string(c);
  RecordProperty("worst_rate_difference", sci(worst));
}

INSTANTIATE_TEST_SUITE_P(Choices, VispServoEyeInHand,
                         ::testing::Values(InteractionChoice::current, InteractionChoice::desired,
                                           InteractionChoice::mean),
                         [](const ::testing::TestParamInfo<InteractionChoice>& i) { return std::string(to_string(i.param)); });

// A redundant arm: the 7R iiwa under the same 8-row point task has rank J = 6 < 7, so ViSP
// takes its other branch (qdot = -lambda WpW J^+ e with the projector on J's row space) and
// cgakin's pseudo-inverse must give the same least-norm rates.
TEST(VispServoEyeInHand, RedundantSevenJointArmEqualsVispsRates) {
  const std::vector<Dh>& arm = iiwa_dh();
  const double qd[7] = {0.2, 0.5, -0.3, -1.2, 0.4, 0.8, 0.1};
  double q[7], qc[7];
  for (int i = 0; i < 7; ++i) q[i] = qc[i] = qd[i] + 0.05 * (i % 3 - 1) + 0.03;
  const vpHomogeneousMatrix cMe = camera_in_tip();
  const vpHomogeneousMatrix wMc = to_vp(dh_fk(arm, qd)) * cMe.inverse();
  const Eigen::Matrix4d T = to_eigen(wMc * vpHomogeneousMatrix(0.0, 0.02, 0.45, vpMath::rad(-5), vpMath::rad(7), 0.3));
  std::vector<Eigen::Vector3d> P;
  for (const auto& p : square(0.1)) P.push_back(T.topLeftCorner<3, 3>() * p + T.topRightCorner<3, 1>());
  auto cMw = [&](const double* qq) { return cMe * to_vp(dh_fk(arm, qq)).inverse(); };
  VispPoints v(vpServo::EYEINHAND_L_cVe_eJe, InteractionChoice::current, P, cMw(qd), cMw(q));
  v.task.set_cVe(vpVelocityTwistMatrix(cMe));
  const VisualServo servo = VisualServo::eye_in_hand(dh_chain(arm), to_motor(cMe), options(InteractionChoice::current));
  VisualServoData own = servo.make_data(4);
  double xyd[8], Zd[4];
  project(cMw(qd), P, xyd, Zd);
  double worst = 0;
  int rank_deficient = 0;
  for (int k = 0; k < kIterations; ++k) {
    v.update(cMw(q));
    v.task.set_eJe(dh_eJe(arm, q));
    const vpColVector qdot = v.task.computeControlLaw();
    rank_deficient += v.task.getTaskRank() < 7;
    double xy[8], Z[4];
    project(servo.camera_pose(qc, 7), P, xy, Z);
    servo.ibvs(qc, 7, xy, Z, xyd, Zd, 4, nullptr, nullptr, kDt, own);
    ASSERT_EQ(own.rates.size(), 7);
    for (unsigned i = 0; i < 7; ++i) {
      worst = std::max(worst, std::abs(own.rates[i] - qdot[i]));
      ASSERT_NEAR(own.rates[i], qdot[i], kTol) << "iteration " << k << " joint " << i;
      ASSERT_NEAR(qc[i], q[i], kTol) << "iteration " << k << " joint " << i;
    }
    for (unsigned i = 0; i < 7; ++i) q[i] += qdot[i] * kDt, qc[i] += own.rates[i] * kDt;
  }
  EXPECT_EQ(rank_deficient, kIterations);  // ViSP's projector branch every time
  RecordProperty("worst_rate_difference", sci(worst));
}

// The fixed camera of the eye-to-hand task: 0.7 m from the tool at qd, looking at it (cMf).
vpHomogeneousMatrix fixed_camera() {
  const Eigen::Vector3d tool = ur5_fk(kQd).topRightCorner<3, 1>();
  const Eigen::Vector3d c = tool + Eigen::Vector3d(0.3, -0.5, 0.4).normalized() * 0.7;
  const Eigen::Vector3d z = (tool - c).normalized(), x = Eigen::Vector3d::UnitZ().cross(z).normalized(), y = z.cross(x);
  Eigen::Matrix4d wTc = Eigen::Matrix4d::Identity();
  wTc.block<3, 1>(0, 0) = x, wTc.block<3, 1>(0, 1) = y, wTc.block<3, 1>(0, 2) = z, wTc.block<3, 1>(0, 3) = c;
  return to_vp(wTc).inverse();
}

// Four dots on the tool: a 0.1 m square 5 cm beyond the flange, turned.
std::vector<Eigen::Vector3d> tool_target() {
  std::vector<Eigen::Vector3d> P;
  for (const auto& p : square(0.05)) P.push_back(Eigen::Vector3d(p[0] + 0.01, p[1] - 0.02, 0.05 + 0.3 * p[0]));
  return P;
}

class VispServoEyeToHand : public ::testing::TestWithParam<InteractionChoice> {};

TEST_P(VispServoEyeToHand, JointRatesEqualVispsOverARun) {
  const InteractionChoice c = GetParam();
  const auto P = tool_target();
  const vpHomogeneousMatrix cMf = fixed_camera();
  double q[6], qc[6];
  start(q);
  start(qc);
  VispPoints v(vpServo::EYETOHAND_L_cVf_fVe_eJe, c, P, cMf * fMe(kQd), cMf * fMe(q));
  v.task.set_cVf(vpVelocityTwistMatrix(cMf));
  const Chain chain = ur5_chain();
  const VisualServo servo = VisualServo::eye_to_hand(chain, to_motor(cMf), options(c));
  VisualServoData same = servo.make_data(4), own = servo.make_data(4);
  double xyd[8], Zd[4];
  project(cMf * fMe(kQd), P, xyd, Zd);
  double e0 = 0, e1 = 0, worst = 0;
  for (int k = 0; k < kIterations; ++k) {
    const vpHomogeneousMatrix cMe = cMf * fMe(q);
    v.update(cMe);
    v.task.set_fVe(vpVelocityTwistMatrix(fMe(q)));
    v.task.set_eJe(ur5_eJe(q));
    const vpColVector qdot = v.task.computeControlLaw();
    double xy[8], Z[4];
    project(cMe, P, xy, Z);
    servo.ibvs(q, 6, xy, Z, xyd, Zd, 4, nullptr, nullptr, kDt, same);
    // cgakin's own loop: the fixed camera's motor times its own tip motor
    double xyc[8], Zc[4];
    project(servo.camera_pose(qc, 6) * tip_motor(chain, qc, 6), P, xyc, Zc);
    servo.ibvs(qc, 6, xyc, Zc, xyd, Zd, 4, nullptr, nullptr, kDt, own);
    for (unsigned i = 0; i < 6; ++i) {
      worst = std::max({worst, std::abs(same.rates[i] - qdot[i]), std::abs(own.rates[i] - qdot[i])});
      ASSERT_NEAR(same.rates[i], qdot[i], kTol) << to_string(c) << " same state, iteration " << k << " joint " << i;
      ASSERT_NEAR(own.rates[i], qdot[i], kTol) << to_string(c) << " own loop, iteration " << k << " joint " << i;
      ASSERT_NEAR(qc[i], q[i], kTol) << to_string(c) << " own loop's q, iteration " << k << " joint " << i;
    }
    if (k == 0) e0 = v.task.getError().frobeniusNorm();
    e1 = v.task.getError().frobeniusNorm();
    for (unsigned i = 0; i < 6; ++i) q[i] += qdot[i] * kDt, qc[i] += own.rates[i] * kDt;
  }
  EXPECT_LT(e1, 0.2 * e0) << to_string(c);
  RecordProperty("worst_rate_difference", sci(worst));
}

INSTANTIATE_TEST_SUITE_P(Choices, VispServoEyeToHand,
                         ::testing::Values(InteractionChoice::current, InteractionChoice::desired,
                                           InteractionChoice::mean),
                         [](const ::testing::TestParamInfo<InteractionChoice>& i) { return std::string(to_string(i.param)); });

}  // namespace
