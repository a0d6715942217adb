// PBVS and the pose from points against ViSP 3.5.
//
// ViSP's classic PBVS (vpFeatureTranslation(cdMc) + vpFeatureThetaU(cdRc), EYEINHAND_CAMERA)
// is not cgakin's law: ViSP regulates e = (t, theta u) of cdMc with L = [R 0; 0 L_thetau], so
// its twist is v = -lambda (R^T t, theta u); cgakin drives the camera along the one screw of
// the error motor, V = -lambda xi with exp(xi) = E, whose linear part is V(theta u)^-1 t
// (the inverse of the SE(3) exponential's left Jacobian).  The two agree exactly in the
// angular part and to first order in the linear part (R^T - V^-1 = O(|theta| |t|)); the
// tests check that, and that two independent loops reach the same final (desired) pose.
//
// target_pose (SQPnP + LM on pixels) against vpPose (Lagrange + virtual visual servoing on
// normalized coordinates): with fx = fy and no distortion both minimise the same error, so
// on noisy pixels they give the same pose.
#include <gtest/gtest.h>

#include <random>

#include <visp3/core/vpPoint.h>
#include <visp3/robot/vpSimulatorCamera.h>
#include <visp3/vision/vpPose.h>
#include <visp3/visual_features/vpFeatureThetaU.h>
#include <visp3/visual_features/vpFeatureTranslation.h>
#include <visp3/vs/vpServo.h>

#include "cgakin/control/visual_servo.hpp"
#include "cgakin/vision/target_pose.hpp"
#include "visp/visp_support.hpp"

namespace {

using namespace cgakin;
using namespace visptest;

const vpHomogeneousMatrix kDesired(0, 0, 0.75, 0, 0, 0);
const vpHomogeneousMatrix kStart(0.15, -0.1, 1., vpMath::rad(10), vpMath::rad(-10), vpMath::rad(50));

struct VispPbvs {
  vpFeatureTranslation t{vpFeatureTranslation::cdMc};
  vpFeatureThetaU tu{vpFeatureThetaU::cdRc};
  vpServo task;
  explicit VispPbvs(double gain) {
    task.setServo(vpServo::EYEINHAND_CAMERA);
    task.setInteractionMatrixType(vpServo::CURRENT);
    task.setLambda(gain);
    task.addFeature(t);
    task.addFeature(tu);
  }
  vpColVector law(const vpHomogeneousMatrix& cMo, const vpHomogeneousMatrix& cdMo) {
    const vpHomogeneousMatrix cdMc = cdMo * cMo.inverse();
    t.buildFrom(cdMc);
    tu.buildFrom(cdMc);
    return task.computeControlLaw();
  }
};

TEST(VispServoPbvs, AngularPartEqualAndLinearPartToFirstOrder) {
  const double gain = 0.5, dt = 0.04;
  VispPbvs v(gain);
  VisualServoOptions o;
  o.gain = gain;
  const VisualServo servo = VisualServo::free_camera(o);
  VisualServoData data = servo.make_data(4);
  vpSimulatorCamera robot;
  robot.setSamplingTime(dt);
  robot.setMaxTranslationVelocity(1e6);
  robot.setMaxRotationVelocity(1e6);
  const vpHomogeneousMatrix wMo = robot.getPosition() * kStart;
  double worst_ratio_near_goal = 0;
  for (int k = 0; k < 300; ++k) {
    const vpHomogeneousMatrix cMo = robot.getPosition().inverse() * wMo;
    const vpColVector vv = v.law(cMo, kDesired);
    servo.pbvs(nullptr, 0, to_motor(cMo), to_motor(kDesired), nullptr, dt, data);
    const vpHomogeneousMatrix cdMc = kDesired * cMo.inverse();
    const double theta = vpThetaUVector(cdMc.getRotationMatrix()).getTheta();
    const double tnorm = cdMc.getTranslationVector().frobeniusNorm();
    for (unsigned i = 3; i < 6; ++i)
      ASSERT_NEAR(data.rates[i], vv[i], 1e-9) << "angular component " << i << " iteration " << k;
    double dv = 0, vn = 0;
    for (unsigned i = 0; i < 3; ++i) dv += std::pow(data.rates[i] - vv[i], 2), vn += vv[i] * vv[i];
    // |R^T - V^-1| <= |theta| for the angles here: the difference is second order
    ASSERT_LE(std::sqrt(dv), gain * theta * tnorm + 1e-12) << "iteration " << k;
    if (theta < 1e-3 && vn > 0) worst_ratio_near_goal = std::max(worst_ratio_near_goal, std::sqrt(dv / vn));
    robot.setVelocity(vpRobot::CAMERA_FRAME, vv);
  }
  // near the goal the laws are the same to first order
  EXPECT_LT(worst_ratio_near_goal, 1e-3);
}

TEST(VispServoPbvs, IndependentLoopsReachTheSameFinalPose) {
  const double gain = 1.0, dt = 0.04;
  VispPbvs v(gain);
  VisualServoOptions o;
  o.gain = gain;
  const VisualServo servo = VisualServo::free_camera(o);
  VisualServoData data = servo.make_data(4);
  vpSimulatorCamera robot;
  robot.setSamplingTime(dt);
  robot.setMaxTranslationVelocity(1e6);
  robot.setMaxRotationVelocity(1e6);
  const vpHomogeneousMatrix wMo = robot.getPosition() * kStart;
  Motor M = to_motor(kStart);
  for (int k = 0; k < 400; ++k) {
    robot.setVelocity(vpRobot::CAMERA_FRAME, v.law(robot.getPosition().inverse() * wMo, kDesired));
    servo.pbvs(nullptr, 0, M, to_motor(kDesired), nullptr, dt, data);
    M = normalized(twist_motor(data.rates.head<6>() * dt).reverse() * M);
  }
  // e^(-gain t) = e^-16 of the start's error
  EXPECT_LT(pose_diff(robot.getPosition().inverse() * wMo, kDesired), 1e-6);
  EXPECT_LT(pose_diff(to_vp(M), kDesired), 1e-6);
}

TEST(VispTargetPose, PnpEqualsVpPoseOnNoisyPixels) {
  const cv::Matx33d K(800, 0, 319.5, 0, 800, 239.5, 0, 0, 1);
  const Camera cam(K, {}, cv::Matx33d::eye(), Eigen::Vector3d::Zero());
  std::mt19937_64 g(9);
  std::normal_distribution<double> noise(0, 0.5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 20; ++k) {
    const vpHomogeneousMatrix cMo(0.1 * u(g), 0.1 * u(g), 0.8 + 0.2 * u(g), 0.4 * u(g), 0.4 * u(g), 3 * u(g));
    const auto sq = square(0.1);
    std::vector<double> obj, uv;
    vpPose pose;
    for (const auto& p : sq) {
      vpPoint P(p[0], p[1], p[2]);
      P.track(cMo);
      const double px = K(0, 0) * P.get_x() + K(0, 2) + noise(g), py = K(1, 1) * P.get_y() + K(1, 2) + noise(g);
      obj.insert(obj.end(), {p[0], p[1], p[2]});
      uv.insert(uv.end(), {px, py});
      P.set_x((px - K(0, 2)) / K(0, 0));
      P.set_y((py - K(1, 2)) / K(1, 1));
      pose.addPoint(P);
    }
    pose.setVvsEpsilon(1e-14);
    pose.setVvsIterMax(2000);
    vpHomogeneousMatrix cMo_visp;
    ASSERT_TRUE(pose.computePose(vpPose::LAGRANGE_VIRTUAL_VS, cMo_visp));
    const TargetPose r = target_pose(cam, obj.data(), uv.data(), 4);
    ASSERT_TRUE(r.ok());
    EXPECT_LT(pose_diff(to_vp(r.pose), cMo_visp), 1e-6) << "case " << k;
  }
}

}  // namespace
