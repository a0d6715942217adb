// arm5_base_pose / pan_tilt_base_pose: the nominal frame derived from the chain's first two axes.
// Truths: the nominal URDFs of test_support_urdf.hpp mounted by a random rigid transform T
// (the first joint's origin xyz / rpy, T = [Rz Ry Rx, xyz] built here with Eigen): the placement
// must be T Trans(0, h, 0) (the convention's one gauge choice, the origin at the foot of the
// common perpendicular of the first two axes; no rotational freedom is left), the re-expressed
// chain must fit with deviations ~0 and h = 0, and the chain's own forward kinematics mapped
// by the found pose must reproduce the generating arm's fk (the same joint angles), whose ik
// must then find q.  Metres and millimetres.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "cgakin/ik/fitted_arm.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/urdf.hpp"
#include "test_support_urdf.hpp"

namespace {

using namespace cgakin;
using Mat4 = Eigen::Matrix<double, 4, 4, Eigen::RowMajor>;

// A random mount: sets the first joint's origin, returns T (x_urdf = T x_nominal).
Mat4 mount(std::vector<test::UrdfJoint>& j, std::mt19937_64& g, double reach) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const double pi = 3.141592653589793;
  const double r = pi * U(g), p = 0.5 * pi * U(g), y = pi * U(g);
  Eigen::Vector3d t(U(g), U(g), U(g));
  t *= reach / std::sqrt(3.0);
  j[0].rpy = {r, p, y};
  j[0].xyz = {t[0], t[1], t[2]};
  Mat4 T = Mat4::Identity();
  T.block<3, 3>(0, 0) = (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX())).toRotationMatrix();
  T.block<3, 1>(0, 3) = t;
  return T;
}

Mat4 trans_y(double h) {
  Mat4 T = Mat4::Identity();
  T(1, 3) = h;
  return T;
}

void expect_pose_near(const Mat4& A, const Mat4& B, double size, double tol) {
  EXPECT_LE((A.block<3, 3>(0, 0) - B.block<3, 3>(0, 0)).cwiseAbs().maxCoeff(), tol);
  EXPECT_LE((A.block<3, 1>(0, 3) - B.block<3, 1>(0, 3)).cwiseAbs().maxCoeff(), tol * size);
}

TEST(IkFittedBase, ExactArmUnderRandomMountsIsPlacedAndFitsBack) {
  std::mt19937_64 g(21);
  for (double scale : {1.0, 1000.0}) {
    const double d0 = 0.125 * scale, h = 0.1 * scale, size = (0.125 + 0.2 + 0.15 + 0.08) * scale;
    const Arm5 arm(d0, h, 0.2 * scale, 0.15 * scale, 0.08 * scale);
    for (int i = 0; i < 20; ++i) {
      auto j = test::arm5_joints(0.125, 0.1, 0.2, 0.15, 0.08, scale);
      const Mat4 T = mount(j, g, 2 * size);
      const Chain chain = chain_from_urdf_string(test::urdf_text(j, "gripper"));
      Mat4 B;
      arm5_base_pose(chain, B.data());
      expect_pose_near(B, T * trans_y(h), size, 1e-12);
      const FittedArm5 fit(chain_in_nominal_frame(chain, B.data()));
      EXPECT_LE(fit.report().max_angle, 1e-12);
      EXPECT_LE(fit.report().max_offset, 1e-12 * size);
      EXPECT_LE(std::abs(fit.nominal().h()), 1e-12 * size);
      EXPECT_NEAR(fit.nominal().d0(), std::sqrt(d0 * d0 - h * h), 1e-12 * size);
      double q[5];
      for (int k = 0; k < 5; ++k) q[k] = 0.8 * std::uniform_real_distribution<double>(arm.lower()[k], arm.upper()[k])(g);
      Mat4 Z, N;
      tip_pose(chain, q, 5, Z.data());  // the URDF's own frame
      arm.fk(q, N.data());              // the generating arm in its frame: B^-1 Z = Trans(0, -h, 0) N
      const Mat4 target = B.inverse() * Z;
      expect_pose_near(target, trans_y(-h) * N, size, 1e-12);
      FittedArm5Result res;
      fit.ik_pose(target.data(), res);
      bool found = false;
      for (int k = 0; k < res.count; ++k)
        found = found || (res.status[k] == BranchStatus::converged && test::same_q(res.q[k].data(), q, 5, 1e-8));
      EXPECT_TRUE(found) << "mount " << i << " scale " << scale;
    }
  }
}

TEST(IkFittedBase, ExactHeadUnderRandomMountsIsPlaced) {
  std::mt19937_64 g(22);
  for (double scale : {1.0, 1000.0}) {
    const double h = 0.3 * scale, d2 = 0.05 * scale;
    for (int i = 0; i < 20; ++i) {
      auto j = test::pan_tilt_joints(0.3, 0.05, scale);
      const Mat4 T = mount(j, g, 2 * (h + d2));
      const Chain chain = chain_from_urdf_string(test::urdf_text(j, "camera"));
      Mat4 B;
      pan_tilt_base_pose(chain, B.data());
      expect_pose_near(B, T * trans_y(h), h + d2, 1e-12);
      const FittedPanTilt fit(chain_in_nominal_frame(chain, B.data()));
      EXPECT_LE(fit.report().max_angle, 1e-12);
      EXPECT_LE(fit.report().max_offset, 1e-12 * (h + d2));
      EXPECT_LE(std::abs(fit.nominal().h()), 1e-12 * (h + d2));
      EXPECT_NEAR(fit.nominal().d2(), d2, 1e-12 * (h + d2));
    }
  }
}

TEST(IkFittedBase, ChainsWithoutAPlacementAreRefused) {
  EXPECT_THROW(arm5_base_pose(PanTilt().chain(), Mat4().data()), std::invalid_argument);
  EXPECT_THROW(pan_tilt_base_pose(Arm5().chain(), Mat4().data()), std::invalid_argument);
  auto j = test::arm5_joints(0.125, 0.1, 0.2, 0.15, 0.08);
  j[1].axis = {0, 1, 0};  // the shoulder parallel to the base axis: no azimuth
  EXPECT_THROW(arm5_base_pose(chain_from_urdf_string(test::urdf_text(j, "gripper")), Mat4().data()),
               std::invalid_argument);
}

}  // namespace
