// Visual servoing: cgakin's VisualServo step against ViSP 3.5's vpServo::computeControlLaw on
// the same four points in the same process (free camera; eye-in-hand UR5), and one whole
// servo iteration on two 640x480 images, features included.
//   build/<dir>/bench_visual_servo --benchmark_min_time=0.2
// The ratio is the ViSP time over cgakin's (docs/benchmarks.md).  Without ViSP
// (CGAKIN_BENCH_VISP undefined) only cgakin's benchmarks are built.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "cgakin/control/grasp_measurement.hpp"
#include "cgakin/control/visual_servo.hpp"
#include "cgakin/geometry/versors.hpp"
#include "cgakin/kinematics/dh.hpp"
#include "cgakin/vision/renderer.hpp"
#include "cgakin/vision/target_pose.hpp"
#include "cgakin/vision/triangulation.hpp"

#ifdef CGAKIN_BENCH_VISP
#include <visp3/core/vpVelocityTwistMatrix.h>
#include <visp3/visual_features/vpFeaturePoint.h>
#include <visp3/vs/vpServo.h>
#endif

namespace {

using namespace cgakin;

// ViSP's tutorial-ibvs-4pts task: a 0.2 m square, the camera at (0.15, -0.1, 1) turned by
// (10, -10, 50) degrees, desired 0.75 m straight in front.
struct Features {
  double xy[8], Z[4], xyd[8], Zd[4];
};
const Features& features() {
  static const Features f = [] {
    Features r{};
    const double s[4][2] = {{-0.1, -0.1}, {0.1, -0.1}, {0.1, 0.1}, {-0.1, 0.1}};
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(50 * M_PI / 180, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(-10 * M_PI / 180, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(10 * M_PI / 180, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d x = R * Eigen::Vector3d(s[i][0], s[i][1], 0) + Eigen::Vector3d(0.15, -0.1, 1.0);
      r.xy[2 * i] = x[0] / x[2], r.xy[2 * i + 1] = x[1] / x[2], r.Z[i] = x[2];
      r.xyd[2 * i] = s[i][0] / 0.75, r.xyd[2 * i + 1] = s[i][1] / 0.75, r.Zd[i] = 0.75;
    }
    return r;
  }();
  return f;
}

Chain ur5() {
  const double a[6] = {0, -0.425, -0.39225, 0, 0, 0}, d[6] = {0.089159, 0, 0, 0.10915, 0.09465, 0.0823};
  const double alpha[6] = {M_PI / 2, 0, 0, M_PI / 2, -M_PI / 2, 0};
  std::vector<DHRow> rows(6);
  for (int i = 0; i < 6; ++i) rows[i].a = a[i], rows[i].alpha = alpha[i], rows[i].d = d[i];
  return chain_from_dh(rows);
}
const double kQ[6] = {0.38, -1.26, 1.57, -1.8, -1.59, 0.32};
const Motor kCameraInTip = translator(Eigen::Vector3d(0.0, -0.05, -0.08));

void run_ibvs(benchmark::State& st, const VisualServo& servo, const double* q, std::size_t nq) {
  const Features& f = features();
  VisualServoData data = servo.make_data(4);
  for (auto _ : st) {
    servo.ibvs(q, nq, f.xy, f.Z, f.xyd, f.Zd, 4, nullptr, nullptr, 0.04, data);
    benchmark::DoNotOptimize(data.rates.data());
    benchmark::ClobberMemory();
  }
}

// cgakin: the IBVS step of a free camera on 4 points (L, pinv by SVD, the law, limits).
void BM_Servo_Ibvs4_FreeCamera_cgakin(benchmark::State& st) { run_ibvs(st, VisualServo::free_camera(), nullptr, 0); }
BENCHMARK(BM_Servo_Ibvs4_FreeCamera_cgakin);

// cgakin: the same on the UR5 with the camera on its tool (forward kinematics, W, J = L W).
void BM_Servo_Ibvs4_EyeInHandUr5_cgakin(benchmark::State& st) {
  VisualServoOptions o;
  o.joint_limits = false;
  run_ibvs(st, VisualServo::eye_in_hand(ur5(), kCameraInTip, o), kQ, 6);
}
BENCHMARK(BM_Servo_Ibvs4_EyeInHandUr5_cgakin);

#ifdef CGAKIN_BENCH_VISP
// ViSP: the four features rebuilt from (x, y, Z) (what cgakin is given), then computeControlLaw.
struct VispTask {
  vpFeaturePoint p[4], pd[4];
  vpServo task;
  explicit VispTask(vpServo::vpServoType type) {
    const Features& f = features();
    task.setServo(type);
    task.setInteractionMatrixType(vpServo::CURRENT);
    task.setLambda(0.5);
    for (int i = 0; i < 4; ++i) {
      p[i].buildFrom(f.xy[2 * i], f.xy[2 * i + 1], f.Z[i]);
      pd[i].buildFrom(f.xyd[2 * i], f.xyd[2 * i + 1], f.Zd[i]);
      task.addFeature(p[i], pd[i]);
    }
  }
  void run(benchmark::State& st, const vpMatrix* eJe) {
    const Features& f = features();
    for (auto _ : st) {
      for (int i = 0; i < 4; ++i) p[i].buildFrom(f.xy[2 * i], f.xy[2 * i + 1], f.Z[i]);
      if (eJe) task.set_eJe(*eJe);
      vpColVector v = task.computeControlLaw();
      benchmark::DoNotOptimize(v.data);
    }
  }
};

void BM_Servo_Ibvs4_FreeCamera_visp(benchmark::State& st) { VispTask(vpServo::EYEINHAND_CAMERA).run(st, nullptr); }
BENCHMARK(BM_Servo_Ibvs4_FreeCamera_visp);

// ViSP with the UR5's eJe given (computed once outside the loop: ViSP has no model of a chain
// loaded by the user, so its time excludes the forward kinematics and the Jacobian that
// cgakin's includes).
void BM_Servo_Ibvs4_EyeInHandUr5_visp(benchmark::State& st) {
  VispTask t(vpServo::EYEINHAND_L_cVe_eJe);
  // eJe from cgakin's twist Jacobian with the camera at the tip (W = cVe eJe with cVe = I)
  VisualServoOptions o;
  const VisualServo servo = VisualServo::eye_in_hand(ur5(), Motor::identity(), o);
  VisualServoData d = servo.make_data(4);
  servo.twist_jacobian(kQ, 6, d);
  vpMatrix eJe(6, 6);
  for (unsigned r = 0; r < 6; ++r)
    for (unsigned c = 0; c < 6; ++c) eJe[r][c] = d.twist_jacobian(r, c);
  Eigen::Matrix4d cMe = motor_to_matrix(kCameraInTip);
  vpHomogeneousMatrix M;
  for (unsigned r = 0; r < 4; ++r)
    for (unsigned c = 0; c < 4; ++c) M[r][c] = cMe(r, c);
  t.task.set_cVe(vpVelocityTwistMatrix(M));
  t.run(st, &eJe);
}
BENCHMARK(BM_Servo_Ibvs4_EyeInHandUr5_visp);
#endif

// ---------------------------------------------------------------- one iteration on two images
// A stereo rig (0.1 m baseline, 640x480, f = 600 px) and four white dots 6 px across on a
// 0.2 m square 0.8 m in front, over the renderer's textured background; grey images.
struct StereoScene {
  StereoRig rig;
  StereoFrame frame;
  std::vector<Eigen::Vector3d> square;  // the target's model (its own frame)
  Motor desired;                        // the target in the left camera at the goal
  std::array<Eigen::Vector2d, 4> last_l, last_r;  // where the dots were (the previous iteration)
};
const StereoScene& scene() {
  static const StereoScene s = [] {
    StereoScene r;
    const cv::Matx33d K(600, 0, 319.5, 0, 600, 239.5, 0, 0, 1);
    r.rig = StereoRig::from_opencv(K, {}, K, {}, cv::Matx33d::eye(), Eigen::Vector3d(-0.1, 0, 0));
    const Motor target = rt_to_motor(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1, 0.1).normalized()).toRotationMatrix(),
                                     Eigen::Vector3d(0.03, -0.02, 0.8));
    r.desired = translator(Eigen::Vector3d(0, 0, 0.6));
    Scene sc;
    for (const auto& p : {Eigen::Vector3d(-0.1, -0.1, 0), Eigen::Vector3d(0.1, -0.1, 0), Eigen::Vector3d(0.1, 0.1, 0),
                          Eigen::Vector3d(-0.1, 0.1, 0)}) {
      r.square.push_back(p);
      Marker m;
      m.position = apply_point(target, p);
      m.radius_px = 3.0;
      sc.markers.push_back(m);
    }
    r.frame = StereoRenderer(r.rig).render(sc);
    for (int i = 0; i < 4; ++i) {
      // the previous iteration's centroids: the truth off by 2 px (the target moved)
      r.last_l[i] = Eigen::Vector2d(r.frame.truth.uv_left[i][0] + 2, r.frame.truth.uv_left[i][1] - 1.5);
      r.last_r[i] = Eigen::Vector2d(r.frame.truth.uv_right[i][0] - 1.5, r.frame.truth.uv_right[i][1] + 2);
    }
    return r;
  }();
  return s;
}

// The dots' centroids in both images, each in a 10 px window about where it was (a tracker).
bool centroids(const StereoScene& s, double uvl[8], double uvr[8]) {
  bool ok = true;
  for (int i = 0; i < 4; ++i) {
    Eigen::Vector2d a, b;
    ok = marker_centroid(s.frame.left, s.last_l[i], 10.0, 200.0, a) && ok;
    ok = marker_centroid(s.frame.right, s.last_r[i], 10.0, 200.0, b) && ok;
    uvl[2 * i] = a[0], uvl[2 * i + 1] = a[1], uvr[2 * i] = b[0], uvr[2 * i + 1] = b[1];
  }
  return ok;
}

// IBVS: centroids, triangulation of the 4 dots (their depths), normalized coordinates in the
// left camera, one eye-in-hand step of the UR5.
void BM_ServoIteration_TwoImages_Ibvs(benchmark::State& st) {
  const StereoScene& s = scene();
  VisualServoOptions o;
  o.joint_limits = false;
  const VisualServo servo = VisualServo::eye_in_hand(ur5(), kCameraInTip, o);
  VisualServoData data = servo.make_data(4);
  const Features& f = features();
  long ok = 0, n = 0;
  for (auto _ : st) {
    double uvl[8], uvr[8], xyz[12], gap[4], xy[8], Z[4];
    ok += centroids(s, uvl, uvr);
    triangulate(s.rig, uvl, uvr, 4, xyz, gap, nullptr);
    s.rig.left().normalize(uvl, 4, xy);
    for (int i = 0; i < 4; ++i) Z[i] = xyz[3 * i + 2];  // the world frame is the left camera's
    servo.ibvs(kQ, 6, xy, Z, f.xyd, f.Zd, 4, nullptr, nullptr, 0.004, data);
    benchmark::DoNotOptimize(data.rates.data());
    ++n;
  }
  st.counters["found"] = benchmark::Counter(double(ok) / double(std::max(n, 1L)));
  st.counters["Hz"] = benchmark::Counter(double(n), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ServoIteration_TwoImages_Ibvs)->Unit(benchmark::kMicrosecond);

// PBVS: centroids, the target's pose by triangulation by lines and the rigid fit, one step.
void BM_ServoIteration_TwoImages_Pbvs(benchmark::State& st) {
  const StereoScene& s = scene();
  VisualServoOptions o;
  o.joint_limits = false;
  const VisualServo servo = VisualServo::eye_in_hand(ur5(), kCameraInTip, o);
  VisualServoData data = servo.make_data(4);
  double model[12];
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) model[3 * i + k] = s.square[std::size_t(i)][k];
  long ok = 0, n = 0;
  for (auto _ : st) {
    double uvl[8], uvr[8];
    centroids(s, uvl, uvr);
    const TargetPose p = target_pose_stereo(s.rig, model, uvl, uvr, 4);
    ok += p.ok();
    servo.pbvs(kQ, 6, p.pose, s.desired, nullptr, 0.004, data);
    benchmark::DoNotOptimize(data.rates.data());
    ++n;
  }
  st.counters["found"] = benchmark::Counter(double(ok) / double(std::max(n, 1L)));
  st.counters["Hz"] = benchmark::Counter(double(n), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ServoIteration_TwoImages_Pbvs)->Unit(benchmark::kMicrosecond);

// The same IBVS iteration with the dots found in the whole of both images (no window):
// each row's largest grey level (a vectorized max), the pixels above 200 of the rows that hold
// one, grouped into blobs by proximity (a pixel within 8 px of a blob's first pixel joins it),
// the blobs' centroids, each model point given the blob nearest its previous centroid.
void BM_ServoIteration_TwoImages_Ibvs_FullFrame(benchmark::State& st) {
  const StereoScene& s = scene();
  VisualServoOptions o;
  o.joint_limits = false;
  const VisualServo servo = VisualServo::eye_in_hand(ur5(), kCameraInTip, o);
  VisualServoData data = servo.make_data(4);
  const Features& f = features();
  std::vector<cv::Point> lit;
  struct Blob {
    double u0, v0, su, sv, n;
  };
  std::vector<Blob> blobs;
  long ok = 0, n = 0;
  auto find = [&](const cv::Mat& img, const std::array<Eigen::Vector2d, 4>& last, double* uv) {
    lit.clear();
    for (int r = 0; r < img.rows; ++r) {
      const unsigned char* row = img.ptr<unsigned char>(r);
      unsigned char m = 0;
      for (int c = 0; c < img.cols; ++c) m = std::max(m, row[c]);
      if (m > 200)
        for (int c = 0; c < img.cols; ++c)
          if (row[c] > 200) lit.emplace_back(c, r);
    }
    blobs.clear();
  for (const cv::Point& p : lit) {
      Blob* b = nullptr;
      for (Blob& c : blobs)
        if (std::abs(p.x - c.u0) <= 8 && std::abs(p.y - c.v0) <= 8) b = &c;
      if (!b) blobs.push_back({double(p.x), double(p.y), 0, 0, 0}), b = &blobs.back();
      b->su += p.x, b->sv += p.y, b->n += 1;
    }
    for (int i = 0; i < 4; ++i) {
      double best = 1e300;
      for (const Blob& c : blobs) {
        const double u = c.su / c.n, v = c.sv / c.n, d = (u - last[i][0]) * (u - last[i][0]) + (v - last[i][1]) * (v - last[i][1]);
        if (d < best) best = d, uv[2 * i] = u, uv[2 * i + 1] = v;
      }
    }
    return blobs.size() == 4;
  };
  for (auto _ : st) {
    double uvl[8], uvr[8], xyz[12], gap[4], xy[8], Z[4];
    ok += find(s.frame.left, s.last_l, uvl) && find(s.frame.right, s.last_r, uvr);
    triangulate(s.rig, uvl, uvr, 4, xyz, gap, nullptr);
    s.rig.left().normalize(uvl, 4, xy);
    for (int i = 0; i < 4; ++i) Z[i] = xyz[3 * i + 2];
    servo.ibvs(kQ, 6, xy, Z, f.xyd, f.Zd, 4, nullptr, nullptr, 0.004, data);
    benchmark::DoNotOptimize(data.rates.data());
    ++n;
  }
  st.counters["found"] = benchmark::Counter(double(ok) / double(std::max(n, 1L)));
  st.counters["Hz"] = benchmark::Counter(double(n), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ServoIteration_TwoImages_Ibvs_FullFrame)->Unit(benchmark::kMicrosecond);

}  // namespace
