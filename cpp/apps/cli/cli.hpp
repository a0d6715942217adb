// The `cgakin` command-line tool: shared helpers of the subcommands (cpp/apps/cli/*.cpp).
//
// Exit codes of every subcommand: 0 ok, 1 the result failed its own check,
// 2 bad input (a BadInput exception: missing file, unreadable image, bad option, ...).
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "cgakin/vision/stereo_rig.hpp"
#include "cgakin/vision/triangulation.hpp"

namespace cgakin {
struct HandEyeResult;
}  // namespace cgakin

namespace cli {

/// The source tree's path (the demo's default data): one generated translation unit
/// carries it (<build>/generated/cli_source_dir.cpp), so the others compile alike in any clone.
[[nodiscard]] const char* source_dir() noexcept;

/// Bad input (exit code 2): the message names the file or option and what is wrong.
struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Exit codes.
inline constexpr int kOk = 0, kFailed = 1, kBadInput = 2;

/// Parsed command line of one subcommand: options (name -> values) and positionals.
struct Args {
  std::string command;                                  ///< the subcommand's name
  std::map<std::string, std::vector<std::string>> opt;  ///< "--name" -> its values (flags: none)
  std::vector<std::string> pos;                         ///< positional arguments
  /// True if the option was given.
  [[nodiscard]] bool has(const std::string& name) const { return opt.count(name) != 0; }
  /// The option's (first) value, or `fallback` if absent.
  [[nodiscard]] std::string str(const std::string& name, const std::string& fallback = "") const;
  /// The option's value as a number (BadInput if it is not one).
  [[nodiscard]] double num(const std::string& name, double fallback) const;
  /// The option's value as an integer (BadInput if it is not one).
  [[nodiscard]] int integer(const std::string& name, int fallback) const;
  /// The option's values as numbers.
  [[nodiscard]] std::vector<double> nums(const std::string& name) const;
};

/// Parse argv[first..argc) against `arity` (option -> number of values; 0 = a flag).
/// "-o" is "--output".  Negative numbers are positionals.  BadInput for an unknown
/// option or missing values.
[[nodiscard]] Args parse_args(const std::string& command, int argc, char** argv, int first,
                              const std::map<std::string, int>& arity);

/// A number from text, BadInput naming `what` otherwise.
[[nodiscard]] double to_number(const std::string& text, const std::string& what);

/// Minimal JSON writer: one document, built by nested begin/end calls.
class Json {
 public:
  /// Start an object (as a value, or after key()).
  Json& begin_object();
  /// End the innermost object.
  Json& end_object();
  /// Start an array.
  Json& begin_array();
  /// End the innermost array.
  Json& end_array();
  /// The next member's name (inside an object).
  Json& key(const std::string& k);
  /// A number (NaN and infinities are written as null).
  Json& value(double v);
  /// An integer.
  Json& value(long v);
  /// An integer.
  Json& value(int v) { return value(static_cast<long>(v)); }
  /// A boolean.
  Json& value(bool v);
  /// A string (escaped).
  Json& value(const std::string& v);
  /// A string (escaped).
  Json& value(const char* v) { return value(std::string(v)); }
  /// An array of numbers.
  Json& array(const double* v, int n);
  /// The document so far.
  [[nodiscard]] const std::string& str() const { return out_; }

 private:
  void separate();
  std::string out_;
  std::vector<bool> first_;
  bool after_key_ = false;
};

/// Board size "9x6" (inner corners, columns x rows); BadInput otherwise.
[[nodiscard]] cv::Size parse_board(const std::string& text);
/// Throws BadInput "PATH: no such file" unless the file exists and is readable.
void require_file(const std::string& path, const std::string& what = "file");
/// The OpenCV YAML/XML file at `path` (a `what`, e.g. "arm parameter file") open for
/// reading; BadInput for a missing file (as require_file) or one OpenCV cannot parse.
[[nodiscard]] cv::FileStorage open_storage(const std::string& path, const std::string& what);
/// cv::imread in colour with BadInput for a missing file or an image that cannot be decoded.
[[nodiscard]] cv::Mat load_image(const std::string& path);
/// Files matching a shell pattern, sorted; BadInput if none.
[[nodiscard]] std::vector<std::string> expand_glob(const std::string& pattern, const std::string& option);
/// The rig of --calib FILE (OpenCV YAML/XML), or of --calib LEFT.yaml --calib-right RIGHT.yaml
/// (ROS camera_info pair); BadInput naming the file and key for a missing file or key.
[[nodiscard]] cgakin::StereoRig load_rig(const Args& args);
/// BadInput unless `image` (read from `path`) has the calibration's image size.
void require_size(const cv::Mat& image, const std::string& path, const cgakin::Camera& camera, const char* side);
/// Create directory `dir` (and parents); BadInput if it cannot be.
void make_dir(const std::string& dir);
/// Write `image` as DIR/NAME (PNG); BadInput if it cannot be written.
std::string write_png(const std::string& dir, const std::string& name, const cv::Mat& image);
/// The file name without directory and extension.
[[nodiscard]] std::string stem(const std::string& path);

/// The triangulated points of one image pair (subcommands triangulate and touch).
struct Triangulated {
  std::vector<cv::Point2d> left, right;          ///< pixels in each image
  std::vector<Eigen::Vector3d> xyz;              ///< points in the rig's frame (left camera), m
  std::vector<double> gap;                       ///< distance between the two rays, m
  std::vector<cgakin::TriangulationStatus> status;  ///< per point
  bool board = false;                            ///< chessboard corners (else --points pairs)
  cv::Size board_size;                           ///< inner corners when `board`
  double square = 0;                             ///< square side (m) when `board`
  double spacing_mean = 0, spacing_max = 0;      ///< |neighbour distance - square|, m (board)
  double planarity = 0;                          ///< RMS distance to the best plane, m (board)
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< board normal, away from the cameras
};

/// Load LEFT RIGHT (args.pos[0], [1]), check their sizes against the rig, find the board
/// (--board, --square) or read --points uv.csv, and triangulate by back-projected lines.
[[nodiscard]] Triangulated triangulate_pair(const Args& args, const cgakin::StereoRig& rig, cv::Mat& left,
                                            cv::Mat& right);
/// Draw detected corners (green circles) and the reprojected points (red crosses) on both
/// images; returns the paths written.
std::vector<std::string> annotate_pair(const std::string& dir, const Args& args, const cgakin::StereoRig& rig,
                                       const Triangulated& t, cv::Mat left, cv::Mat right, int highlight = -1);

/// Subcommands (argv[first] is the first argument after the subcommand's name).
int cmd_calibrate(int argc, char** argv, int first);
int cmd_triangulate(int argc, char** argv, int first);
int cmd_touch(int argc, char** argv, int first);
int cmd_track(int argc, char** argv, int first);
int cmd_ik(int argc, char** argv, int first);
int cmd_fk(int argc, char** argv, int first);
int cmd_grasp(int argc, char** argv, int first);
int cmd_hand_eye(int argc, char** argv, int first);
/// `cgakin hand-eye --urdf ... IMAGES...` (hand_eye_images.cpp): exit code.
int hand_eye_from_images(const Args& args, bool json);
/// The table (or --json object) of a hand-eye result, shared by both forms (hand_eye.cpp).
void report_hand_eye(const cgakin::HandEyeResult& r, const std::string& setup_name, long views, bool json);
int cmd_demo(int argc, char** argv, int first);

}  // namespace cli

// ---------------------------------------------------------------- the 5-DOF arm (arm.cpp)
#include "cgakin/algebra/motor.hpp"
#include "cgakin/ik/arm5.hpp"

namespace cli {

/// The paper's 5-DOF arm; with --arm FILE its lengths d0 h d1 d2 d3 (m) and optional
/// limits lower/upper (5 angles, rad) from an OpenCV YAML/XML file.
[[nodiscard]] cgakin::Arm5 load_arm(const Args& args);
/// The check of an IK answer by forward kinematics (58): worst |FK(q) - p_t| (m) and, with
/// a tool direction, the worst angle of the gripper's z axis to it (rad).
struct BranchCheck {
  double position = 0, angle = 0;
};
/// Check every branch of `r` against p_t (and the direction `lt` if non-null).
[[nodiscard]] BranchCheck check_branches(const cgakin::Arm5& arm, const cgakin::Arm5Result& r,
                                         const Eigen::Vector3d& pt, const Eigen::Vector3d* lt);
/// Print the verdict and every branch (angles in degrees, limits, FK error) as a table.
void print_branches(const cgakin::Arm5& arm, const cgakin::Arm5Result& r, const Eigen::Vector3d& pt);
/// Write the verdict and the branches as JSON members "reach", "reason", "branches" (radians).
void json_branches(Json& j, const cgakin::Arm5& arm, const cgakin::Arm5Result& r, const Eigen::Vector3d& pt);
/// The arm's lengths and limits as the JSON member "arm".
void json_arm(Json& j, const cgakin::Arm5& arm);

}  // namespace cli
