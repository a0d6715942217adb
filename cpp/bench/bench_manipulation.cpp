// Manipulation by circles (section 10) and the tasks of section 8.
//   build/<dir>/bench_manipulation --benchmark_min_time=0.2
// Targets (issue 11): the error motor from two circles <= 2 us; one grasp loop iteration
// on images without rendering (corners in two images, triangulate, motor, IK) >= 500 Hz.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "cgakin/control/error_motor.hpp"
#include "cgakin/control/grasp.hpp"
#include "cgakin/control/grasp_controller.hpp"
#include "cgakin/control/stereo_head.hpp"
#include "cgakin/control/tasks.hpp"
#include "cgakin/vision/features.hpp"
#include "cgakin/vision/renderer.hpp"
#include "cgakin/vision/triangulation.hpp"

namespace {

using namespace cgakin;
using V = Eigen::Vector3d;

std::vector<Multivector> random_circles(int n) {
  std::mt19937_64 g(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Multivector> out;
  for (int i = 0; i < n; ++i)
    out.push_back(oriented_circle(V(u(g), u(g), u(g)) * 0.3, V(u(g), u(g), u(g)), 0.02 + 0.05 * std::abs(u(g))));
  return out;
}

// Eqs 162-169 in closed form from two IPNS circles (the issue's <= 2 us target).
void BM_ErrorMotor_TwoCircles(benchmark::State& st) {
  const auto z = random_circles(1024);
  size_t i = 0;
  for (auto _ : st) {
    const ErrorMotor e = error_motor(z[i & 1023], z[(i + 1) & 1023]);
    ++i;
    benchmark::DoNotOptimize(e);
  }
}
BENCHMARK(BM_ErrorMotor_TwoCircles);

// The paper's blades of 162-169 with the generic algebra (for plots; not the hot path).
void BM_ErrorMotor_Construction(benchmark::State& st) {
  const auto z = random_circles(1024);
  size_t i = 0;
  for (auto _ : st) {
    const ErrorMotorConstruction k = error_motor_construction(z[i & 1023], z[(i + 1) & 1023]);
    ++i;
    benchmark::DoNotOptimize(k);
  }
}
BENCHMARK(BM_ErrorMotor_Construction);

void BM_GraspingCircle(benchmark::State& st) {
  const V x1(0.27, -0.05, 0.05), x2(0.24, -0.05, 0.08), x3(0.21, -0.05, 0.05), x4(0.25, 0.01, 0.05);
  for (auto _ : st) {
    const GraspingCircle g = grasping_circle(x1, x2, x3, x4);
    benchmark::DoNotOptimize(g);
  }
}
BENCHMARK(BM_GraspingCircle);

void BM_GripperCircle(benchmark::State& st) {
  const V p(0.25, 0.1, 0.02);
  for (auto _ : st) {
    const GripperCircle g = gripper_circle(p, p + V(0.03, 0, 0), p + V(0, 0, 0.03), 0.03);
    benchmark::DoNotOptimize(g);
  }
}
BENCHMARK(BM_GripperCircle);

// One geometric loop iteration: fk -> gripper circle -> error motor -> step (170-172) -> Arm5 IK.
void BM_GraspLoopIteration(benchmark::State& st) {
  const Arm5 arm;
  const GraspController ctl(arm);
  const GraspingCircle g = grasping_circle(V(0.27, -0.05, 0.05), V(0.24, -0.05, 0.08), V(0.21, -0.05, 0.05),
                                           V(0.25, 0.01, 0.05));
  const std::array<double, 5> q{0.3, 0.2, 0.9, 0.1, 0.6};
  for (auto _ : st) {
    const GripperCircle zh = ctl.gripper_circle_at(q, 0.03);
    const GraspStep s = ctl.step(zh.z_h, g.z_t, q);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_GraspLoopIteration);

// The weld task of section 8.2 with 21 waypoints (planes, meet, guide lines, IK per waypoint).
void BM_WeldPath21(benchmark::State& st) {
  const Arm5 arm;
  const std::array<V, 3> table{V(0, 0, 0), V(1, 0, 0), V(0, 0, 1)};
  const std::array<V, 3> wall{V(0.25, 0, 0), V(0.25, 1, 0), V(0.25, 0, 1)};
  WeldOptions o;
  o.gamma = 0.03;
  o.from = V(0.25, 0, -0.12);
  o.to = V(0.25, 0, 0.12);
  o.steps = 20;
  for (auto _ : st) {
    const WeldTask w = weld_path(arm, table, wall, o, {0.0, 0.3, 1.0, 0.0, 0.8});
    benchmark::DoNotOptimize(w);
  }
}
BENCHMARK(BM_WeldPath21);

// ---- one grasp loop iteration on a rendered stereo pair (python/cgakin/sim/grasp_loop.py) ----
// The scene of cgakin.sim.GraspSim: the head at (pan, tilt) = (-0.19, 0.37) watching a dark
// box (half size 25 mm, turned 0.6 rad) and the gripper's three marker balls, 640 x 480,
// rendered ONCE; each iteration does what the loop does with a frame: Shi-Tomasi corners in
// both images (in the window 20 px about the prior corners' projections), the detected
// corner nearest each prior corner's projection, the markers'
// windowed centroids about their predicted pixels, triangulation of the 7 points, the
// gripper pose by Kabsch, the grasping and gripper circles, the error motor, the control
// step and Arm5's IK.
struct GraspImages {
  StereoRig rig;
  cv::Mat left, right;
  Eigen::Matrix4d head_from_arm = Eigen::Matrix4d::Identity();
  std::array<V, 4> corners;   // x1, x2, x3 (base), x4 (top above x2), head frame (the prior)
  std::array<V, 3> markers_tool{V(0.035, 0, -0.05), V(-0.035, 0, -0.05), V(0, 0.04, -0.05)};
  std::array<double, 5> q{0.3, 0.6, 1.2, 0.0, 0.8};
  Arm5 arm;
};

Eigen::Matrix4d arm_fk(const Arm5& arm, const std::array<double, 5>& q) {
  double p[16];
  arm.fk(q.data(), p);
  return Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(p);
}

GraspImages make_grasp_images() {
  GraspImages g;
  const StereoHead head;
  const double qh[2] = {-0.19, 0.37};
  g.rig = head.rig(qh);
  g.head_from_arm.block<3, 1>(0, 3) = V(-0.40, 0.0, 0.90);
  const double a = 0.025, yaw = 0.6;
  cv::Matx33d R(std::cos(yaw), 0, std::sin(yaw), 0, 1, 0, -std::sin(yaw), 0, std::cos(yaw));
  const V c(-0.16, a, 0.82);
  auto corner = [&](double sx, double sy, double sz) {
    const cv::Vec3d l = R * cv::Vec3d(sx * a, sy * a, sz * a);
    return V(c.x() + l[0], c.y() + l[1], c.z() + l[2]);
  };
  // x1: the base corner nearest the left camera; x2, x3 its base neighbours; x4 above x2
  const V eye = g.rig.left().center();
  double best = 1e9, bx = 0, bz = 0;
  for (double sx : {-1.0, 1.0})
    for (double sz : {-1.0, 1.0})
      if ((corner(sx, -1, sz) - eye).norm() < best) best = (corner(sx, -1, sz) - eye).norm(), bx = sx, bz = sz;
  g.corners = {corner(bx, -1, bz), corner(-bx, -1, bz), corner(bx, -1, -bz), corner(-bx, 1, bz)};
  Scene s;
  s.background.origin = V(-2.0, 0.0, 0.2);
  s.background.axis_u = V(4.0, 0.0, 0.0);
  s.background.axis_v = V(0.0, 0.0, 3.0);
  s.background.contrast = 12.0;
  s.background.base = 150.0;
  s.background.seed = 3;
  Box b;
  b.center = c;
  b.half_size = V(a, a, a);
  b.rotation = R;
  b.color = cv::Scalar(30, 30, 30);
  s.boxes.push_back(b);
  const Eigen::Matrix4d G = g.head_from_arm * arm_fk(g.arm, g.q);
  for (const V& m : g.markers_tool) {
    Ball ball;
    ball.center = G.block<3, 3>(0, 0) * m + G.block<3, 1>(0, 3);
    ball.radius = 0.006;
    ball.color = cv::Scalar(250, 250, 250);
    s.balls.push_back(ball);
  }
  RenderOptions o;
  o.blur_sigma = 0.5;
  o.noise_sigma = 1.0;
  const StereoFrame f = StereoRenderer(g.rig).render(s, o);
  g.left = f.left;
  g.right = f.right;
  return g;
}

// The bounding box of k predicted pixels grown by margin px, inside the image (as
// cgakin.sim.grasp_loop.measure: the corners are searched near the prior only).
cv::Rect corner_window(const double* pred, int k, double margin, cv::Size size) {
  double u0 = 1e18, v0 = 1e18, u1 = -1e18, v1 = -1e18;
  for (int i = 0; i < k; ++i) {
    u0 = std::min(u0, pred[2 * i]), u1 = std::max(u1, pred[2 * i]);
    v0 = std::min(v0, pred[2 * i + 1]), v1 = std::max(v1, pred[2 * i + 1]);
  }
  const cv::Rect r(cv::Point(int(u0 - margin), int(v0 - margin)), cv::Point(int(u1 + margin) + 1, int(v1 + margin) + 1));
  return r & cv::Rect(cv::Point(0, 0), size);
}

// The detected corner nearest each predicted pixel (no gate: the bench scene has them all).
void nearest_corners(const std::vector<cv::Point2d>& det, const double* pred, int k, double* uv) {
  for (int i = 0; i < k; ++i) {
    double best = 1e18;
    for (const cv::Point2d& p : det) {
      const double d = (p.x - pred[2 * i]) * (p.x - pred[2 * i]) + (p.y - pred[2 * i + 1]) * (p.y - pred[2 * i + 1]);
      if (d < best) best = d, uv[2 * i] = p.x, uv[2 * i + 1] = p.y;
    }
  }
}

// Intensity-weighted centroid of the pixels above `level` in a (2w+1)^2 window.
void marker_centroid(const cv::Mat& img, double u, double v, int w, double level, double* uv) {
  double su = 0, sv = 0, sw = 0;
  for (int y = std::max(0, int(v) - w); y <= std::min(img.rows - 1, int(v) + w); ++y) {
    const unsigned char* row = img.ptr<unsigned char>(y);
    for (int x = std::max(0, int(u) - w); x <= std::min(img.cols - 1, int(u) + w); ++x) {
      const double wt = row[x] - level;
      if (wt > 0) su += wt * x, sv += wt * y, sw += wt;
    }
  }
  uv[0] = su / sw;
  uv[1] = sv / sw;
}

void BM_GraspLoopIteration_Images640(benchmark::State& st) {
  const GraspImages g = make_grasp_images();
  const GraspController ctl(g.arm);
  const Eigen::Matrix4d arm_from_head = g.head_from_arm.inverse();
  CornerOptions co;
  co.max_corners = 300;
  co.min_distance = 3.0;
  double prior[8], pred_m[6], uvl[14], uvr[14], xyz[21], gap[7];
  TriangulationStatus status[7];
  double fails = 0;
  for (auto _ : st) {
    for (int side = 0; side < 2; ++side) {  // corners in the window about the prior's projections
      const Camera& cam = side == 0 ? g.rig.left() : g.rig.right();
      for (int i = 0; i < 4; ++i) cam.project(g.corners[i].data(), 1, prior + 2 * i);  // V is not packed
      const cv::Mat& img = side == 0 ? g.left : g.right;
      const cv::Rect roi = corner_window(prior, 4, 20.0, img.size());
      std::vector<cv::Point2d> det = detect_corners(img(roi), co);
      for (cv::Point2d& p : det) p += cv::Point2d(roi.x, roi.y);
      nearest_corners(det, prior, 4, side == 0 ? uvl : uvr);
    }
    const Eigen::Matrix4d G = g.head_from_arm * arm_fk(g.arm, g.q);  // the encoders' prediction
    for (int side = 0; side < 2; ++side) {
      const Camera& cam = side == 0 ? g.rig.left() : g.rig.right();
      double* out = side == 0 ? uvl : uvr;
      for (int i = 0; i < 3; ++i) {
        const V m = G.block<3, 3>(0, 0) * g.markers_tool[i] + G.block<3, 1>(0, 3);
        cam.project(m.data(), 1, pred_m + 2 * i);
        marker_centroid(side == 0 ? g.left : g.right, pred_m[2 * i], pred_m[2 * i + 1], 5, 200.0, out + 8 + 2 * i);
      }
    }
    triangulate(g.rig, uvl, uvr, 7, xyz, gap, status);
    std::array<V, 7> X;
    for (int i = 0; i < 7; ++i)
      X[i] = arm_from_head.block<3, 3>(0, 0) * V(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]) + arm_from_head.block<3, 1>(0, 3);
    // gripper pose from the markers (Kabsch)
    V ca = V::Zero(), cb = V::Zero();
    for (int i = 0; i < 3; ++i) ca += g.markers_tool[i] / 3.0, cb += X[4 + i] / 3.0;
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    for (int i = 0; i < 3; ++i) H += (g.markers_tool[i] - ca) * (X[4 + i] - cb).transpose();
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
    const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
    const V p = cb - R * ca;
    const GraspingCircle gc = grasping_circle(X[0], X[1], X[2], X[3]);
    const GripperCircle gh = gripper_circle(p, p + 0.03 * R.col(0), p + 0.03 * R.col(1), 0.03);
    const GraspStep s = ctl.step(gh.z_h, gc.z_t, g.q);
    fails += s.status == GraspStatus::unreachable ? 1.0 : 0.0;
    benchmark::DoNotOptimize(s);
  }
  st.counters["unreachable"] = fails;
  st.counters["Hz"] = benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_GraspLoopIteration_Images640)->Unit(benchmark::kMicrosecond);

}  // namespace
