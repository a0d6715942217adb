// One closed-loop iteration (FixationLoop) on frames rendered from the head's rig:
// the triangulated target against the ball's true centre, the step against the
// controller's, the reset policy of section 9.5.
#include <gtest/gtest.h>

#include "cgakin/control/fixation_loop.hpp"
#include "cgakin/vision/renderer.hpp"

namespace cgakin {
namespace {

TEST(ControlLoop, TracksTriangulatesAndSteps) {
  const StereoHead head;
  const PanTiltController ctl(head);
  FixationLoopOptions o{5, 20.0, 200.0, true};
  o.acquisition.acquire = o.acquisition.search = false;  // the paper's loop: hold without a triangulated target
  FixationLoop loop(ctl, o);
  const double q[3] = {0.1, 0.05, 1.0};
  const StereoRenderer renderer(head.rig(q));
  Scene scene;
  scene.background.origin = {-2.0, -1.5, 3.0};
  scene.background.axis_u = {4.0, 0, 0};
  scene.background.axis_v = {0, 3.0, 0};
  const StereoFrame empty = renderer.render(scene);
  const double dt = 0.02;
  // While the background builds (no ball): no target, hold, no reset.
  for (int k = 0; k < 5; ++k) {
    const FixationStep s = loop.iterate(empty.left, empty.right, q, dt);
    EXPECT_FALSE(s.found);
    EXPECT_EQ(s.control.status, ControlStatus::no_target);
    EXPECT_EQ(s.control.rates, Eigen::Vector3d::Zero());
    EXPECT_FALSE(s.reset);
  }
  // The ball appears near the fixation point.
  const Eigen::Vector3d ball = head.fixation_point(q, 1.2) + Eigen::Vector3d(0.08, -0.05, 0.0);
  Ball b;
  b.center = {ball[0], ball[1], ball[2]};
  b.radius = 0.04;
  b.color = {255, 255, 255};
  scene.balls.push_back(b);
  const StereoFrame with = renderer.render(scene);
  const FixationStep s = loop.iterate(with.left, with.right, q, dt);
  ASSERT_TRUE(s.found);
  // The centroids against the ball centre's true pixels (the renderer's ground truth), and the
  // triangulated point against the ball: at 1.2 m with f = 600 px and b = 0.12 m one pixel of
  // disparity is 2 cm of depth.
  const std::size_t ib = with.truth.points.size() - 1;
  const double el = std::hypot(s.left.u - with.truth.uv_left[ib][0], s.left.v - with.truth.uv_left[ib][1]);
  const double er = std::hypot(s.right.u - with.truth.uv_right[ib][0], s.right.v - with.truth.uv_right[ib][1]);
  EXPECT_LT(el, 1.0);
  EXPECT_LT(er, 1.0);
  EXPECT_LT((s.target - ball).norm(), 0.02 * (el + er) + 0.005) << s.target.transpose() << " px " << el << " " << er;
  const ControlResult ref = ctl.step(q, &s.target, dt);
  EXPECT_EQ(s.control.rates, ref.rates);
  EXPECT_EQ(s.control.status, ref.status);
  EXPECT_NE(s.control.rates[0], 0.0);
  // The head moved: the next iteration resets the trackers (no background: no target).
  const FixationStep n = loop.iterate(with.left, with.right, q, dt);
  EXPECT_TRUE(n.reset);
  EXPECT_FALSE(n.found);
  EXPECT_EQ(n.control.status, ControlStatus::no_target);
  // Bad input: NaN state.
  const double bad[3] = {NAN, 0, 1};
  EXPECT_THROW((void)loop.iterate(with.left, with.right, bad, dt), std::invalid_argument);
}

}  // namespace
}  // namespace cgakin
