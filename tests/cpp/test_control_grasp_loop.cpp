// The grasp loop on images (GraspLoop, section 10, Figs. 29-32) closed on the project's
// renderer: the scene of cgakin.sim.GraspSim (the head watching a dark box on a light
// floor and three bright marker balls carried by Arm5::fk), rendered at every step,
// the arm's joints following the loop's rates (clipped to 2 rad/s and the limits).
// Truths: the renderer's scene -- the box's true corners give the true grasping circle
// by a linear solve (the circumcentre of x1..x3, lifted halfway to x4 along the base
// normal), the arm's forward kinematics at the simulated joints gives the true gripper;
// the true marker centres and corners against what the loop triangulated.  Metres and
// millimetres.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "cgakin/control/grasp_loop.hpp"
#include "cgakin/control/stereo_head.hpp"
#include "cgakin/vision/renderer.hpp"
#include "test_support.hpp"
#include "test_oracles.hpp"

namespace {

using namespace cgakin;
using V = Eigen::Vector3d;
using cgakin::test::uniform;

constexpr int kMaxSteps = 30;              // the step bound of the loop (tests/python/test_grasp_rendered.py)
constexpr double kTrueDistance = 4e-3;     // m: the true centre error at convergence
constexpr double kTrueAngle = 0.04;        // rad: the true axis error at convergence
const std::array<double, 5> kStart{0.3, 0.6, 1.2, 0.0, 0.8};

Eigen::Matrix4d yaw_pose(const V& p, double yaw) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() << std::cos(yaw), 0, std::sin(yaw), 0, 1, 0, -std::sin(yaw), 0, std::cos(yaw);
  T.topRightCorner<3, 1>() = p;
  return T;
}

Eigen::Matrix4d fk(const Arm5& arm, const std::array<double, 5>& q) {
  double p[16];
  arm.fk(q.data(), p);
  return Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(p);
}

// The simulated world of cgakin.sim.GraspSim in units of s per metre.
struct World {
  double s = 1.0;
  StereoHead head;
  StereoRig rig;
  Arm5 arm;
  Eigen::Matrix4d head_from_arm, box;
  double half;
  std::array<V, 3> markers_in_tool;
  std::array<double, 5> q{};
  int frame = 0;

  explicit World(double scale)
      : s(scale),
        head(PanTilt(0.30 * scale, 0.05 * scale), 0.12 * scale, StereoHead::default_camera()),
        arm(0.125 * scale, 0.10 * scale, 0.20 * scale, 0.15 * scale, 0.08 * scale),
        head_from_arm(yaw_pose(V(-0.40, 0.0, 0.90) * scale, 0.0)),
        half(0.025 * scale),
        markers_in_tool{V(0.035, 0, -0.05) * scale, V(-0.035, 0, -0.05) * scale, V(0, 0.04, -0.05) * scale} {
    const double qh[2] = {-0.19, 0.37};
    rig = head.rig(qh);
    const V c = head_from_arm.topLeftCorner<3, 3>() * V(0.24 * s, half, -0.08 * s) + head_from_arm.topRightCorner<3, 1>();
    box = yaw_pose(V(c.x(), half, c.z()), 0.6);  // resting on the floor y = 0
  }
  // A coarse object model: the box moved by 3 mm, -2 mm and turned by 0.03 rad (not the truth).
  Eigen::Matrix4d prior() const { return box * yaw_pose(V(0.003, 0, -0.002) * s, 0.03); }

  GraspLoopModel model(GraspLoopOptions o = {}) const {
    GraspGains g;  // cgakin.sim.GraspLoop.DEFAULT_GAINS: 1.5 mm, 0.02 rad, steps capped at 4 cm
    g.tol_distance_rel = 0.0015 / 0.43, g.tol_angle = 0.02, g.max_translation_step_rel = 0.04 / 0.43;
    o.rho = 0.03 * s;
    return GraspLoopModel(GraspController(arm, g), head_from_arm, half, prior(), markers_in_tool, o);
  }

  std::array<V, 3> markers() const {
    const Eigen::Matrix4d G = head_from_arm * fk(arm, q);
    std::array<V, 3> m;
    for (int i = 0; i < 3; ++i) m[i] = G.topLeftCorner<3, 3>() * markers_in_tool[i] + G.topRightCorner<3, 1>();
    return m;
  }

  // The scene of cgakin.sim.GraspSim: the faint floor (contrast 12), the dark box, the markers.
  Scene scene(bool with_box = true, bool with_markers = true, bool with_floor = true) const {
    Scene sc;
    sc.background.enabled = with_floor;
    sc.background.origin = V(-2.0, 0.0, 0.2) * s;
    sc.background.axis_u = V(4.0, 0.0, 0.0) * s;
    sc.background.axis_v = V(0.0, 0.0, 3.0) * s;
    sc.background.contrast = 12.0;
    sc.background.base = 150.0;
    sc.background.seed = 3;
    if (with_box) sc.boxes.push_back(box_of(box, V::Constant(half), 30));
    if (with_markers)
      for (const V& m : markers()) {
        Ball ball;
        ball.center = m;
        ball.radius = 0.006 * s;
        ball.color = cv::Scalar(250, 250, 250);
        sc.balls.push_back(ball);
      }
    return sc;
  }
  static Box box_of(const Eigen::Matrix4d& T, const V& half_size, double grey) {
    Box b;
    b.center = T.topRightCorner<3, 1>();
    b.half_size = half_size;
    cv::Matx33d R;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) R(i, j) = T(i, j);
    b.rotation = R;
    b.color = cv::Scalar(grey, grey, grey);
    return b;
  }
  StereoFrame render(const Scene& sc, double noise_sigma) {
    RenderOptions o;
    o.blur_sigma = 0.5, o.noise_sigma = noise_sigma, o.seed = 2 * std::uint64_t(frame++);
    return StereoRenderer(rig).render(sc, o);
  }
  StereoFrame render(bool with_box = true, bool with_markers = true, bool with_floor = true) {
    return render(scene(with_box, with_markers, with_floor), with_floor ? 1.0 : 0.0);
  }

  // The arm follows the rates for dt, clipped to 2 rad/s and its limits (GraspSim.step).
  void move(const std::array<double, 5>& rates, double dt) {
    for (int i = 0; i < 5; ++i)
      q[i] = std::clamp(q[i] + std::clamp(rates[i], -2.0, 2.0) * dt, arm.lower()[i], arm.upper()[i]);
  }

  // The true grasping circle of the corners idx (arm frame) by a linear solve: centre and axis.
  std::pair<V, V> true_circle(const std::array<int, 4>& idx) const {
    const Eigen::Matrix4d A = head_from_arm.inverse();
    std::array<V, 4> x;
    for (int k = 0; k < 4; ++k) {
      const int i = idx[k];
      const V sg((i & 4) ? 1 : -1, (i & 2) ? 1 : -1, (i & 1) ? 1 : -1);
      const V w = box.topLeftCorner<3, 3>() * (half * sg) + box.topRightCorner<3, 1>();
      x[k] = A.topLeftCorner<3, 3>() * w + A.topRightCorner<3, 1>();
    }
    const V a = x[1] - x[0], b = x[2] - x[0], n = a.cross(b).normalized();
    Eigen::Matrix3d M;
    M.row(0) = a.transpose(), M.row(1) = b.transpose(), M.row(2) = n.transpose();
    const V cc = x[0] + V(cgakin::test::lu_solve(M, V(a.squaredNorm() / 2, b.squaredNorm() / 2, 0.0)));
    const double h = (x[3] - x[0]).dot(n);
    return {cc + 0.5 * h * n, -(h > 0 ? 1.0 : -1.0) * n};  // axis from the top towards the base
  }

  // True centre distance and axis angle of the gripper (fk at the simulated q) to the circle.
  std::pair<double, double> true_errors(const std::array<int, 4>& idx) const {
    const auto [c, n] = true_circle(idx);
    const Eigen::Matrix4d G = fk(arm, q);
    return {(G.topRightCorner<3, 1>() - c).norm(), std::acos(std::clamp(G.block<3, 1>(0, 2).dot(n), -1.0, 1.0))};
  }
};

// What the scene says of one step's corners: whether the gripper is clear of them (no
// predicted marker within clear_px of a prior corner's projection in either image, the loop's
// rule for a clean frame) and the largest distance of the corners triangulated from the
// pixels found by OpenCV (cv::triangulatePoints, the rig's projection matrices) to the true
// corners (infinity if a pixel was not found).
struct CornerTruth {
  bool clear = true;
  double error = std::numeric_limits<double>::infinity();
};

CornerTruth corner_truth(const World& w, const GraspLoop& loop, const GraspLoopStep& s) {
  CornerTruth t;
  const auto& idx = loop.data().corner_index;
  const std::array<V, 8> C = box_corners(w.box, w.half);
  const std::array<V, 3> m = w.markers();
  for (const Camera* cam : {&w.rig.left(), &w.rig.right()})
    for (int i = 0; i < 4; ++i) {
      double pc[2];
      cam->project(loop.model().prior_corners()[idx[i]].data(), 1, pc);
      for (const V& mk : m) {
        double pm[2];
        cam->project(mk.data(), 1, pm);
        if (std::hypot(pc[0] - pm[0], pc[1] - pm[1]) < loop.model().options().clear_px) t.clear = false;
      }
    }
  cv::Mat l(2, 4, CV_64F), r(2, 4, CV_64F), X;
  for (int i = 0; i < 4; ++i) {
    const auto &a = s.measurement.uv_corners[0][i], &b = s.measurement.uv_corners[1][i];
    if (!a.allFinite() || !b.allFinite()) return t;
    l.at<double>(0, i) = a[0], l.at<double>(1, i) = a[1], r.at<double>(0, i) = b[0], r.at<double>(1, i) = b[1];
  }
  cv::triangulatePoints(cv::Mat(w.rig.left().projection_matrix()), cv::Mat(w.rig.right().projection_matrix()), l, r, X);
  t.error = 0;
  for (int i = 0; i < 4; ++i) {
    const V p(X.at<double>(0, i) / X.at<double>(3, i), X.at<double>(1, i) / X.at<double>(3, i),
              X.at<double>(2, i) / X.at<double>(3, i));
    t.error = std::max(t.error, (p - C[idx[i]]).norm());
  }
  return t;
}

// Runs the loop as cgakin.sim.GraspLoop.run: until two consecutive converged steps, a lost or
// unreachable step, or kMaxSteps.  Returns the steps (and per step the true distance and what
// the scene says of the corners, if asked).
std::vector<GraspLoopStep> run(World& w, GraspLoop& loop, std::vector<double>* true_distance = nullptr,
                               std::vector<CornerTruth>* corners = nullptr) {
  std::vector<GraspLoopStep> steps;
  int ok = 0;
  for (int k = 0; k < kMaxSteps; ++k) {
    const StereoFrame f = w.render();
    steps.push_back(loop.step(w.rig, f.left, f.right, w.q));
    if (true_distance) true_distance->push_back(w.true_errors(loop.data().corner_index).first);
    if (corners) corners->push_back(corner_truth(w, loop, steps.back()));
    w.move(steps.back().rates, loop.model().options().dt);
    const GraspLoopStatus st = steps.back().status;
    if (st == GraspLoopStatus::lost || st == GraspLoopStatus::unreachable) break;
    ok = st == GraspLoopStatus::converged ? ok + 1 : 0;
    if (ok >= 2) break;
  }
  return steps;
}

// Converges from `starts` random starts within kMaxSteps; the checks of the corners reject no
// good frame: every frame with the gripper clear of the corners has them found, and triangulated
// (by OpenCV) within 3 mm of the truth; every rejected frame is one the gripper crowds.
void expect_converges(double scale, int starts) {
  int good = 0;
  for (int k = 0; k < starts; ++k) {
    World w(scale);
    for (int i = 0; i < 5; ++i) w.q[i] = kStart[i] + uniform(-0.25, 0.25);
    GraspLoop loop(w.model());
    std::vector<double> d;
    std::vector<CornerTruth> ct;
    const std::vector<GraspLoopStep> steps = run(w, loop, &d, &ct);
    ASSERT_EQ(steps.back().status, GraspLoopStatus::converged) << "start " << k << ": " << steps.size() << " steps, last "
                                                               << grasp_loop_status_name(steps.back().status);
    for (std::size_t j = 0; j < steps.size(); ++j) {
      const GraspLoopStep& s = steps[j];
      EXPECT_TRUE(s.status == GraspLoopStatus::moving || s.status == GraspLoopStatus::converged);
      if (ct[j].clear) {
        ++good;
        EXPECT_EQ(s.measurement.corners, GraspCornerVerdict::found)
            << "start " << k << " step " << j << ": a good frame rejected: " << grasp_corner_reason(s.measurement);
        EXPECT_LE(ct[j].error, 3e-3 * scale) << "start " << k << " step " << j;
      }
    }
    const auto [td, ta] = w.true_errors(loop.data().corner_index);
    EXPECT_LE(td, kTrueDistance * scale) << "start " << k;
    EXPECT_LE(ta, kTrueAngle) << "start " << k;
    // never diverges: the true distance never rises 5 mm above its start and ends below 5 % of it
    EXPECT_LE(*std::max_element(d.begin(), d.end()), d.front() + 5e-3 * scale);
    EXPECT_LE(td, 0.05 * d.front());
  }
  EXPECT_GE(good, 5 * starts);  // the check is not empty: most frames are clear of the gripper
}

TEST(ControlGraspLoop, ConvergesOnRenderedImagesFromRandomStarts) { expect_converges(1.0, 4); }

TEST(ControlGraspLoop, ConvergesInMillimetres) { expect_converges(1000.0, 1); }

// The first step's measurement against the scene: the markers' pixels against the projections
// of the true (fk-carried) ball centres, the triangulated corners and markers against the true
// points, and the corners chosen (x1..x3 on the base, x4 above x2).
TEST(ControlGraspLoop, MeasurementMatchesTheScene) {
  World w(1.0);
  w.q = kStart;
  w.q[3] += 0.5;  // the markers 30 px apart in both images (at kStart two are 9 px apart: windows overlap)
  GraspLoop loop(w.model());
  const StereoFrame f = w.render();
  const GraspLoopStep s = loop.step(w.rig, f.left, f.right, w.q);
  ASSERT_FALSE(s.measurement.missing.any()) << s.measurement.missing.bits;
  ASSERT_EQ(s.status, GraspLoopStatus::moving);
  const std::array<V, 3> m = w.markers();
  const Eigen::Matrix4d A = w.head_from_arm.inverse();
  for (int i = 0; i < 3; ++i) {
    for (int side = 0; side < 2; ++side) {
      double uv[2];
      (side ? w.rig.right() : w.rig.left()).project(m[i].data(), 1, uv);
      EXPECT_LT((s.measurement.uv_markers[side][i] - Eigen::Vector2d(uv[0], uv[1])).norm(), 0.5);  // a shaded ball
    }
    EXPECT_LT((s.measurement.markers[i] - (A.topLeftCorner<3, 3>() * m[i] + A.topRightCorner<3, 1>())).norm(), 1.5e-3);  // triangulated at ~0.9 m
  }
  const auto& idx = loop.data().corner_index;
  const std::array<V, 8> C = box_corners(w.box, w.half);
  EXPECT_NEAR(C[idx[0]].y(), 0.0, 1e-12);
  EXPECT_NEAR(C[idx[1]].y(), 0.0, 1e-12);
  EXPECT_NEAR(C[idx[2]].y(), 0.0, 1e-12);
  EXPECT_NEAR((C[idx[3]] - C[idx[1]] - V(0, 2 * w.half, 0)).norm(), 0.0, 1e-12);
  for (int i = 0; i < 4; ++i)
    EXPECT_LT((s.measurement.x[i] - (A.topLeftCorner<3, 3>() * C[idx[i]] + A.topRightCorner<3, 1>())).norm(), 3e-3) << i;  // silhouette corners: sub-pixel bias
  // the command: fk of the commanded joints is the controller's next gripper circle
  const Eigen::Matrix4d G = fk(w.arm, s.q_command);
  EXPECT_LT((G.topRightCorner<3, 1>() - s.control.next.center).norm(), 1e-9);
  for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(s.rates[i], (s.q_command[i] - s.q[i]) / 0.1);
}

TEST(ControlGraspLoop, HiddenMarkersAreLostAndHoldTheArm) {
  World w(1.0);
  w.q = kStart;
  GraspLoop loop(w.model());
  const StereoFrame f = w.render(true, false);  // the markers hidden
  const GraspLoopStep s = loop.step(w.rig, f.left, f.right, w.q);
  EXPECT_EQ(s.status, GraspLoopStatus::lost);
  EXPECT_FALSE(s.circles);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(s.measurement.missing.has(GraspFeature(4 + i), GraspView::left));
    EXPECT_TRUE(s.measurement.missing.has(GraspFeature(4 + i), GraspView::right));
  }
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(s.measurement.missing.has(GraspFeature(i)));  // the box is seen
  EXPECT_FALSE(s.measurement.markers_found());
  EXPECT_TRUE(std::isnan(s.measurement.gripper(0, 0)) && std::isnan(s.distance));
  EXPECT_EQ(s.q_command, w.q);
  EXPECT_EQ(s.rates, (std::array<double, 5>{}));
}

TEST(ControlGraspLoop, OneBlindCameraIsLostNamingThatImage) {
  World w(1.0);
  w.q = kStart;
  GraspLoop loop(w.model());
  StereoFrame f = w.render();
  f.right.setTo(150);  // an occluded right camera: no corner, no marker
  const GraspLoopStep s = loop.step(w.rig, f.left, f.right, w.q);
  EXPECT_EQ(s.status, GraspLoopStatus::lost);
  for (int i = 0; i < grasp_feature_count; ++i) {
    EXPECT_TRUE(s.measurement.missing.has(GraspFeature(i), GraspView::right)) << i;
    EXPECT_FALSE(s.measurement.missing.has(GraspFeature(i), GraspView::left)) << i;
  }
  EXPECT_FALSE(s.measurement.corners_found());
  EXPECT_EQ(loop.data().x_count, 0);  // nothing clean to hold
  EXPECT_EQ(s.rates, (std::array<double, 5>{}));
}

// After a clean step the object is held: frames without the box still give a step, on the mean
// of the clean measurements (here the one measurement), flagged object_held.
TEST(ControlGraspLoop, HeldObjectCarriesOverHiddenCorners) {
  World w(1.0);
  w.q = kStart;
  GraspLoop loop(w.model());
  const StereoFrame f1 = w.render();
  const GraspLoopStep s1 = loop.step(w.rig, f1.left, f1.right, w.q);
  ASSERT_EQ(s1.status, GraspLoopStatus::moving);
  EXPECT_FALSE(s1.object_held);
  EXPECT_EQ(loop.data().x_count, 1);
  w.move(s1.rates, 0.1);
  // the box hidden, on a flat noise-free floor: no corner at all in the windows (textured and
  // noisy floors: BoxAbsentOnTexturedFloorsIsLost)
  const StereoFrame f2 = w.render(false, true, false);
  const GraspLoopStep s2 = loop.step(w.rig, f2.left, f2.right, w.q);
  EXPECT_TRUE(s2.object_held);
  EXPECT_FALSE(s2.measurement.corners_found());
  ASSERT_TRUE(s2.status == GraspLoopStatus::moving || s2.status == GraspLoopStatus::converged);
  EXPECT_EQ(s2.z_t, s1.z_t);  // the held estimate is the first step's corners
  EXPECT_EQ(loop.data().x_count, 1);
  // without holding, the same frames are lost
  GraspLoopOptions o;
  o.hold_object = false;
  GraspLoop bare(w.model(o));
  EXPECT_EQ(bare.step(w.rig, f2.left, f2.right, w.q).status, GraspLoopStatus::lost);
}

// Options with the three checks of the corners off: the gated search as it was before them.
GraspLoopOptions unchecked() {
  GraspLoopOptions o;
  o.image.min_corner_strength = 0.0, o.image.max_ray_gap_px = 1e9, o.image.model_px = 1e9;
  return o;
}

// The state of the held object, to compare before and after a frame.
void expect_held_unchanged(const GraspLoopData& a, const GraspLoopData& b) {
  EXPECT_EQ(a.x_count, b.x_count);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(a.x_sum[i], b.x_sum[i]) << i;
}

// The box absent (or hidden) on textured, noisy floors: the corner detector's threshold is
// relative to the window's strongest corner, so the gated search without the checks takes
// texture or noise corners for the box's (checked here: the defect is real in these frames).
// With them the corners are lost, with a reason, and nothing is averaged into the held object.
TEST(ControlGraspLoop, BoxAbsentOnTexturedFloorsIsLost) {
  struct Floor { double contrast; int texture_size; double noise; };
  int fooled = 0;
  for (const Floor fl : {Floor{12.0, 512, 1.0}, Floor{12.0, 512, 4.0}, Floor{120.0, 512, 1.0}, Floor{120.0, 1024, 2.0}}) {
    SCOPED_TRACE("floor contrast " + std::to_string(fl.contrast) + ", texture " + std::to_string(fl.texture_size) +
                 ", noise " + std::to_string(fl.noise));
    World w(1.0);
    w.q = kStart;
    Scene sc = w.scene(false);
    sc.background.contrast = fl.contrast, sc.background.texture_size = fl.texture_size;
    const StereoFrame f = w.render(sc, fl.noise);
    GraspLoop bare(w.model(unchecked()));
    const GraspLoopStep b = bare.step(w.rig, f.left, f.right, w.q);
    fooled += b.measurement.corners == GraspCornerVerdict::found;
    // a fresh loop: lost, nothing held
    GraspLoop loop(w.model());
    const GraspLoopStep s = loop.step(w.rig, f.left, f.right, w.q);
    EXPECT_EQ(s.status, GraspLoopStatus::lost);
    EXPECT_NE(s.measurement.corners, GraspCornerVerdict::found);
    EXPECT_FALSE(s.measurement.corners_found());
    EXPECT_FALSE(grasp_corner_reason(s.measurement).empty());
    EXPECT_EQ(loop.data().x_count, 0);
    EXPECT_EQ(s.rates, (std::array<double, 5>{}));
    // the geometric checks alone (no minimum strength) reject them too
    GraspLoopOptions geo;
    geo.image.min_corner_strength = 0.0;
    GraspLoop g(w.model(geo));
    const GraspLoopStep sg = g.step(w.rig, f.left, f.right, w.q);
    EXPECT_TRUE(sg.measurement.corners == GraspCornerVerdict::rays_apart ||
                sg.measurement.corners == GraspCornerVerdict::off_model)
        << grasp_corner_reason(sg.measurement);
    EXPECT_EQ(sg.status, GraspLoopStatus::lost);
    // a loop holding one clean measurement: the held estimate is unchanged and used
    World w2(1.0);
    w2.q = kStart;
    GraspLoop held(w2.model());
    const StereoFrame f1 = w2.render();
    const GraspLoopStep s1 = held.step(w2.rig, f1.left, f1.right, w2.q);
    ASSERT_EQ(s1.measurement.corners, GraspCornerVerdict::found);
    const GraspLoopData before = held.data();
    const GraspLoopStep s2 = held.step(w.rig, f.left, f.right, w.q);
    EXPECT_NE(s2.measurement.corners, GraspCornerVerdict::found);
    expect_held_unchanged(before, held.data());
    EXPECT_TRUE(s2.object_held);
    EXPECT_EQ(s2.z_t, s1.z_t);
  }
  EXPECT_GE(fooled, 2);  // the unchecked search takes floor corners for the box's
}

// The box present but x1 hidden behind a distractor: a grey cube 3 cm nearer the cameras, turned
// 45 degrees about the view axis (a diamond), its top corner 2.5 px above x1's projection.  The
// detector takes the distractor's corner (a real 3D corner: its rays meet) for x1; the box
// model rejects it.
TEST(ControlGraspLoop, CornerHiddenByADistractorIsLost) {
  World w(1.0);
  w.q = kStart;
  GraspLoop probe(w.model());
  const StereoFrame f0 = w.render();
  const GraspLoopStep s0 = probe.step(w.rig, f0.left, f0.right, w.q);
  ASSERT_EQ(s0.measurement.corners, GraspCornerVerdict::found);
  const std::array<V, 8> C = box_corners(w.box, w.half);
  const V x1 = C[probe.data().corner_index[0]];
  const Camera& cam = w.rig.left();
  Eigen::Matrix3d Rc;  // rows: the camera's right, down, forward
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Rc(i, j) = cam.R()(i, j);
  const V right = Rc.row(0).transpose(), down = Rc.row(1).transpose(), fwd = Rc.row(2).transpose();
  const V mid = 0.5 * (w.rig.left().center() + w.rig.right().center());
  const double r = (x1 - mid).norm(), near = r - 0.03;
  const V D = mid + near / r * (x1 - mid) - 2.5 * near / cam.K()(0, 0) * down;  // the diamond's top corner
  const double h = 0.007;
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.block<3, 1>(0, 0) = (right + down) / std::sqrt(2.0);
  T.block<3, 1>(0, 1) = (down - right) / std::sqrt(2.0);
  T.block<3, 1>(0, 2) = fwd;
  T.topRightCorner<3, 1>() = D + h * std::sqrt(2.0) * down + h * fwd;
  Scene sc = w.scene();
  sc.boxes.push_back(World::box_of(T, V::Constant(h), 90));
  const StereoFrame f = w.render(sc, 1.0);
  GraspLoop bare(w.model(unchecked()));
  const GraspLoopStep b = bare.step(w.rig, f.left, f.right, w.q);
  ASSERT_EQ(b.measurement.corners, GraspCornerVerdict::found);  // unchecked, the distractor passes for x1
  const Eigen::Matrix4d A = w.head_from_arm.inverse();
  EXPECT_GT((b.measurement.x[0] - (A.topLeftCorner<3, 3>() * x1 + A.topRightCorner<3, 1>())).norm(), 0.02);
  GraspLoop loop(w.model());
  const GraspLoopStep s = loop.step(w.rig, f.left, f.right, w.q);
  EXPECT_NE(grasp_corner_reason(s.measurement).find("inconsistent with the box model"), std::string::npos);
  EXPECT_EQ(s.status, GraspLoopStatus::lost);
  EXPECT_EQ(s.measurement.corners, GraspCornerVerdict::off_model) << grasp_corner_reason(s.measurement);
  EXPECT_GT(s.measurement.model_residual, s.measurement.model_tolerance);
  EXPECT_EQ(loop.data().x_count, 0);
  // held: unchanged and used
  GraspLoop held(w.model());
  const GraspLoopStep s1 = held.step(w.rig, f0.left, f0.right, w.q);
  const GraspLoopData before = held.data();
  const GraspLoopStep s2 = held.step(w.rig, f.left, f.right, w.q);
  EXPECT_EQ(s2.measurement.corners, GraspCornerVerdict::off_model);
  expect_held_unchanged(before, held.data());
  EXPECT_TRUE(s2.object_held);
  EXPECT_EQ(s2.z_t, s1.z_t);
}

template <class F>
void expect_invalid(F f, const std::string& a, const std::string& b) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one naming '" << a << "'";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(a), std::string::npos) << msg;
    EXPECT_NE(msg.find(b), std::string::npos) << msg;
  }
}

TEST(ControlGraspLoop, BadInputIsRejectedNamingTheValue) {
  World w(1.0);
  w.q = kStart;
  GraspLoop loop(w.model());
  const StereoFrame f = w.render();
  cv::Mat colour, small, wide;
  cv::cvtColor(f.left, colour, cv::COLOR_GRAY2BGR);
  cv::resize(f.right, small, cv::Size(320, 240));
  f.left.convertTo(wide, CV_16U);
  expect_invalid([&] { (void)loop.step(w.rig, colour, f.right, w.q); }, "left", "CV_8UC1");
  expect_invalid([&] { (void)loop.step(w.rig, wide, f.right, w.q); }, "left", "CV_8UC1");
  expect_invalid([&] { (void)loop.step(w.rig, f.left, small, w.q); }, "right", "640 x 480");
  expect_invalid([&] { (void)loop.step(w.rig, f.left, cv::Mat(), w.q); }, "right", "empty");
  std::array<double, 5> qn = w.q;
  qn[2] = std::nan("");
  expect_invalid([&] { (void)loop.step(w.rig, f.left, f.right, qn); }, "q", "entry 2");
  EXPECT_FALSE(loop.data().corners_chosen);  // bad input changes no state
  const GraspController ctl(w.arm);
  Eigen::Matrix4d scaled = w.head_from_arm;
  scaled.topLeftCorner<3, 3>() *= 1.01;
  expect_invalid([&] { GraspLoopModel(ctl, scaled, w.half, w.prior(), w.markers_in_tool); }, "head_from_arm", "rigid");
  Eigen::Matrix4d bad_row = w.prior();
  bad_row(3, 0) = 0.5;
  expect_invalid([&] { GraspLoopModel(ctl, w.head_from_arm, w.half, bad_row, w.markers_in_tool); }, "box_prior", "rigid");
  Eigen::Matrix4d nan_pose = w.prior();
  nan_pose(0, 3) = std::nan("");
  expect_invalid([&] { GraspLoopModel(ctl, w.head_from_arm, w.half, nan_pose, w.markers_in_tool); }, "box_prior", "NaN");
  expect_invalid([&] { GraspLoopModel(ctl, w.head_from_arm, 0.0, w.prior(), w.markers_in_tool); }, "box_half", "> 0");
  const std::array<V, 3> line{V(0, 0, 0), V(0.01, 0, 0), V(0.02, 0, 0)};
  expect_invalid([&] { GraspLoopModel(ctl, w.head_from_arm, w.half, w.prior(), line); }, "markers_in_tool", "collinear");
  GraspLoopOptions o;
  o.rho = 0.0;
  expect_invalid([&] { GraspLoopModel(ctl, w.head_from_arm, w.half, w.prior(), w.markers_in_tool, o); }, "rho", "> 0");
  o = {};
  o.image.gate_px = -1.0;
  expect_invalid([&] { GraspLoopModel(ctl, w.head_from_arm, w.half, w.prior(), w.markers_in_tool, o); }, "gate_px", "> 0");
  o = {};
  o.image.min_corner_strength = -1.0;
  expect_invalid([&] { GraspLoopModel(ctl, w.head_from_arm, w.half, w.prior(), w.markers_in_tool, o); }, "min_corner_strength", ">= 0");
  o = {};
  o.image.max_ray_gap_px = 0.0;
  expect_invalid([&] { GraspLoopModel(ctl, w.head_from_arm, w.half, w.prior(), w.markers_in_tool, o); }, "max_ray_gap_px", "> 0");
  o = {};
  o.image.model_px = std::nan("");
  expect_invalid([&] { GraspLoopModel(ctl, w.head_from_arm, w.half, w.prior(), w.markers_in_tool, o); }, "model_px", "disparity");
  o = {};
  o.dt = std::nan("");
  expect_invalid([&] { GraspLoopModel(ctl, w.head_from_arm, w.half, w.prior(), w.markers_in_tool, o); }, "dt", "period");
}

// The corner strength against its closed form: on I = 100 + (x - a)^2 + (y - b)^2 the central
// differences are exactly gx = 2 (x - a), gy = 2 (y - b), so the mean structure tensor over the
// block x block pixels centred at (a, b) is 4 mean(d^2) I: 8/3 for block 3, 8 for block 5.  On
// a ramp (a straight edge's gradient everywhere the same) the smaller eigenvalue is 0.
TEST(ControlGraspLoop, CornerStrengthIsTheStructureTensorsSmallerEigenvalue) {
  cv::Mat bowl(40, 50, CV_8UC1), ramp(40, 50, CV_8UC1);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 50; ++x) {
      bowl.at<unsigned char>(y, x) = cv::saturate_cast<unsigned char>(100 + (x - 20) * (x - 20) + (y - 17) * (y - 17));
      ramp.at<unsigned char>(y, x) = cv::saturate_cast<unsigned char>(20 + 3 * x + 2 * y);
    }
  EXPECT_NEAR(corner_strength(bowl, 20.0, 17.0, 3), 8.0 / 3.0, 1e-12);
  EXPECT_NEAR(corner_strength(bowl, 20.3, 16.8, 5), 8.0, 1e-12);  // the nearest pixel's block
  EXPECT_NEAR(corner_strength(ramp, 25.0, 20.0, 3), 0.0, 1e-12);
  EXPECT_EQ(corner_strength(ramp, std::nan(""), 20.0, 3), 0.0);
  EXPECT_EQ(corner_strength(ramp, -50.0, 20.0, 3), 0.0);  // no pixel of the block inside
}

// The Kabsch fit against a known rigid motion (Rodrigues rotation, translation), metres and mm.
TEST(ControlGraspLoop, FitRigidRecoversAKnownPose) {
  for (double s : {1.0, 1000.0}) {
    const V k = V(uniform(), uniform(), uniform()).normalized();
    const double th = uniform(-3.0, 3.0);
    Eigen::Matrix3d K;
    K << 0, -k[2], k[1], k[2], 0, -k[0], -k[1], k[0], 0;
    const Eigen::Matrix3d R = Eigen::Matrix3d::Identity() + std::sin(th) * K + (1 - std::cos(th)) * K * K;
    const V t = V(uniform(), uniform(), uniform()) * s;
    std::array<V, 3> a{V(0.035, 0, -0.05) * s, V(-0.035, 0, -0.05) * s, V(0, 0.04, -0.05) * s}, b;
    for (int i = 0; i < 3; ++i) b[i] = R * a[i] + t;
    const Eigen::Matrix4d T = fit_rigid(a.data(), b.data(), 3);
    EXPECT_LT((T.topLeftCorner<3, 3>() - R).norm(), 1e-12);
    EXPECT_LT((T.topRightCorner<3, 1>() - t).norm(), 1e-12 * s);
  }
}

}  // namespace
