// cgakin touch --calib stereo.yml LEFT RIGHT [--corner K] [--arm params.yml]
//              [--mount-file cam_to_arm.yml | --mount x y z roll pitch yaw] [--head-on]
//
// Touching a point (section 8.1): triangulate the board corner K (default: the corner
// next to the board's centre), move it into the arm's frame by the camera-to-arm motor
// (eqs 56-57), and solve the 5-DOF IK by spheres (74-95): the reachability verdict, every
// branch, the joint limits, each branch checked by FK (58).
//
// The camera-to-arm transform x_arm = R x_cam + t: --mount-file FILE with keys R (3x3)
// and t (3x1) (OpenCV YAML/XML), or --mount x y z roll pitch yaw (m, degrees; URDF's
// x -> Rz(yaw) Ry(pitch) Rx(roll) x + xyz), or by default the demo's mount: the head at
// (-0.15, 0.35, 0) m looking along +x of the arm (y up), pitched 20 degrees down.
// Own check: the target is reachable and every branch touches it within 1e-9 m.
#include <cmath>
#include <cstdio>

#include <opencv2/core/persistence.hpp>

#include "cgakin/algebra/constants.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "cli.hpp"

namespace cli {
namespace {

namespace kin = cgakin::kin;

// The demo's mount: M = T_c R_tilt R_0 (R_0: camera x right, y down, z forward -> arm z, -y, x).
cgakin::Motor default_mount() {
  const Eigen::Vector3d axis0(std::sqrt(0.5), 0, std::sqrt(0.5)), e3(0, 0, 1), c(-0.15, 0.35, 0.0);
  return cgakin::translator(c) * kin::rotor_axis_angle(e3, -20 * cgakin::pi / 180) *
         kin::rotor_axis_angle(axis0, cgakin::pi);
}

// Key `key` of `fs` as n numbers: an OpenCV matrix or a plain sequence.
std::vector<double> read_numbers(const cv::FileStorage& fs, const std::string& path, const char* key, size_t n,
                                 const char* what) {
  const cv::FileNode node = fs[key];
  std::vector<double> out;
  try {
    if (node.isSeq()) {
      node >> out;
    } else if (!node.empty()) {
      cv::Mat m;
      node >> m;
      m.convertTo(m, CV_64F);
      out.assign(m.begin<double>(), m.end<double>());
    }
  } catch (const cv::Exception&) {
    out.clear();
  }
  if (out.size() != n) throw BadInput(path + ": missing or malformed key '" + key + "' (" + what + ")");
  return out;
}

cgakin::Motor mount_from_file(const std::string& path) {
  const cv::FileStorage fs = open_storage(path, "camera-to-arm file");
  const std::vector<double> R = read_numbers(fs, path, "R", 9, "a 3x3 rotation, x_arm = R x_cam + t");
  const std::vector<double> t = read_numbers(fs, path, "t", 3, "3 numbers, metres");
  try {
    return kin::motor_from_rotation_translation(R.data(), Eigen::Vector3d(t[0], t[1], t[2]));
  } catch (const std::invalid_argument& e) {
    throw BadInput(path + ": " + e.what());
  }
}

cgakin::Motor mount(const Args& args) {
  if (args.has("mount-file")) return mount_from_file(args.str("mount-file"));
  if (!args.has("mount")) return default_mount();
  const std::vector<double> m = args.nums("mount");
  const double d = cgakin::pi / 180;
  return kin::motor_from_rpy_xyz(Eigen::Vector3d(m[3] * d, m[4] * d, m[5] * d), Eigen::Vector3d(m[0], m[1], m[2]));
}

}  // namespace

int cmd_touch(int argc, char** argv, int first) {
  const Args args = parse_args("touch", argc, argv, first,
                               {{"calib", 1}, {"calib-right", 1}, {"board", 1}, {"square", 1}, {"subpix", 1},
                                {"corner", 1}, {"arm", 1}, {"mount", 6}, {"mount-file", 1}, {"head-on", 0},
                                {"json", 0}, {"annotate", 1}});
  const cgakin::StereoRig rig = load_rig(args);
  const cgakin::Arm5 arm = load_arm(args);
  const cgakin::Motor M = mount(args);
  cv::Mat left, right;
  const Triangulated t = triangulate_pair(args, rig, left, right);
  const int W = t.board_size.width, H = t.board_size.height;
  const int K = args.integer("corner", (H / 2 - 1) * W + W / 2);  // 9x6: corner 22, next to the centre
  if (K < 0 || K >= static_cast<int>(t.xyz.size()))
    throw BadInput("--corner " + std::to_string(K) + ": the board has corners 0.." + std::to_string(t.xyz.size() - 1));
  const Eigen::Vector3d pc = t.xyz[K], pt = cgakin::apply_point(M, pc);  // x_arm = M x_cam ~M
  cgakin::Arm5Result r;
  Eigen::Vector3d lt = Eigen::Vector3d::Zero();
  if (args.has("head-on")) {  // the tool along the board's normal (away from the cameras), in the arm frame
    double R[9];
    kin::motor_rotation(M, R);
    lt = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R) * t.normal;
    arm.ik_direction(pt, lt, r, /*both_points=*/false);
  } else {
    arm.ik_position(pt, r);
  }
  const BranchCheck c = check_branches(arm, r, pt, args.has("head-on") ? &lt : nullptr);
  const bool ok = r.reach != cgakin::Reach::unreachable && r.count > 0 && c.position <= 1e-9 && c.angle <= 1e-9;
  std::vector<std::string> written;
  if (args.has("annotate")) written = annotate_pair(args.str("annotate"), args, rig, t, left, right, K);
  if (args.has("json")) {
    Json j;
    j.begin_object().key("command").value("touch").key("ok").value(ok).key("corner").value(K);
    j.key("uv_left").begin_array().value(t.left[K].x).value(t.left[K].y).end_array();
    j.key("uv_right").begin_array().value(t.right[K].x).value(t.right[K].y).end_array();
    j.key("gap").value(t.gap[K]).key("p_camera").array(pc.data(), 3).key("p_arm").array(pt.data(), 3);
    j.key("tool_direction").array(lt.data(), 3);
    json_arm(j, arm);
    json_branches(j, arm, r, pt);
    j.key("fk_error_max").value(c.position).key("tool_angle_max").value(c.angle).key("annotated").begin_array();
    for (const auto& w : written) j.value(w);
    j.end_array().end_object();
    std::printf("%s\n", j.str().c_str());
    return ok ? kOk : kFailed;
  }
  std::printf("corner %d: pixels (%.2f, %.2f) / (%.2f, %.2f), gap of the rays %.3f mm\n", K, t.left[K].x, t.left[K].y,
              t.right[K].x, t.right[K].y, 1e3 * t.gap[K]);
  std::printf("camera frame (%.4f, %.4f, %.4f) m  ->  arm frame p_t = (%.4f, %.4f, %.4f) m\n", pc[0], pc[1], pc[2],
              pt[0], pt[1], pt[2]);
  std::printf("arm: d0 %.3f, h %.3f, d1 %.3f, d2 %.3f, d3 %.3f m%s\n", arm.d0(), arm.h(), arm.d1(), arm.d2(), arm.d3(),
              args.has("head-on") ? "; tool along the board normal" : "; position only");
  print_branches(arm, r, pt);
  for (const auto& w : written) std::printf("wrote %s\n", w.c_str());
  std::printf("%s\n", ok ? "check passed" : "CHECK FAILED: unreachable, or a branch misses the target");
  return ok ? kOk : kFailed;
}

}  // namespace cli
