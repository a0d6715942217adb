// cgakin hand-eye --robot robot.csv --camera camera.csv [--setup eye_in_hand|eye_to_hand] [--no-refine]
// (the URDF-and-images form is in hand_eye_images.cpp)
//
// Hand-eye calibration by motors (cgakin/vision/hand_eye.hpp) from two files of poses, one
// row-major 4x4 matrix (16 numbers) per line: the robot's base_T_tool and the camera's
// camera_T_board of the same views.  Prints X, Y, the residuals and the conditioning.  Own
// check: the verdict is ok (exit 1 for a degenerate motion set, with the motion to add).
#include <cstdio>
#include <fstream>
#include <sstream>

#include "cgakin/vision/hand_eye.hpp"
#include "cli.hpp"

namespace cli {
namespace {

// Poses of 16 numbers per line (commas, semicolons, tabs or spaces; '#' starts a comment; a
// non-numeric first line is a header).
std::vector<Eigen::Matrix4d> read_poses(const std::string& path, const char* what) {
  require_file(path, what);
  std::ifstream in(path);
  std::vector<Eigen::Matrix4d> out;
  std::string line;
  for (int lineno = 1; std::getline(in, line); ++lineno) {
    line = line.substr(0, line.find('#'));
    for (char& c : line) c = (c == ',' || c == ';' || c == '\t') ? ' ' : c;
    std::istringstream s(line);
    double v[16];
    int k = 0;
    while (k < 16 && s >> v[k]) ++k;
    std::string rest;
    if (k == 0 && line.find_first_not_of(' ') == std::string::npos) continue;
    if (k != 16 || (s >> rest)) {
      if (lineno == 1 && k == 0) continue;  // header
      throw BadInput(path + ":" + std::to_string(lineno) + ": expected 16 numbers (a row-major 4x4 pose), got " +
                     std::to_string(k) + (k == 16 ? " and more" : ""));
    }
    Eigen::Matrix4d T;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) T(r, c) = v[4 * r + c];
    out.push_back(T);
  }
  if (out.empty()) throw BadInput(path + ": no poses in the file");
  return out;
}

void print_pose(const char* name, const Eigen::Matrix4d& T) {
  std::printf("%s (row-major 4x4):\n", name);
  for (int r = 0; r < 4; ++r) std::printf("  %12.8f %12.8f %12.8f %12.8f\n", T(r, 0), T(r, 1), T(r, 2), T(r, 3));
}

void json_pose(Json& j, const char* key, const Eigen::Matrix4d& T) {
  double v[16];
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) v[4 * r + c] = T(r, c);
  j.key(key).array(v, 16);
}

}  // namespace

void report_hand_eye(const cgakin::HandEyeResult& r, const std::string& setup_name, long views, bool json) {
  const bool in_hand = setup_name == "eye_in_hand";
  if (json) {
    Json j;
    j.begin_object().key("command").value("hand-eye").key("ok").value(r.ok());
    j.key("status").value(cgakin::hand_eye_status_name(r.status)).key("message").value(r.message);
    j.key("setup").value(setup_name).key("views").value(views);
    json_pose(j, "X", r.X);
    json_pose(j, "Y", r.Y);
    json_pose(j, "X_linear", r.X_linear);
    j.key("rotation_rms").value(r.rotation_rms).key("translation_rms").value(r.translation_rms);
    j.key("reprojection_rms").value(r.reprojection_rms);
    j.key("condition").value(r.condition).key("axis_spread").value(r.axis_spread).key("motions").value(r.motions);
    std::printf("%s\n", j.end_object().str().c_str());
    return;
  }
  std::printf("hand-eye (%s), %ld views, %d motions: %s\n", setup_name.c_str(), views, r.motions, r.message.c_str());
  if (r.ok()) {
    print_pose(in_hand ? "X = tool_T_camera" : "X = base_T_camera", r.X);
    print_pose(in_hand ? "Y = base_T_board" : "Y = tool_T_board", r.Y);
    std::printf("residuals: rotation %.3g rad RMS, translation %.3g RMS (input units)\n", r.rotation_rms,
                r.translation_rms);
    if (r.reprojection_rms >= 0) std::printf("reprojection: %.3g px RMS\n", r.reprojection_rms);
    std::printf("conditioning: sigma_1/sigma_6 = %.3g, axis spread %.3g rad\n", r.condition, r.axis_spread);
  }
  std::printf("%s\n", r.ok() ? "check passed" : "CHECK FAILED: the motions do not fix X");
}

int cmd_hand_eye(int argc, char** argv, int first) {
  const Args args = parse_args("hand-eye", argc, argv, first,
                               {{"robot", 1}, {"camera", 1}, {"setup", 1}, {"no-refine", 0}, {"json", 0},
                                {"urdf", 1}, {"tip", 1}, {"base", 1}, {"joints", 1}, {"board", 1}, {"square", 1},
                                {"eye-to-hand", 0}, {"intrinsics", 1}, {"output", 1}, {"annotate", 1}});
  if (args.has("urdf")) return hand_eye_from_images(args, args.has("json"));  // hand_eye_images.cpp
  if (!args.has("robot") || !args.has("camera"))
    throw BadInput("`cgakin hand-eye` needs --urdf FILE with images, or --robot FILE and --camera FILE "
                   "(16 numbers per line)");
  const std::string setup_name = args.str("setup", "eye_in_hand");
  if (setup_name != "eye_in_hand" && setup_name != "eye_to_hand")
    throw BadInput("--setup: expected eye_in_hand or eye_to_hand, got '" + setup_name + "'");
  const auto setup = setup_name == "eye_in_hand" ? cgakin::HandEyeSetup::eye_in_hand : cgakin::HandEyeSetup::eye_to_hand;
  const auto robot = read_poses(args.str("robot"), "robot pose file");
  const auto camera = read_poses(args.str("camera"), "camera pose file");
  cgakin::HandEyeOptions o;
  o.refine = !args.has("no-refine");
  const cgakin::HandEyeResult r = cgakin::hand_eye(robot, camera, setup, o);  // invalid_argument: exit 2
  report_hand_eye(r, setup_name, static_cast<long>(robot.size()), args.has("json"));
  return r.ok() ? kOk : kFailed;
}

}  // namespace cli
