// cgakin's VisualServo (free camera) against ViSP 3.5's vpServo and vpSimulatorCamera on
// ViSP's own four-point IBVS task (tutorial-ibvs-4pts): the same start pose, desired pose,
// points, gain and interaction choice, 150 iterations of 40 ms.
//   (a) fed the same state: each iteration both laws see ViSP's camera pose; cgakin's twist
//       equals vpServo::computeControlLaw to 1e-9 in every component;
//   (b) two independent loops: cgakin integrates its own pose with its own motor
//       exponential (twist_motor), ViSP with vpExponentialMap inside vpSimulatorCamera;
//       the twists and the poses agree to 1e-9 at every iteration.
// The exponential map itself is checked against vpExponentialMap::direct / inverse.
#include <gtest/gtest.h>

#include <algorithm>

#include <random>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpPoint.h>
#include <visp3/robot/vpSimulatorCamera.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeaturePoint.h>
#include <visp3/vs/vpServo.h>

#include "cgakin/control/ibvs.hpp"
#include "cgakin/control/visual_servo.hpp"
#include "visp/visp_support.hpp"

namespace {

using namespace cgakin;
using namespace visptest;

constexpr int kIterations = 150;
constexpr double kDt = 0.04, kGain = 0.5, kTol = 1e-9;

vpServo::vpServoIteractionMatrixType visp_choice(InteractionChoice c) {
  switch (c) {
    case InteractionChoice::current: return vpServo::CURRENT;
    case InteractionChoice::desired: return vpServo::DESIRED;
    case InteractionChoice::mean: return vpServo::MEAN;
  }
  return vpServo::CURRENT;
}

// ViSP's side of the task: the points, the features, the servo.
struct VispTask {
  vpPoint point[4];
  vpFeaturePoint p[4], pd[4];
  vpServo task;
  VispTask(InteractionChoice c, const vpHomogeneousMatrix& cdMo, const vpHomogeneousMatrix& cMo) {
    const auto sq = square(0.1);
    for (int i = 0; i < 4; ++i) point[i].setWorldCoordinates(sq[i][0], sq[i][1], sq[i][2]);
    task.setServo(vpServo::EYEINHAND_CAMERA);
    task.setInteractionMatrixType(visp_choice(c));
    task.setLambda(kGain);
    for (int i = 0; i < 4; ++i) {
      point[i].track(cdMo);
      vpFeatureBuilder::create(pd[i], point[i]);
      point[i].track(cMo);
      vpFeatureBuilder::create(p[i], point[i]);
      task.addFeature(p[i], pd[i]);
    }
  }
  void update(const vpHomogeneousMatrix& cMo) {
    for (int i = 0; i < 4; ++i) {
      point[i].track(cMo);
      vpFeatureBuilder::create(p[i], point[i]);
    }
  }
};

// The normalized image points and depths of the square under the object -> camera motor M,
// by cgakin's own motor action.
void features(const Motor& M, double xy[8], double Z[4]) {
  const auto sq = square(0.1);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d x = apply_point(M, sq[std::size_t(i)]);
    xy[2 * i] = x[0] / x[2], xy[2 * i + 1] = x[1] / x[2], Z[i] = x[2];
  }
}

// The start and desired poses of ViSP's tutorial.
const vpHomogeneousMatrix kDesired(0, 0, 0.75, 0, 0, 0);
const vpHomogeneousMatrix kStart(0.15, -0.1, 1., vpMath::rad(10), vpMath::rad(-10), vpMath::rad(50));

void setup(vpSimulatorCamera& robot, const vpHomogeneousMatrix& wMc) {
  robot.setSamplingTime(kDt);
  // The law is compared, not ViSP's saturation (1 m/s, 90 deg/s by default): lifted.
  robot.setMaxTranslationVelocity(1e6);
  robot.setMaxRotationVelocity(1e6);
  robot.setPosition(wMc);
}

VisualServoOptions options(InteractionChoice c) {
  VisualServoOptions o;
  o.gain = kGain;
  o.interaction = c;
  return o;
}

class VispServoFreeCamera : public ::testing::TestWithParam<InteractionChoice> {};

TEST_P(VispServoFreeCamera, SameStateGivesTheSameTwistAtEveryIteration) {
  const InteractionChoice choice = GetParam();
  VispTask v(choice, kDesired, kStart);
  vpSimulatorCamera robot;
  setup(robot, vpHomogeneousMatrix());
  const vpHomogeneousMatrix wMo = robot.getPosition() * kStart;
  const VisualServo servo = VisualServo::free_camera(options(choice));
  VisualServoData data = servo.make_data(4);
  double xyd[8], Zd[4];
  features(to_motor(kDesired), xyd, Zd);
  double worst = 0, first_norm = 0, last_error = 0;
  for (int k = 0; k < kIterations; ++k) {
    const vpHomogeneousMatrix cMo = robot.getPosition().inverse() * wMo;
    v.update(cMo);
    const vpColVector vv = v.task.computeControlLaw();
    double xy[8], Z[4];
    features(to_motor(cMo), xy, Z);
    servo.ibvs(nullptr, 0, xy, Z, xyd, Zd, 4, nullptr, nullptr, kDt, data);
    ASSERT_EQ(data.rates.size(), 6);
    for (unsigned i = 0; i < 6; ++i) {
      const double d = std::abs(data.rates[i] - vv[i]);
      worst = std::max(worst, d);
      ASSERT_LT(d, kTol) << to_string(choice) << " iteration " << k << " component " << i << ": cgakin "
                         << data.rates[i] << ", ViSP " << vv[i];
    }
    // the error vectors agree too (s - s*, ViSP's order x1 y1 x2 y2 ...)
    const vpColVector e = v.task.getError();
    for (unsigned i = 0; i < 8; ++i) ASSERT_NEAR(data.error[i], e[i], 1e-12) << "iteration " << k;
    if (k == 0) first_norm = e.frobeniusNorm();
    last_error = e.frobeniusNorm();
    robot.setVelocity(vpRobot::CAMERA_FRAME, vv);
  }
  // The task did something: the error fell (e^(-lambda t) ~ 0.05 over 6 s for the exact law).
  EXPECT_LT(last_error, 0.2 * first_norm) << to_string(choice);
  RecordProperty("worst_twist_difference", sci(worst));
}

TEST_P(VispServoFreeCamera, IndependentLoopsGiveTheSameTwistsAndPoses) {
  const InteractionChoice choice = GetParam();
  VispTask v(choice, kDesired, kStart);
  vpSimulatorCamera robot;
  setup(robot, vpHomogeneousMatrix());
  const vpHomogeneousMatrix wMo = robot.getPosition() * kStart;
  const VisualServo servo = VisualServo::free_camera(options(choice));
  VisualServoData data = servo.make_data(4);
  double xyd[8], Zd[4];
  features(to_motor(kDesired), xyd, Zd);
  Motor M = to_motor(kStart);  // cgakin's own object -> camera pose
  double worst_pose = 0, worst_twist = 0;
  for (int k = 0; k < kIterations; ++k) {
    const vpHomogeneousMatrix cMo = robot.getPosition().inverse() * wMo;
    worst_pose = std::max(worst_pose, pose_diff(cMo, to_vp(M)));
    ASSERT_LT(pose_diff(cMo, to_vp(M)), kTol) << to_string(choice) << " pose at iteration " << k;
    v.update(cMo);
    const vpColVector vv = v.task.computeControlLaw();
    double xy[8], Z[4];
    features(M, xy, Z);
    servo.ibvs(nullptr, 0, xy, Z, xyd, Zd, 4, nullptr, nullptr, kDt, data);
    for (unsigned i = 0; i < 6; ++i) {
      worst_twist = std::max(worst_twist, std::abs(data.rates[i] - vv[i]));
      ASSERT_NEAR(data.rates[i], vv[i], kTol) << to_string(choice) << " iteration " << k << " component " << i;
    }
    robot.setVelocity(vpRobot::CAMERA_FRAME, vv);
    // The camera moves by D = exp(xi dt) in its own frame: x_old = D x_new, so the object ->
    // camera motor becomes D^-1 M (wMc <- wMc exp(v dt) on ViSP's side).
    const Motor D = twist_motor(data.rates.head<6>() * kDt);
    M = normalized(D.reverse() * M);
  }
  // both reach the desired pose together (the same residual pose)
  EXPECT_LT(pose_diff(robot.getPosition().inverse() * wMo, to_vp(M)), kTol);
  RecordProperty("worst_twist_difference", sci(worst_twist));
  RecordProperty("worst_pose_difference", sci(worst_pose));
}

INSTANTIATE_TEST_SUITE_P(Choices, VispServoFreeCamera,
                         ::testing::Values(InteractionChoice::current, InteractionChoice::desired,
                                           InteractionChoice::mean),
                         [](const ::testing::TestParamInfo<InteractionChoice>& i) { return std::string(to_string(i.param)); });

// A desired pose that moves (s* changes every iteration): cgakin's `desired` evaluates L at the
// desired features of each call, which is ViSP's DESIRED with
// setForceInteractionMatrixComputation(true); ViSP's default DESIRED keeps the L of its first
// iteration, and the two part as soon as s* moves.
TEST(VispServoFreeCamera, MovingDesiredFeaturesAreVispsForcedDesired) {
  vpHomogeneousMatrix cdMo = kDesired;
  VispTask forced(InteractionChoice::desired, cdMo, kStart), once(InteractionChoice::desired, cdMo, kStart);
  forced.task.setForceInteractionMatrixComputation(true);
  vpSimulatorCamera robot;
  setup(robot, vpHomogeneousMatrix());
  const vpHomogeneousMatrix wMo = robot.getPosition() * kStart;
  const VisualServo servo = VisualServo::free_camera(options(InteractionChoice::desired));
  VisualServoData data = servo.make_data(4);
  double parted = 0;
  for (int k = 0; k < kIterations; ++k) {
    // the desired pose turns about the optical axis and drifts sideways
    cdMo = vpHomogeneousMatrix(0.001, 0, 0, 0, 0, 0.004) * cdMo;
    for (VispTask* t : {&forced, &once})
      for (int i = 0; i < 4; ++i) {
        t->point[i].track(cdMo);
        vpFeatureBuilder::create(t->pd[i], t->point[i]);
      }
    const vpHomogeneousMatrix cMo = robot.getPosition().inverse() * wMo;
    forced.update(cMo);
    once.update(cMo);
    const vpColVector vf = forced.task.computeControlLaw(), vo = once.task.computeControlLaw();
    double xy[8], Z[4], xyd[8], Zd[4];
    features(to_motor(cMo), xy, Z);
    features(to_motor(cdMo), xyd, Zd);
    servo.ibvs(nullptr, 0, xy, Z, xyd, Zd, 4, nullptr, nullptr, kDt, data);
    for (unsigned i = 0; i < 6; ++i) {
      ASSERT_NEAR(data.rates[i], vf[i], kTol) << "iteration " << k << " component " << i;
      parted = std::max(parted, std::abs(data.rates[i] - vo[i]));
    }
    robot.setVelocity(vpRobot::CAMERA_FRAME, vf);
  }
  EXPECT_GT(parted, 1e-4);  // the default DESIRED is another law once s* moves
  RecordProperty("difference_to_default_desired", sci(parted));
}

TEST(VispServoExponential, TwistMotorIsVispsExponentialMap) {
  // twist_motor(xi) as a matrix equals vpExponentialMap::direct(xi, 1); motor_twist inverts it
  // as vpExponentialMap::inverse does (rotations below pi).
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 200; ++k) {
    const double scale = k % 2 ? 1.0 : 1000.0;  // metres and millimetres
    Eigen::Matrix<double, 6, 1> xi;
    xi << scale * u(g), scale * u(g), scale * u(g), 2 * u(g), 2 * u(g), 2 * u(g);
    vpColVector v(6);
    for (unsigned i = 0; i < 6; ++i) v[i] = xi[i];
    const vpHomogeneousMatrix E = vpExponentialMap::direct(v, 1.0);
    EXPECT_LT(pose_diff(E, to_vp(twist_motor(xi))), 1e-12 * scale) << "case " << k;
    const vpColVector back = vpExponentialMap::inverse(E, 1.0);
    const Eigen::Matrix<double, 6, 1> mine = motor_twist(to_motor(E));
    for (unsigned i = 0; i < 6; ++i) EXPECT_NEAR(mine[i], back[i], 1e-9 * (i < 3 ? scale : 1.0)) << "case " << k;
  }
}

TEST(VispServoFeatures, PointInteractionMatrixIsVpFeaturePoints) {
  std::mt19937_64 g(4);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 100; ++k) {
    const double x = 0.6 * u(g), y = 0.5 * u(g), Z = 0.2 + 2 * (1 + u(g));
    vpFeaturePoint p;
    p.buildFrom(x, y, Z);
    const vpMatrix Lv = p.interaction();
    double L[12];
    point_interaction_matrix(x, y, Z, L);
    for (unsigned r = 0; r < 2; ++r)
      for (unsigned c = 0; c < 6; ++c) EXPECT_NEAR(L[6 * r + c], Lv[r][c], 1e-15 * (1 + std::abs(Lv[r][c])));
  }
}

TEST(VispServoFeatures, InteractionRowsOfTheServoAreVpFeaturePoints) {
  // The servo's stacked L (current, desired, mean) against vpFeaturePoint::interaction()
  // at the same features, and J = L for a free camera.
  const auto sq = square(0.1);
  double xy[8], Z[4], xyd[8], Zd[4];
  features(to_motor(kStart), xy, Z);
  features(to_motor(kDesired), xyd, Zd);
  for (const InteractionChoice c : {InteractionChoice::current, InteractionChoice::desired, InteractionChoice::mean}) {
    const VisualServo servo = VisualServo::free_camera(options(c));
    VisualServoData data = servo.make_data(4);
    servo.ibvs(nullptr, 0, xy, Z, xyd, Zd, 4, nullptr, nullptr, kDt, data);
    ASSERT_EQ(data.interaction.rows(), 8);
    for (int i = 0; i < 4; ++i) {
      vpFeaturePoint p, pd;
      p.buildFrom(xy[2 * i], xy[2 * i + 1], Z[i]);
      pd.buildFrom(xyd[2 * i], xyd[2 * i + 1], Zd[i]);
      const vpMatrix Lc = p.interaction(), Ld = pd.interaction();
      for (unsigned r = 0; r < 2; ++r)
        for (unsigned col = 0; col < 6; ++col) {
          const double want = c == InteractionChoice::current   ? Lc[r][col]
                              : c == InteractionChoice::desired ? Ld[r][col]
                                                                : 0.5 * (Lc[r][col] + Ld[r][col]);
          EXPECT_NEAR(data.interaction(2 * i + int(r), int(col)), want, 1e-14) << to_string(c) << " point " << i;
          EXPECT_NEAR(data.jacobian(2 * i + int(r), int(col)), want, 1e-14) << to_string(c) << " point " << i;
        }
    }
  }
}

}  // namespace
