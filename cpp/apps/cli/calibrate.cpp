// cgakin calibrate --board 9x6 --square 0.025 LEFT... RIGHT... -o stereo.yml
//        (or --left-glob 'left*.jpg' --right-glob 'right*.jpg'; --ros writes a camera_info pair)
//
// cv::calibrateCamera per camera, then cv::stereoCalibrate with CALIB_FIX_INTRINSIC
// (cgakin/vision/calibration.hpp).  Reports the RMS of each pair and the pairs rejected
// (no board in one of the images).  Own check: stereo RMS <= --max-rms (default 1 px).
#include <cstdio>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "cgakin/vision/calibration.hpp"
#include "cgakin/vision/calibration_io.hpp"
#include "cli.hpp"

namespace cli {
namespace {

struct Inputs {
  std::vector<std::string> left, right;
};

Inputs input_files(const Args& args) {
  Inputs in;
  if (args.has("left-glob") || args.has("right-glob")) {
    if (!args.has("left-glob") || !args.has("right-glob")) throw BadInput("--left-glob and --right-glob go together");
    if (!args.pos.empty()) throw BadInput("give the images either as files or by --left-glob/--right-glob, not both");
    in.left = expand_glob(args.str("left-glob"), "--left-glob");
    in.right = expand_glob(args.str("right-glob"), "--right-glob");
  } else {
    if (args.pos.size() % 2 != 0)
      throw BadInput("expected as many LEFT as RIGHT images (LEFT... RIGHT...), got an odd count of " +
                     std::to_string(args.pos.size()) + " files");
    const size_t half = args.pos.size() / 2;
    in.left.assign(args.pos.begin(), args.pos.begin() + half);
    in.right.assign(args.pos.begin() + half, args.pos.end());
  }
  if (in.left.size() != in.right.size())
    throw BadInput("left and right image counts differ: " + std::to_string(in.left.size()) + " left, " +
                   std::to_string(in.right.size()) + " right");
  if (in.left.size() < 3) throw BadInput("calibration needs at least 3 image pairs, got " + std::to_string(in.left.size()));
  return in;
}

std::vector<cv::Mat> load_all(const std::vector<std::string>& paths, const std::string& first_path, cv::Size& size) {
  std::vector<cv::Mat> out;
  for (const auto& p : paths) {
    out.push_back(load_image(p));
    if (size.area() == 0) size = out.back().size();
    if (out.back().size() != size)
      throw BadInput(p + ": image is " + std::to_string(out.back().cols) + "x" + std::to_string(out.back().rows) +
                     ", but " + first_path + " is " + std::to_string(size.width) + "x" + std::to_string(size.height));
  }
  return out;
}

std::vector<std::string> save(const Args& args, const cgakin::StereoRig& rig) {
  const std::string out = args.str("output");
  if (!args.has("ros")) {
    cgakin::save_stereo_rig(rig, out);
    return {out};
  }
  std::string base = out;  // stereo.yml -> stereo_left.yaml, stereo_right.yaml
  const size_t dot = out.rfind('.'), slash = out.rfind('/');
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) base = out.substr(0, dot);
  const std::string l = base + "_left.yaml", r = base + "_right.yaml";
  cgakin::save_ros_stereo(rig, l, r);
  return {l, r};
}

void annotate(const Args& args, const Inputs& in, const std::vector<cv::Mat>& L, const std::vector<cv::Mat>& R,
              const cgakin::StereoCalibration& c, std::vector<std::string>& written) {
  const std::string dir = args.str("annotate");
  make_dir(dir);
  for (size_t k = 0; k < c.used.size(); ++k) {
    const int i = c.used[k];
    for (int side = 0; side < 2; ++side) {
      cv::Mat img = (side ? R : L)[i].clone();
      const auto& pts = side ? c.corners_right[k] : c.corners_left[k];
      std::vector<cv::Point2f> f(pts.begin(), pts.end());
      cv::drawChessboardCorners(img, parse_board(args.str("board", "9x6")), f, true);
      written.push_back(write_png(dir, "calibrate_" + stem((side ? in.right : in.left)[i]) + ".png", img));
    }
  }
}

void print_json(const Inputs& in, const cgakin::StereoCalibration& c, double max_rms, bool ok,
                const std::vector<std::string>& files, const std::vector<std::string>& written) {
  Json j;
  j.begin_object().key("command").value("calibrate").key("ok").value(ok).key("rms").value(c.rms);
  j.key("rms_left").value(c.rms_left).key("rms_right").value(c.rms_right).key("max_rms").value(max_rms);
  j.key("baseline").value(c.rig.baseline()).key("pairs").begin_array();
  for (size_t k = 0; k < c.used.size(); ++k)
    j.begin_object().key("left").value(in.left[c.used[k]]).key("right").value(in.right[c.used[k]])
        .key("rms_left").value(c.per_view_errors[k][0]).key("rms_right").value(c.per_view_errors[k][1]).end_object();
  j.end_array().key("rejected").begin_array();
  for (const int i : c.rejected)
    j.begin_object().key("left").value(in.left[i]).key("right").value(in.right[i]).end_object();
  j.end_array().key("K_left").array(c.rig.left().K().val, 9).key("K_right").array(c.rig.right().K().val, 9);
  j.key("R").array(c.rig.relative_rotation().val, 9);
  const auto T = c.rig.relative_translation();
  j.key("T").array(T.data(), 3).key("written").begin_array();
  for (const auto& f : files) j.value(f);
  j.end_array().key("annotated").begin_array();
  for (const auto& w : written) j.value(w);
  j.end_array().end_object();
  std::printf("%s\n", j.str().c_str());
}

void print_text(const Inputs& in, const cgakin::StereoCalibration& c, double max_rms, bool ok,
                const std::vector<std::string>& files) {
  std::printf("%-28s %-28s %9s %9s\n", "left", "right", "RMS L px", "RMS R px");
  for (size_t k = 0; k < c.used.size(); ++k)
    std::printf("%-28s %-28s %9.4f %9.4f\n", in.left[c.used[k]].c_str(), in.right[c.used[k]].c_str(),
                c.per_view_errors[k][0], c.per_view_errors[k][1]);
  for (const int i : c.rejected)
    std::printf("%-28s %-28s  rejected: the board is not found in both images\n", in.left[i].c_str(), in.right[i].c_str());
  std::printf("pairs used %zu of %zu; RMS: stereo %.4f px (limit %.2f), left %.4f px, right %.4f px\n", c.used.size(),
              in.left.size(), c.rms, max_rms, c.rms_left, c.rms_right);
  std::printf("baseline |T| = %.2f mm\n", 1e3 * c.rig.baseline());
  for (const auto& f : files) std::printf("wrote %s\n", f.c_str());
  std::printf("%s\n", ok ? "check passed" : "CHECK FAILED: stereo RMS over the limit");
}

}  // namespace

int cmd_calibrate(int argc, char** argv, int first) {
  const Args args = parse_args("calibrate", argc, argv, first,
                               {{"board", 1}, {"square", 1}, {"left-glob", 1}, {"right-glob", 1}, {"output", 1},
                                {"ros", 0}, {"max-rms", 1}, {"json", 0}, {"annotate", 1}});
  if (!args.has("output")) throw BadInput("`cgakin calibrate` needs -o FILE (stereo.yml, .xml, or with --ros a base name)");
  const Inputs in = input_files(args);
  cgakin::CalibrationOptions opt;
  opt.board = parse_board(args.str("board", "9x6"));
  opt.square = args.num("square", 0.025);
  if (!(opt.square > 0)) throw BadInput("--square: expected a positive side in metres, got " + args.str("square"));
  cv::Size size;
  const std::vector<cv::Mat> L = load_all(in.left, in.left[0], size), R = load_all(in.right, in.left[0], size);
  cgakin::StereoCalibration c;
  try {
    c = cgakin::calibrate_stereo(L, R, opt);
  } catch (const std::domain_error& e) {  // fewer than 3 pairs with the board: the result fails
    std::fprintf(stderr, "cgakin calibrate: %s\n", e.what());
    return kFailed;
  }
  const double max_rms = args.num("max-rms", 1.0);
  const bool ok = c.rms <= max_rms;
  const std::vector<std::string> files = save(args, c.rig);
  std::vector<std::string> written;
  if (args.has("annotate")) annotate(args, in, L, R, c, written);
  if (args.has("json")) {
    print_json(in, c, max_rms, ok, files, written);
  } else {
    print_text(in, c, max_rms, ok, files);
  }
  return ok ? kOk : kFailed;
}

}  // namespace cli
