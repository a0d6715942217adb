// cgakin hand-eye --urdf robot.urdf --tip tool0 [--base LINK] --joints joints.csv --board 9x6
//                 --square 0.025 [--eye-to-hand] [--intrinsics camera.yml] [-o pose.yml] [--json]
//                 [--annotate DIR] IMAGES...
//
// Hand-eye calibration from what a user has: the robot's URDF, its joint readings (one line of
// dof numbers per image) and the images of a chessboard.  The tool poses come from the chain's
// forward kinematics, the board poses from the corners by cv::solvePnP, with the camera's
// intrinsics from --intrinsics (OpenCV YAML, cgakin's camera format) or, without it, by
// cv::calibrateCamera on the same corners.  X is solved by motors, then refined by the
// reprojection of the corners (cgakin/vision/hand_eye.hpp).  -o writes X as OpenCV YAML with
// keys R (3x3) and t (3x1), x_out = R x_camera + t: for --eye-to-hand the camera in the base
// frame (what `cgakin touch --mount-file` reads), else the camera in the tool frame.
//
// Corner order: a chessboard's corners can be listed from either end.  Each view's list is
// turned so that its first row runs along +u in the image, the same end for every view as
// long as the camera does not turn more than a quarter turn about its axis relative to the
// board between views.  Views without the whole board are skipped and reported.
#include <cstdio>
#include <fstream>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/urdf.hpp"
#include "cgakin/vision/calibration.hpp"
#include "cgakin/vision/calibration_io.hpp"
#include "cgakin/vision/features.hpp"
#include "cgakin/vision/hand_eye.hpp"
#include "cli.hpp"

namespace cli {
namespace {

// One line of n numbers per view (commas, semicolons, tabs or spaces; '#' comments; a header line).
std::vector<std::vector<double>> read_joints(const std::string& path, std::size_t n) {
  require_file(path, "joint readings file");
  std::ifstream in(path);
  std::vector<std::vector<double>> out;
  std::string line;
  for (int lineno = 1; std::getline(in, line); ++lineno) {
    line = line.substr(0, line.find('#'));
    for (char& c : line) c = (c == ',' || c == ';' || c == '\t') ? ' ' : c;
    std::istringstream s(line);
    std::vector<double> q;
    double v;
    while (s >> v) q.push_back(v);
    const bool text = !s.eof();
    if (q.empty() && !text) continue;
    if (text && lineno == 1 && q.empty()) continue;  // header
    if (text || q.size() != n)
      throw BadInput(path + ":" + std::to_string(lineno) + ": expected " + std::to_string(n) +
                     " joint angles (the chain's dof), got " + (text ? "text" : std::to_string(q.size())));
    out.push_back(q);
  }
  return out;
}

struct Views {
  std::vector<std::size_t> used, skipped;
  std::vector<std::vector<cv::Point2d>> corners;
  std::vector<Eigen::Matrix4d> robot;
  cv::Size image_size;
};

Views find_views(const Args& args, const cgakin::Chain& chain, const std::vector<std::vector<double>>& joints,
                 cv::Size board) {
  Views v;
  for (std::size_t i = 0; i < args.pos.size(); ++i) {
    const cv::Mat img = load_image(args.pos[i]);
    if (i == 0) v.image_size = img.size();
    if (img.size() != v.image_size)
      throw BadInput(args.pos[i] + ": image size " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                     " differs from the first image's");
    cgakin::ChessboardCorners c = cgakin::find_chessboard(img, board);
    if (!c.found) {
      v.skipped.push_back(i);
      continue;
    }
    if (c.corners[board.width - 1].x < c.corners[0].x) std::reverse(c.corners.begin(), c.corners.end());
    double T[16];
    cgakin::tip_pose(chain, joints[i].data(), joints[i].size(), T);
    Eigen::Matrix4d P;
    for (int r = 0; r < 4; ++r)
      for (int k = 0; k < 4; ++k) P(r, k) = T[4 * r + k];
    v.used.push_back(i), v.corners.push_back(c.corners), v.robot.push_back(P);
  }
  return v;
}

// The intrinsics of --intrinsics, or cv::calibrateCamera on the views' corners.
void intrinsics(const Args& args, const Views& v, const std::vector<cv::Point3d>& obj, cv::Matx33d& K,
                std::vector<double>& dist, double& rms) {
  rms = -1;
  if (args.has("intrinsics")) {
    const cgakin::Camera cam = cgakin::load_camera(args.str("intrinsics"));
    K = cam.K(), dist = cam.distortion();
    return;
  }
  if (v.corners.size() < 3) throw BadInput("hand-eye: fewer than 3 images show the whole board: no intrinsics");
  std::vector<std::vector<cv::Point3f>> O;
  std::vector<std::vector<cv::Point2f>> I;
  for (const auto& c : v.corners) {
    O.emplace_back(obj.begin(), obj.end());
    I.emplace_back(c.begin(), c.end());
  }
  cv::Mat Km, D;
  std::vector<cv::Mat> rv, tv;
  rms = cv::calibrateCamera(O, I, v.image_size, Km, D, rv, tv);
  K = cv::Matx33d(Km);
  dist.assign(D.begin<double>(), D.end<double>());
}

void write_pose(const std::string& path, const Eigen::Matrix4d& X, const std::string& setup) {
  cv::FileStorage fs(path, cv::FileStorage::WRITE);
  if (!fs.isOpened()) throw BadInput(path + ": cannot be written");
  cv::Matx33d R;
  cv::Matx31d t;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) R(r, k) = X(r, k);
    t(r) = X(r, 3);
  }
  fs << "setup" << setup << "R" << cv::Mat(R) << "t" << cv::Mat(t);
}

void annotate(const std::string& dir, const Args& args, const Views& v, cv::Size board) {
  for (std::size_t k = 0; k < v.used.size(); ++k) {
    cv::Mat img = load_image(args.pos[v.used[k]]);
    std::vector<cv::Point2f> c(v.corners[k].begin(), v.corners[k].end());
    cv::drawChessboardCorners(img, board, c, true);
    const std::string name = args.pos[v.used[k]].substr(args.pos[v.used[k]].find_last_of('/') + 1);
    if (!cv::imwrite(dir + "/hand_eye_" + name.substr(0, name.find_last_of('.')) + ".png", img))
      throw BadInput(dir + ": cannot write the annotated images");
  }
}

}  // namespace

int hand_eye_from_images(const Args& args, bool json) {
  for (const char* need : {"joints", "board", "square"})
    if (!args.has(need)) throw BadInput(std::string("`cgakin hand-eye --urdf` needs --") + need);
  if (args.pos.empty()) throw BadInput("`cgakin hand-eye --urdf` needs the images of the board");
  const cgakin::Chain chain = cgakin::chain_from_urdf_file(args.str("urdf"), args.str("tip"), args.str("base"));
  const auto joints = read_joints(args.str("joints"), chain.dof());
  if (joints.size() != args.pos.size())
    throw BadInput(args.str("joints") + ": " + std::to_string(joints.size()) + " joint readings for " +
                   std::to_string(args.pos.size()) + " images");
  const cv::Size board = parse_board(args.str("board"));
  const double square = args.num("square", 0);
  if (!(square > 0)) throw BadInput("--square: expected a positive length, got " + args.str("square"));
  const Views v = find_views(args, chain, joints, board);
  const auto obj = cgakin::chessboard_points(board, square);
  cv::Matx33d K;
  std::vector<double> dist;
  double rms = -1;
  intrinsics(args, v, obj, K, dist, rms);
  const bool to_hand = args.has("eye-to-hand");
  const auto setup = to_hand ? cgakin::HandEyeSetup::eye_to_hand : cgakin::HandEyeSetup::eye_in_hand;
  cgakin::HandEyeResult r;
  if (v.corners.size() >= 3) r = cgakin::hand_eye(v.robot, cgakin::board_poses(v.corners, obj, K, dist), setup);
  else r.message = "fewer than 3 images show the whole board: add views";
  if (r.ok()) r = cgakin::refine_hand_eye_reprojection(r, v.robot, v.corners, obj, K, dist, setup);
  if (r.ok() && args.has("output")) write_pose(args.str("output"), r.X, to_hand ? "eye_to_hand" : "eye_in_hand");
  if (args.has("annotate")) annotate(args.str("annotate"), args, v, board);
  const std::string name = to_hand ? "eye_to_hand" : "eye_in_hand";
  report_hand_eye(r, name, static_cast<long>(v.used.size()), json);
  if (!json) {
    std::printf("views: %zu used, %zu without the whole board", v.used.size(), v.skipped.size());
    if (rms >= 0) std::printf("; intrinsics by calibrateCamera, RMS %.3f px", rms);
    std::printf("%s\n", r.ok() && args.has("output") ? ("; X written to " + args.str("output")).c_str() : "");
  }
  return r.ok() ? kOk : kFailed;
}

}  // namespace cli
