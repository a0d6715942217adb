// Consumer of the installed package: uses the algebra, kinematics (URDF through tinyxml2),
// ik and vision (OpenCV) layers and checks each result against closed-form geometry.
#include <cmath>
#include <cstdio>

#include "cgakin/algebra/constants.hpp"
#include "cgakin/ik/arm5.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "cgakin/kinematics/urdf.hpp"
#include "cgakin/vision/stereo_rig.hpp"
#include "cgakin/vision/triangulation.hpp"

int main() {
  using namespace cgakin;
  int failed = 0;
  // A rotor of a quarter turn about z maps e1 to e2.
  const Motor R = kin::rotor_axis_angle(Eigen::Vector3d(0, 0, 1), pi / 2);
  const Eigen::Vector3d y = apply_point(R, Eigen::Vector3d(1, 0, 0));
  failed += (y - Eigen::Vector3d(0, 1, 0)).norm() > 1e-12;
  // A planar 2-link URDF (links 1 m and 0.5 m along x) at q = (pi/2, 0): tip at (0, 1.5, 0).
  const char* urdf = R"(<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
    <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
      <limit lower="-3" upper="3"/></joint>
    <joint name="j2" type="revolute"><parent link="b"/><child link="c"/><origin xyz="1 0 0"/>
      <axis xyz="0 0 1"/><limit lower="-3" upper="3"/></joint></robot>)";
  const Chain chain = chain_from_urdf_string(urdf, "c");
  ChainData data(chain);
  const double q[2] = {pi / 2, 0};
  forward(chain, data, q, 2);
  failed += (motor_translation(data.tip) - Eigen::Vector3d(0, 1, 0)).norm() > 1e-12;
  // The 5-DOF arm touches a reachable point on every branch.
  const Arm5 arm;
  Arm5Result r;
  const Eigen::Vector3d pt(0.2, 0.3, 0.1);
  arm.ik_position(pt, r);
  for (int k = 0; k < r.count; ++k) {
    double pose[16];
    arm.fk(r.q[k].data(), pose);
    failed += std::hypot(pose[3] - pt[0], pose[7] - pt[1], pose[11] - pt[2]) > 1e-9;
  }
  failed += r.count == 0;
  // Two rays through (0, 0, 2) from cameras 0.1 m apart meet there.
  Eigen::Vector3d x;
  double gap;
  midpoint_of_rays(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.1, 0, 0),
                   Eigen::Vector3d(-0.1, 0, 2), x.data(), &gap);
  failed += (x - Eigen::Vector3d(0, 0, 2)).norm() > 1e-12;
  std::printf(failed ? "consumer: FAILED %d checks\n" : "consumer: ok\n", failed);
  return failed ? 1 : 0;
}
