// cgakin demo [--data DIR]   (also `cgakin` with no arguments)
//
// The paper's pipeline on real images (Bayro-Corrochano & Zamora-Esquivel 2007), on
// OpenCV's sample stereo chessboards (9x6 inner corners, 25 mm squares, docs/design.md
// section 5).  DIR: --data, else $CGAKIN_DATA, else <source>/data/opencv-samples.
//   1. calibrate the rig on pairs 01-09, compare with OpenCV's own figures and with the
//      committed calibration data/stereo_opencv_samples.yml (--committed FILE; data/README.md);
//   2. triangulate the corners of the held-out pairs 11-14 by back-projected lines
//      L* = up(c) ^ up(c + d) ^ einf (eqs 27, 153) met at the midpoint of their common
//      perpendicular (section 8.1, eq 154), and measure the boards against their true size;
//   3. "touching a point" (section 8.1): move a corner into the 5-DOF arm's frame by a fixed
//      motor (eqs 56-57), solve the IK by spheres (eqs 74-95) and check every branch by FK (58);
//   4. run the background-subtracted centroid tracker (section 9.5, eqs 149-152) on vtest.avi.
// Every figure is computed and checked.  Exit 0: all checks pass; 1: a check failed; 2: no data.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "cgakin/algebra/constants.hpp"
#include "cgakin/ik/arm5.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "cgakin/vision/calibration.hpp"
#include "cgakin/vision/centroid_tracker.hpp"
#include "cgakin/vision/features.hpp"
#include "cgakin/vision/calibration_io.hpp"
#include "cgakin/vision/triangulation.hpp"
#include "cli.hpp"

using namespace cgakin;

namespace cli {
namespace {

const cv::Size kBoard(9, 6);  // inner corners (columns, rows)
constexpr double kSquare = 0.025;
const std::vector<std::string> kCalibIds = {"01", "02", "03", "04", "05", "06", "07", "08", "09"};
const std::vector<std::string> kTestIds = {"11", "12", "13", "14"};

int g_checks = 0, g_failed = 0;
// A checked figure: prints "[ok]" or "[FAILED: what]" at the end of the current line.
void check(bool ok, const char* what) {
  ++g_checks;
  if (ok) {
    std::printf("  [ok]\n");
  } else {
    ++g_failed;
    std::printf("  [FAILED: %s]\n", what);
  }
}

// Best-fit plane of points (SVD of the centred points): centroid, unit normal; returns the RMS
// distance of the points to it.
double fit_plane(const std::vector<cv::Vec3d>& X, cv::Vec3d& mean, cv::Vec3d& normal) {
  mean = cv::Vec3d(0, 0, 0);
  for (const auto& x : X) mean += x * (1.0 / X.size());
  cv::Mat A(static_cast<int>(X.size()), 3, CV_64F), w, u, vt;
  for (int i = 0; i < A.rows; ++i)
    for (int k = 0; k < 3; ++k) A.at<double>(i, k) = X[i][k] - mean[k];
  cv::SVD::compute(A, w, u, vt);
  normal = cv::Vec3d(vt.at<double>(2, 0), vt.at<double>(2, 1), vt.at<double>(2, 2));
  return w.at<double>(2) / std::sqrt(static_cast<double>(X.size()));
}

// Mean |neighbour distance - 25 mm| over the 9x6 grid of corners (row-major).
double spacing_error(const std::vector<cv::Vec3d>& X) {
  double sum = 0;
  int count = 0;
  for (int r = 0; r < kBoard.height; ++r)
    for (int c = 0; c < kBoard.width; ++c) {
      const int i = r * kBoard.width + c;
      if (c + 1 < kBoard.width) sum += std::abs(cv::norm(X[i + 1] - X[i]) - kSquare), ++count;
      if (r + 1 < kBoard.height) sum += std::abs(cv::norm(X[i + kBoard.width] - X[i]) - kSquare), ++count;
    }
  return sum / count;
}

// OpenCV's pipeline on the same corners, for comparison: undistortPoints + triangulatePoints (DLT).
std::vector<cv::Vec3d> opencv_triangulate(const StereoRig& rig, const std::vector<cv::Point2d>& l,
                                          const std::vector<cv::Point2d>& r) {
  std::vector<cv::Point2d> ul, ur;
  cv::undistortPoints(l, ul, cv::Mat(rig.left().K()), cv::Mat(rig.left().distortion()));
  cv::undistortPoints(r, ur, cv::Mat(rig.right().K()), cv::Mat(rig.right().distortion()));
  cv::Matx34d P1 = cv::Matx34d::eye(), P2;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) P2(i, j) = rig.relative_rotation()(i, j);
    P2(i, 3) = rig.relative_translation()[i];
  }
  cv::Mat X4;
  cv::triangulatePoints(cv::Mat(P1), cv::Mat(P2), ul, ur, X4);
  std::vector<cv::Vec3d> X;
  for (int i = 0; i < X4.cols; ++i) {
    const double w = X4.at<double>(3, i);
    X.emplace_back(X4.at<double>(0, i) / w, X4.at<double>(1, i) / w, X4.at<double>(2, i) / w);
  }
  return X;
}

// Print every branch of an IK result and check by forward kinematics (58) that it touches p_t
// and, given lt, that its tool axis is l_t.  Returns the worst position error (m); the worst
// tool-axis angle (rad) goes to *angle_error.
double print_branches(const Arm5& arm, const Arm5Result& r, const double pt[3], const double* lt,
                      double* angle_error = nullptr) {
  std::printf("     %-17s %7s %7s %7s %7s %7s  %-6s  %s\n", "branch", "theta1", "theta2", "theta3", "theta4", "theta5",
              "limits", lt ? "|FK - p_t|  tool axis to l_t" : "|FK - p_t|");
  double worst = 0;
  for (int k = 0; k < r.count; ++k) {
    double pose[16];
    arm.fk(r.q[k].data(), pose);  // M = M1 M2 M3 M4 M5, M_i = exp(-theta_i/2 L_i) (57-58)
    const double err = std::hypot(pose[3] - pt[0], pose[7] - pt[1], pose[11] - pt[2]);
    worst = std::max(worst, err);
    std::printf("     %-17s", arm5_label(r.branch[k]).c_str());
    for (double q : r.q[k]) std::printf(" %7.2f", q * 180 / pi);
    std::printf("  %-6s  %.1e m", r.within_limits[k] ? "inside" : "out", err);
    if (lt) {  // the gripper's z axis is the tool direction l_t (from p2 towards p_t)
      const cv::Vec3d z(pose[2], pose[6], pose[10]), l(lt[0], lt[1], lt[2]);
      const double angle = std::atan2(cv::norm(z.cross(l)), z.dot(l));
      *angle_error = std::max(*angle_error, angle);
      std::printf("   %.1e rad", angle);
    }
    std::printf("\n");
  }
  return worst;
}


// The held-out boards and the pixels of the IK target corner (corner 22 of pair 11).
struct Boards {
  std::vector<std::vector<cv::Vec3d>> boards;
  std::vector<cv::Point2d> target_uv = std::vector<cv::Point2d>(2);
};

cv::Mat image(const std::string& dir, const char* side, const std::string& id) {
  return read_image(dir + "/" + side + id + ".jpg");
}

// The committed calibration (data/stereo_opencv_samples.yml) must agree with the fresh one.
void compare_committed(const std::string& path, const StereoRig& rig) {
  if (!std::ifstream(path)) {
    std::printf("   committed calibration %s not found: comparison skipped\n", path.c_str());
    return;
  }
  const StereoRig saved = load_stereo_rig(path);
  const double dT = (saved.relative_translation() - rig.relative_translation()).norm();
  const double dK = cv::norm(cv::Mat(saved.left().K()) - cv::Mat(rig.left().K()), cv::NORM_INF);
  std::printf("   committed data/stereo_opencv_samples.yml: |dT| %.1e m, max |dK| %.1e px", dT, dK);
  check(dT <= 1e-6 && dK <= 1e-3, "the committed calibration differs: regenerate it (data/README.md)");
}

StereoRig step_calibrate(const std::string& dir, const std::string& committed) {
  // ---- 1. Calibration: calibrateCamera per camera, stereoCalibrate with CALIB_FIX_INTRINSIC.
  std::vector<cv::Mat> L, R;
  for (const auto& id : kCalibIds) L.push_back(image(dir, "left", id)), R.push_back(image(dir, "right", id));
  const StereoCalibration calib = calibrate_stereo(L, R, CalibrationOptions{kBoard, kSquare});
  const StereoRig& rig = calib.rig;  // world frame = left camera (x right, y down, z forward)
  std::printf("1. Stereo calibration on pairs 01-09                cgakin       OpenCV (docs/design.md 5)\n");
  std::printf("   pairs with the board in both images             %5zu of %zu", calib.used.size(), kCalibIds.size());
  check(calib.used.size() == kCalibIds.size(), "a calibration pair was rejected");
  std::printf("   stereo RMS reprojection error                   %8.4f px    0.496 px", calib.rms);
  check(calib.rms <= 0.4965, "RMS worse than OpenCV's 0.496 px");
  std::printf("   baseline |T|                                    %8.2f mm    83.6 mm ", 1e3 * rig.baseline());
  check(std::abs(rig.baseline() - 0.0836) <= 0.0005, "baseline off OpenCV's by more than 0.5 mm");
  compare_committed(committed, rig);
  return rig;
}

Boards step_triangulate(const std::string& dir, const StereoRig& rig) {
  Boards out;
  // ---- 2. Triangulation by lines on the held-out pairs: each pixel's ray is the line
  //      L* = up(c) ^ up(c + d) ^ einf (153); the two rays meet, or miss by the common
  //      perpendicular whose midpoint is the point (154).
  std::printf("\n2. Triangulation by back-projected lines (eqs 153-154) on the held-out pairs\n");
  const char* row = "   %-4s  %7s  %9s  %12s  %9s  %9s  %8s";  // the table's columns
  std::printf("   %-4s  %7s  %-23s  %9s  %9s  %8s\n", "pair", "corners", " spacing error vs 25 mm", "mean gap",
              "planarity", "distance");
  std::printf(row, "", "", "cgakin", "OpenCV DLT", "of rays", "RMS", "of board");
  std::printf("\n");
  auto mm = [](double metres, int decimals = 3) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f mm", decimals, 1e3 * metres);
    return std::string(buf);
  };
  const int kTarget = 2 * kBoard.width + 4;  // corner 22: row 2, column 4, next to the board centre
  double mean_ours = 0, mean_cv = 0;
  for (const auto& id : kTestIds) {
    const ChessboardCorners a = find_chessboard(image(dir, "left", id), kBoard),
                            b = find_chessboard(image(dir, "right", id), kBoard);
    if (!a.found || !b.found) {
      std::printf("   %-4s  %7s", id.c_str(), "0");
      check(false, "board not found in both images");
      continue;
    }
    const long n = static_cast<long>(a.corners.size());
    std::vector<double> xyz(3 * n), gap(n);
    std::vector<TriangulationStatus> st(n);
    triangulate(rig, &a.corners[0].x, &b.corners[0].x, n, xyz.data(), gap.data(), st.data());
    std::vector<cv::Vec3d> X;
    double mean_gap = 0;
    bool in_front = true;
    for (long i = 0; i < n; ++i) {
      X.emplace_back(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
      mean_gap += gap[i] / n;
      in_front = in_front && st[i] == TriangulationStatus::ok;
    }
    cv::Vec3d centre, normal;
    const double flat = fit_plane(X, centre, normal), err = spacing_error(X);
    const double err_cv = spacing_error(opencv_triangulate(rig, a.corners, b.corners));
    mean_ours += err / kTestIds.size(), mean_cv += err_cv / kTestIds.size();
    std::printf(row, id.c_str(), std::to_string(n).c_str(), mm(err).c_str(), mm(err_cv).c_str(), mm(mean_gap).c_str(),
                mm(flat).c_str(), mm(cv::norm(centre), 0).c_str());
    check(in_front && err < 0.2e-3 && flat < 0.5e-3 && mean_gap < 2e-3,
          "spacing >= 0.2 mm, planarity >= 0.5 mm, gap >= 2 mm or a point behind a camera");
    if (out.boards.empty()) out.target_uv = {a.corners[kTarget], b.corners[kTarget]};
    out.boards.push_back(X);
  }
  std::printf("   %-4s  %7s  %9s  %12s", "mean", "", mm(mean_ours).c_str(), mm(mean_cv).c_str());
  check(out.boards.size() == kTestIds.size() && mean_ours <= 1.01 * mean_cv, "worse than cv::triangulatePoints");
  std::printf("   OpenCV's own pipeline (docs/design.md 5): 0.123 mm midpoint, 0.124 mm DLT (cv::triangulatePoints)\n");
  return out;
}


void step_touch(const StereoRig& rig, const Boards& b) {
  const int kTarget = 2 * kBoard.width + 4;
  const auto& target_uv = b.target_uv;
  const auto& boards = b.boards;
  // ---- 3. Touching a point (section 8.1) with the paper's 5-DOF arm.
  // The target: corner 22 of pair 11, once more with the generic algebra: both rays as
  // multivector lines (153), met by triangulate_lines; it must equal the fast path.
  const Multivector L1 = rig.left().ray_line(target_uv[0].x, target_uv[0].y),
                    L2 = rig.right().ray_line(target_uv[1].x, target_uv[1].y);
  Eigen::Vector3d pc;
  double gap_c;
  triangulate_lines(L1, L2, pc, gap_c);
  const double lines_vs_fast = cv::norm(cv::Vec3d(pc[0], pc[1], pc[2]) - boards[0][kTarget]);
  // The rig's fixed mount, in the arm's frame (y up): the stereo head stands behind the arm at
  // c = (-0.15, 0.35, 0) m and looks along +x pitched 20 degrees down.  As a motor (53-57),
  // M = T_c R_tilt R_0: R_0 turns the camera axes (x right, y down, z forward) into the arm's
  // (x_cam -> +z, y_cam -> -y, z_cam -> +x: half a turn about (e1 + e3)/sqrt 2), R_tilt turns
  // by -20 degrees about e3, T_c = 1 - 1/2 c einf moves the head to c; x_arm = M x_cam ~M.
  const Eigen::Vector3d axis0(std::sqrt(0.5), 0, std::sqrt(0.5)), e3(0, 0, 1), c_head(-0.15, 0.35, 0.0);
  const Motor M_ra = translator(c_head) * kin::rotor_axis_angle(e3, -20 * pi / 180) * kin::rotor_axis_angle(axis0, pi);
  double pt[3];
  apply_point(M_ra, pc.data(), pt);
  const Arm5 arm;  // the paper's proportions (arm5.hpp)
  std::printf("\n3. Touching a point (section 8.1): the 5-DOF arm, d0 %.3f, h %.2f, d1 %.2f, d2 %.2f, d3 %.2f m\n",
              arm.d0(), arm.h(), arm.d1(), arm.d2(), arm.d3());
  std::printf("   target: corner 22 of pair 11, rays met as CGA lines: gap %.3f mm, %.0e m from the fast path",
              1e3 * gap_c, lines_vs_fast);
  check(lines_vs_fast <= 1e-12, "the multivector lines disagree with the fast path");
  std::printf("   camera frame (%7.4f, %7.4f, %7.4f) m  ->  arm frame p_t = (%7.4f, %7.4f, %7.4f) m\n", pc[0], pc[1],
              pc[2], pt[0], pt[1], pt[2]);

  // (a) Position only: S_t = p_t - 1/2 d3^2 einf (74) against S_e = p0 - 1/2 (d1 + d2)^2 einf;
  //     with a sphere of solutions the paper takes the upper point of S_t as the wrist p2.
  Arm5Result r;
  arm.ik_position(Eigen::Vector3d(pt[0], pt[1], pt[2]), r);
  std::printf("   (a) position only: %s, %d branches (angles in degrees)\n       %s\n", reach_name(r.reach), r.count,
              reach_reason_text(r.reason));
  const double worst_a = print_branches(arm, r, pt, nullptr);
  std::printf("       every branch touches p_t: max |FK(q) - p_t| = %.1e m", worst_a);
  check(r.reach != Reach::unreachable && r.count > 0 && worst_a <= 1e-9, "a branch misses the target by > 1e-9 m");

  // (b) Head-on: the tool direction l_t (from p2 to p_t) is the board's normal pointing away
  //     from the cameras, turned into the arm frame by the rotor of M; p2 = near point of
  //     P_n2 = l_t ^ S_t (76), then steps 2-5 (77-95).
  cv::Vec3d centre, n_cam;
  fit_plane(boards[0], centre, n_cam);
  if (n_cam.dot(centre) < 0) n_cam = -n_cam;
  double lt[3];
  double R_ra[9];
  kin::motor_rotation(M_ra, R_ra);  // the rotor part of M acting on the board normal
  for (int i = 0; i < 3; ++i) lt[i] = R_ra[3 * i] * n_cam[0] + R_ra[3 * i + 1] * n_cam[1] + R_ra[3 * i + 2] * n_cam[2];
  arm.ik_direction(Eigen::Vector3d(pt[0], pt[1], pt[2]), Eigen::Vector3d(lt[0], lt[1], lt[2]), r, /*both_points=*/false);
  std::printf("   (b) head-on, l_t = (%.3f, %.3f, %.3f): %s, %d branches\n       %s\n", lt[0], lt[1], lt[2],
              reach_name(r.reach), r.count, reach_reason_text(r.reason));
  double angle_b = 0;
  const double worst_b = print_branches(arm, r, pt, lt, &angle_b);
  std::printf("       every branch touches p_t along l_t: max |FK(q) - p_t| = %.1e m, tool axis %.1e rad", worst_b,
              angle_b);
  check(r.reach != Reach::unreachable && r.count > 0 && worst_b <= 1e-9 && angle_b <= 1e-9,
        "a branch misses the target by > 1e-9 m or its tool axis l_t by > 1e-9 rad");

}

void step_track(const std::string& dir) {
  // ---- 4. Centroid tracker on the pedestrian video (section 9.5).
  std::printf("\n4. Centroid tracker (section 9.5, eqs 149-152) on the first 100 frames of vtest.avi\n");
  cv::VideoCapture video(dir + "/vtest.avi");
  CentroidTracker tracker(10, 20.0, 2000.0);  // N = 10 frames of background, threshold 20, min mass 2000
  cv::Mat frame;
  int frames = 0, targets = 0, first = 0, last_frame = 0;
  Centroid last;
  while (frames < 100 && video.read(frame)) {
    const Centroid c = tracker.update(frame);  // I_k = |I_a - I_b| against the mean of the frames before
    ++frames;
    if (c.found) ++targets, last = c, last_frame = frames, first = first ? first : frames;
  }
  std::printf("   frames read %d, with a target %d, the first in frame %d (frame 1 starts the background I_b)\n",
              frames, targets, first);
  std::printf("   frame %d: centroid (u, v) = (%.1f, %.1f) px of %ld moving pixels, mass %.0f", last_frame, last.u,
              last.v, last.pixels, last.mass);
  check(frames == 100 && targets >= 90, "fewer than 90 of 100 frames had a target");

}

std::string data_dir(const Args& args) {
  if (args.has("data")) return args.str("data");
  if (const char* env = std::getenv("CGAKIN_DATA")) return env;
  return std::string(source_dir()) + "/data/opencv-samples";
}

}  // namespace

int cmd_demo(int argc, char** argv, int first) {
  const Args args = parse_args("demo", argc, argv, first, {{"data", 1}, {"committed", 1}});
  const std::string dir = data_dir(args);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> need;
  for (const auto& ids : {kCalibIds, kTestIds})
    for (const auto& id : ids) need.insert(need.end(), {"left" + id + ".jpg", "right" + id + ".jpg"});
  need.push_back("vtest.avi");
  for (const auto& f : need)
    if (!std::ifstream(dir + "/" + f))
      throw BadInput("the OpenCV sample data is missing (" + dir + "/" + f +
                     "): fetch it with `bash data/fetch_opencv_samples.sh` (or `make data`), or pass --data DIR");
  std::printf("cgakin demo: the paper's pipeline on OpenCV's stereo chessboards (9x6 corners, 25 mm)\n");
  std::printf("data: %s\n\n", dir.c_str());
  const StereoRig rig = step_calibrate(
      dir, args.str("committed", std::string(source_dir()) + "/data/stereo_opencv_samples.yml"));
  const Boards boards = step_triangulate(dir, rig);
  if (boards.boards.empty()) {
    std::printf("\nno held-out board was found: steps 3-4 skipped\n");
    return kFailed;
  }
  step_touch(rig, boards);
  step_track(dir);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("\n%d of %d checks passed in %.1f s\n", g_checks - g_failed, g_checks, secs);
  return g_failed ? kFailed : kOk;
}

}  // namespace cli
